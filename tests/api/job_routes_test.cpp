// The job routes through dispatch: submit, get, list, cancel, purge and the results of a
// succeeded job; the time limit and stall fields; checkpoints and continuations.
#include <filesystem>

#include <gtest/gtest.h>

#include "api/dispatch_fixture.hpp"

namespace porodem::api {
namespace {

using nlohmann::json;
using porodem::testing::wait_until;

TEST_F(Dispatch, SubmitGetListAndResults) {
  auto r = post("/api/v1/jobs", kTiny);
  ASSERT_EQ(r.status, 201);
  const json job = r.json_body();
  const auto id = job["id"].get<std::int64_t>();
  EXPECT_EQ(r.headers["Location"], "/api/v1/jobs/" + std::to_string(id));
  for (const char* k : {"id", "kind", "status", "progress", "params", "summary", "error", "created_at",
                        "started_at", "finished_at", "study_id", "code_version", "seed", "reused_from"})
    EXPECT_TRUE(job.contains(k)) << k;
  for (const char* k : {"fraction", "strain_percent", "stress_mpa", "steps", "steps_per_s", "eta_s"})
    EXPECT_TRUE(job["progress"].contains(k)) << k;
  EXPECT_EQ(job["params"]["width_mm"], 8.0);
  EXPECT_EQ(job["params"].size(), parameter_fields().size());

  const json done = wait_finished(id);
  ASSERT_EQ(done["status"], "succeeded");
  EXPECT_NEAR(done["summary"]["tensile_strength_mpa"].get<double>(), porodem::testing::fake_tensile_strength_mpa(0, 1), 1e-9);
  for (const char* k : {"liquid_mass_drift_rel", "water_mass_drift_rel", "cavitated_fraction_max",
                        "vapour_mass_max_rel"})
    EXPECT_EQ(done["summary"][k], 0.0) << k;  // a dry run
  EXPECT_TRUE(done["started_at"].is_string());
  EXPECT_TRUE(done["finished_at"].is_string());

  auto list = call("GET", "/api/v1/jobs?status=succeeded&limit=10");
  ASSERT_EQ(list.status, 200);
  EXPECT_EQ(list.json_body()["total"], 1);
  EXPECT_EQ(list.json_body()["jobs"][0]["id"], id);
  EXPECT_EQ(call("GET", "/api/v1/jobs?status=queued").json_body()["jobs"].size(), 0u);

  const std::string base = "/api/v1/jobs/" + std::to_string(id);
  auto curve = call("GET", base + "/curve");
  ASSERT_EQ(curve.status, 200) << curve.body;
  EXPECT_EQ(curve.json_body()["count"], 20);
  EXPECT_EQ(curve.json_body()["data"]["stress"].size(), 20u);
  EXPECT_EQ(curve.json_body()["data"]["vapour_mass"].size(), 20u);
  EXPECT_EQ(curve.json_body()["data"]["vapour_fraction"].size(), 20u);
  auto csv = call("GET", base + "/curve?format=csv");
  ASSERT_EQ(csv.status, 200);
  EXPECT_EQ(csv.content_type.rfind("text/csv", 0), 0u);
  EXPECT_EQ(std::count(csv.body.begin(), csv.body.end(), '\n'), 21);
  EXPECT_NE(csv.body.substr(0, csv.body.find('\n')).find(",vapour_mass,vapour_fraction"),
            std::string::npos);
  auto csv2 = call("GET", base + "/curve", "", {{"Accept", "text/csv"}});
  EXPECT_EQ(csv2.body, csv.body);

  auto breaks = call("GET", base + "/breaks");
  ASSERT_EQ(breaks.status, 200);
  EXPECT_EQ(breaks.json_body()["count"], 2);
  // The fake run breaks bonds at 50 % and 100 % of max strain (0.05 %): filter in percent.
  auto first = call("GET", base + "/breaks?min_strain=0&max_strain=0.03");
  EXPECT_EQ(first.json_body()["count"], 1);
  EXPECT_EQ(first.json_body()["max_strain_percent"], 0.03);

  auto snaps = call("GET", base + "/snapshots");
  ASSERT_EQ(snaps.status, 200);
  ASSERT_EQ(snaps.json_body()["snapshots"].size(), 3u);
  const std::string name = snaps.json_body()["snapshots"][1]["name"];
  auto snap = call("GET", base + "/snapshots/" + name);
  ASSERT_EQ(snap.status, 200);
  EXPECT_EQ(snap.json_body()["label"], "peak");
  EXPECT_EQ(snap.json_body()["particles"]["count"], 12);
  EXPECT_EQ(call("GET", base + "/snapshots/peak").json_body()["name"], name);
  EXPECT_EQ(refusal(call("GET", base + "/snapshots/nonesuch")), "404 not_found");

  auto network = call("GET", base + "/force_network");
  ASSERT_EQ(network.status, 200);
  EXPECT_EQ(network.json_body()["count"], 11);
  EXPECT_EQ(call("GET", base + "/specimen").json_body()["particles"]["count"], 12);

  auto h5 = call("GET", base + "/result.h5");
  ASSERT_EQ(h5.status, 200);
  EXPECT_EQ(h5.content_type, "application/x-hdf5");
  EXPECT_TRUE(std::filesystem::exists(h5.file_path));
  EXPECT_NE(h5.headers["Content-Disposition"].find("job-" + std::to_string(id) + ".h5"), std::string::npos);

  // HEAD answers like GET.
  EXPECT_EQ(call("HEAD", base).status, 200);
}

TEST_F(Dispatch, ResultsOfUnfinishedOrFailedJobsAreRefused) {
  open(ApiOptions{}, {}, porodem::testing::fake_runner(3000, 5));
  const auto id = submit();
  ASSERT_TRUE(wait_until([&] { return call("GET", "/api/v1/jobs/" + std::to_string(id)).json_body()["status"] == "running"; }));
  const std::string base = "/api/v1/jobs/" + std::to_string(id);
  for (const char* sub : {"/curve", "/breaks", "/snapshots", "/snapshots/peak", "/result.h5", "/force_network"})
    EXPECT_EQ(refusal(call("GET", base + sub)), "409 not_ready") << sub;
  auto cancel = call("DELETE", base);
  ASSERT_EQ(cancel.status, 200);
  EXPECT_EQ(cancel.json_body()["status"], "cancelled");
  EXPECT_EQ(refusal(call("DELETE", base)), "409 already_finished");
  EXPECT_EQ(refusal(call("GET", base + "/curve")), "409 not_ready");

  const auto failed = submit({{"width_mm", 8}, {"height_mm", 8}, {"damping", 0.99}});
  EXPECT_EQ(wait_finished(failed)["error"], "fake solver: diverged");
  EXPECT_EQ(refusal(call("GET", "/api/v1/jobs/" + std::to_string(failed) + "/curve")), "409 not_ready");
}

TEST_F(Dispatch, PurgeDeletesResultsKeepsTheJobAndRefusesUnfinishedJobs) {
  open(ApiOptions{}, {}, porodem::testing::fake_runner(3000, 5));
  const auto slow = submit();
  const std::string slow_base = "/api/v1/jobs/" + std::to_string(slow);
  ASSERT_TRUE(wait_until([&] { return call("GET", slow_base).json_body()["status"] == "running"; }));
  const auto refused = call("DELETE", slow_base + "?purge=true");
  EXPECT_EQ(refusal(refused), "409 job_not_finished");
  EXPECT_NE(refused.json_body()["error"]["message"].get<std::string>().find("cancel it first"), std::string::npos);
  EXPECT_EQ(call("GET", slow_base).json_body()["status"], "running") << "a refused purge cancels nothing";
  EXPECT_EQ(refusal(call("DELETE", slow_base + "?purge=yes")), "400 invalid_query purge");
  // Without purge (or purge=false) DELETE still cancels, as before.
  EXPECT_EQ(call("DELETE", slow_base + "?purge=false").json_body()["status"], "cancelled");
  EXPECT_EQ(refusal(call("DELETE", "/api/v1/jobs/4242?purge=true")), "404 job_not_found");

  open(ApiOptions{});
  const auto id = submit();
  const std::string base = "/api/v1/jobs/" + std::to_string(id);
  const json done = wait_finished(id);
  ASSERT_EQ(done["status"], "succeeded");
  EXPECT_EQ(done["purged"], false);
  ASSERT_EQ(call("GET", base + "/curve").status, 200);  // now cached: the purge must drop it
  const std::string path = service_->job(id)->result_path;
  const auto purged = call("DELETE", base + "?purge=true");
  ASSERT_EQ(purged.status, 200) << purged.body;
  const json p = purged.json_body();
  EXPECT_EQ(p["purged"], true);
  EXPECT_EQ(p["status"], "succeeded");
  EXPECT_EQ(p["summary"], done["summary"]);
  EXPECT_EQ(p["purge"]["files_deleted"], 2);
  EXPECT_EQ(p["purge"]["job_ids"], json::array({id}));
  EXPECT_FALSE(std::filesystem::exists(path));
  const json later = call("GET", base).json_body();
  EXPECT_EQ(later["purged"], true);
  EXPECT_TRUE(later["purged_at"].is_string());
  for (const char* sub : {"/curve", "/curve?format=csv", "/breaks", "/snapshots", "/result.h5", "/specimen"})
    EXPECT_EQ(refusal(call("GET", base + sub)), "410 result_purged") << sub;
  EXPECT_EQ(call("DELETE", base + "?purge=true").status, 200) << "purging again is harmless";
  EXPECT_EQ(refusal(call("DELETE", base)), "409 already_finished");
}

TEST_F(Dispatch, NullCavitationPressureMeansTheVapourPressure) {
  json with_null = kTiny;
  with_null["cavitation_pressure_mpa"] = nullptr;
  const auto r = post("/api/v1/jobs", with_null);
  ASSERT_EQ(r.status, 201) << r.body;
  const auto job = json::parse(r.body);
  EXPECT_TRUE(job["params"]["cavitation_pressure_mpa"].is_null());
  EXPECT_EQ(job["params"]["cavitation"], "on");
}

TEST_F(Dispatch, ResubmissionReusesUnlessRecompute) {
  const auto id = submit();
  wait_finished(id);
  auto again = post("/api/v1/jobs", kTiny);
  ASSERT_EQ(again.status, 201);
  EXPECT_EQ(again.json_body()["status"], "succeeded");
  EXPECT_EQ(again.json_body()["reused_from"], id);
  EXPECT_EQ(call("GET", "/api/v1/jobs/" + std::to_string(again.json_body()["id"].get<int>()) + "/curve").status, 200);
  json recompute = kTiny;
  recompute["recompute"] = true;
  auto fresh = post("/api/v1/jobs", recompute);
  EXPECT_EQ(fresh.json_body()["status"], "queued");
  EXPECT_TRUE(fresh.json_body()["reused_from"].is_null());
}


TEST_F(Dispatch, TimeLimitFieldIsCheckedAndShown) {
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"width_mm", 8}, {"height_mm", 8}, {"time_limit_s", 0}})),
            "400 out_of_range time_limit_s");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"width_mm", 8}, {"height_mm", 8}, {"time_limit_s", "1h"}})),
            "400 wrong_type time_limit_s");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"width_mm", 8}, {"height_mm", 8}, {"reuse_any_solver", 1}})),
            "400 wrong_type reuse_any_solver");
  const auto own = post("/api/v1/jobs", {{"width_mm", 8}, {"height_mm", 8}, {"time_limit_s", 90}});
  ASSERT_EQ(own.status, 201) << own.body;
  EXPECT_EQ(own.json_body()["time_limit_s"], 90);
  EXPECT_EQ(own.json_body()["params"].count("time_limit_s"), 0u) << "not a solver parameter";
  const auto by_default = post("/api/v1/jobs", {{"width_mm", 8}, {"height_mm", 8}, {"seed", 5}});
  EXPECT_GE(by_default.json_body()["time_limit_s"].get<double>(), 600);
  EXPECT_EQ(by_default.json_body()["solver_id"], service_->options().solver_id);
}

TEST_F(Dispatch, StalledRunShowsInTheJobAndMetricsThenFailsWithTimeLimit) {
  ServiceOptions options;
  options.stall_after_s = 0.2;
  options.watch_interval_s = 0.05;
  open(ApiOptions{}, options, porodem::testing::stalling_runner());
  const auto r = post("/api/v1/jobs", {{"width_mm", 8}, {"height_mm", 8}, {"time_limit_s", 2}});
  ASSERT_EQ(r.status, 201);
  const auto id = r.json_body()["id"].get<std::int64_t>();
  const std::string path = "/api/v1/jobs/" + std::to_string(id);
  ASSERT_TRUE(wait_until([&] { return call("GET", path).json_body()["stalled"] == true; }, 5));
  EXPECT_EQ(call("GET", path).json_body()["status"], "running");
  EXPECT_NE(call("GET", "/metrics").body.find("porodem_jobs_stalled 1\n"), std::string::npos);
  const json done = wait_finished(id);
  EXPECT_EQ(done["status"], "failed");
  EXPECT_EQ(done["error_code"], "time_limit");
  EXPECT_EQ(done["stalled"], false);
  EXPECT_NE(call("GET", "/metrics").body.find("porodem_jobs_stalled 0\n"), std::string::npos);
}

// --- Checkpoints and continuations ----------------------------------------------------

json with(json fields, const json& extra) {
  fields.update(extra);
  return fields;
}

TEST_F(Dispatch, CheckpointFieldsAreCheckedStoredAndShown) {
  EXPECT_EQ(refusal(post("/api/v1/jobs", with(kTiny, {{"checkpoint_interval_s", -1}}))),
            "400 out_of_range checkpoint_interval_s");
  EXPECT_EQ(refusal(post("/api/v1/jobs", with(kTiny, {{"checkpoint_interval_s", "often"}}))),
            "400 wrong_type checkpoint_interval_s");
  EXPECT_EQ(refusal(post("/api/v1/jobs", with(kTiny, {{"keep_final_state", 1}}))),
            "400 wrong_type keep_final_state");
  const auto id = submit(with(kTiny, {{"checkpoint_interval_s", 30}, {"keep_final_state", true}}));
  const json job = wait_finished(id);
  EXPECT_EQ(job["checkpoint_interval_s"], 30);
  EXPECT_EQ(job["keep_final_state"], true);
  EXPECT_EQ(job["resumes"], 0);
  EXPECT_TRUE(job["resumed_from_step"].is_null());
  EXPECT_TRUE(job["continues_job"].is_null());
  const std::string metrics = call("GET", "/metrics").body;
  EXPECT_NE(metrics.find("porodem_job_resumes_total 0\n"), std::string::npos) << metrics;
}

TEST_F(Dispatch, ContinueRefusesWhatCannotBeContinuedNamingWhy) {
  EXPECT_EQ(refusal(post("/api/v1/jobs/999/continue", {{"max_strain_percent", 0.1}})), "404 job_not_found");
  const auto plain = submit();
  wait_finished(plain);
  const std::string route = "/api/v1/jobs/" + std::to_string(plain) + "/continue";
  EXPECT_EQ(refusal(post(route, {{"max_strain_percent", 0.1}})), "409 not_continuable id");
  EXPECT_EQ(refusal(post(route, {{"max_strain_percent", "more"}})), "400 wrong_type max_strain_percent");
  EXPECT_EQ(refusal(post(route, {{"max_strain_percent", -1}})), "400 out_of_range max_strain_percent");
  EXPECT_EQ(refusal(post(route, {{"seed", 2}})), "400 unknown_field seed");
  EXPECT_EQ(call("GET", route).status, 405);
  // The fake solver keeps no final state: a job that asked for one still has none to continue.
  const auto kept = submit(with(kTiny, {{"keep_final_state", true}, {"seed", 3}}));
  wait_finished(kept);
  const Response gone = post("/api/v1/jobs/" + std::to_string(kept) + "/continue", {{"max_strain_percent", 0.1}});
  EXPECT_EQ(refusal(gone), "409 not_continuable id");
  EXPECT_NE(gone.body.find("final state is gone"), std::string::npos) << gone.body;
}

}  // namespace
}  // namespace porodem::api
