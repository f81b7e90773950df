// api::Api::dispatch without sockets: every route, and every refusal with its status,
// code and field. Jobs run on the fake solver into real HDF5 result files.
#include "api/api.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "api/event_stream.hpp"
#include "jobs/service_fixture.hpp"
#include "jobs/sqlite_database.hpp"

namespace porodem::api {
namespace {

using nlohmann::json;
using porodem::testing::wait_until;

const json kTiny = {{"width_mm", 8}, {"height_mm", 8}, {"strain_rate_per_s", 1.0}};

class Dispatch : public ::testing::Test {
 protected:
  void SetUp() override { open(ApiOptions{}); }

  void open(ApiOptions options, ServiceOptions service_options = {},
            JobRunner runner = porodem::testing::fake_runner()) {
    api_.reset();
    calibrations_.reset();
    service_.reset();
    service_ = porodem::testing::make_service(porodem::testing::fresh_dir("api"), 2, std::move(runner),
                                              service_options);
    calibrations_ = std::make_unique<CalibrationService>(*service_);
    service_->start();
    calibrations_->start();
    api_ = std::make_unique<Api>(*service_, *calibrations_, options);
  }

  Response call(const std::string& method, const std::string& target, const std::string& body = "",
                Headers headers = {}) {
    Request r;
    r.method = method;
    r.target = target;
    r.body = body;
    r.headers = std::move(headers);
    // What every client of the API sends with a body (the site rules refuse anything else).
    if (method != "GET" && method != "DELETE" && !r.headers.count("Content-Type"))
      r.headers["Content-Type"] = "application/json";
    return api_->dispatch(r);
  }
  Response post(const std::string& target, const json& body) { return call("POST", target, body.dump()); }

  // Status, code and field of a refusal, as "400 wrong_type saturation".
  std::string refusal(const Response& r) {
    const json j = r.json_body();
    if (!j.is_object() || !j.contains("error")) return std::to_string(r.status) + " (no error body)";
    const auto& e = j["error"];
    EXPECT_TRUE(e.contains("message") && e["message"].is_string() && !e["message"].get<std::string>().empty());
    return std::to_string(r.status) + " " + e["code"].get<std::string>() +
           (e["field"].is_string() ? " " + e["field"].get<std::string>() : "");
  }

  std::int64_t submit(json fields = kTiny) {
    const auto r = post("/api/v1/jobs", fields);
    EXPECT_EQ(r.status, 201) << r.body;
    return r.json_body()["id"].get<std::int64_t>();
  }

  json wait_finished(std::int64_t id) {
    json j;
    EXPECT_TRUE(wait_until([&] {
      j = call("GET", "/api/v1/jobs/" + std::to_string(id)).json_body();
      const auto s = j.value("status", "");
      return s == "succeeded" || s == "failed" || s == "cancelled";
    }));
    return j;
  }

  std::unique_ptr<JobService> service_;
  std::unique_ptr<CalibrationService> calibrations_;  // a client of service_: goes first
  std::unique_ptr<Api> api_;
};

TEST_F(Dispatch, HealthMetricsOpenApiParameters) {
  auto h = call("GET", "/healthz");
  EXPECT_EQ(h.status, 200);
  EXPECT_EQ(h.json_body()["status"], "ok");
  EXPECT_EQ(h.json_body()["workers"], 2);

  const auto id = submit();
  wait_finished(id);
  auto m = call("GET", "/metrics");
  EXPECT_EQ(m.status, 200);
  EXPECT_EQ(m.content_type.rfind("text/plain", 0), 0u);
  for (const char* name : {"porodem_queue_depth 0", "porodem_jobs_running 0",
                           "porodem_jobs_finished_total{status=\"succeeded\"} 1",
                           "porodem_jobs_failed_total 0", "porodem_job_duration_seconds_count 1",
                           "porodem_job_duration_seconds_bucket{le=\"+Inf\"} 1", "# TYPE porodem_job_duration_seconds histogram"})
    EXPECT_NE(m.body.find(name), std::string::npos) << name << "\n" << m.body;

  auto o = call("GET", "/api/v1/openapi.json");
  ASSERT_EQ(o.status, 200);
  const json doc = o.json_body();
  EXPECT_EQ(doc["openapi"], "3.0.3");
  for (const char* path : {"/api/v1/jobs", "/api/v1/jobs/{id}", "/api/v1/jobs/{id}/curve",
                           "/api/v1/jobs/{id}/breaks", "/api/v1/jobs/{id}/snapshots",
                           "/api/v1/jobs/{id}/snapshots/{name}", "/api/v1/jobs/{id}/result.h5",
                           "/api/v1/jobs/{id}/force_network", "/api/v1/studies", "/api/v1/studies/{id}",
                           "/api/v1/studies/{id}/summary", "/api/v1/events", "/api/v1/openapi.json",
                           "/api/v1/parameters", "/healthz", "/metrics"})
    EXPECT_TRUE(doc["paths"].contains(path)) << path;
  EXPECT_EQ(doc["components"]["schemas"]["Parameters"]["properties"].size(), parameter_fields().size());
  EXPECT_EQ(doc["components"]["schemas"]["Parameters"]["properties"]["saturation"]["maximum"], 1.0);

  auto p = call("GET", "/api/v1/parameters");
  ASSERT_EQ(p.status, 200);
  const json fields = p.json_body()["fields"];
  ASSERT_EQ(fields.size(), parameter_fields().size());
  EXPECT_EQ(fields[1]["name"], "width_mm");
  EXPECT_EQ(fields[1]["unit"], "mm");
  EXPECT_EQ(fields[1]["default"], 50.0);
  EXPECT_EQ(p.json_body()["limits"]["max_particles_per_job"], kMaxParticlesPerJob);
  EXPECT_EQ(p.json_body()["calibration"]["free"][0], "contact_modulus_gpa");
  EXPECT_EQ(p.json_body()["calibration"]["targets"][3]["kind"], "permeability");

  // The leading fields come from the table: the question first, each with the paper's value.
  std::vector<std::pair<int, std::string>> lead;
  for (const auto& f : fields)
    if (f["primary"].get<int>() > 0) {
      lead.emplace_back(f["primary"].get<int>(), f["name"].get<std::string>());
      EXPECT_FALSE(f.value("paper", "").empty()) << f["name"];
    }
  std::sort(lead.begin(), lead.end());
  ASSERT_GE(lead.size(), 6u);
  EXPECT_EQ(lead[0].second, "saturation");
  EXPECT_EQ(lead[1].second, "liquid_viscosity_pa_s");
  EXPECT_EQ(lead[2].second, "strain_rate_per_s");
  EXPECT_EQ(fields[find_field("remesh_distance_mm") - &parameter_fields()[0]]["primary"], 0);
  // Presets: the paper's cases, each valid as a job's fields (or a study's base and sweep).
  const json presets = p.json_body()["presets"];
  ASSERT_EQ(presets.size(), 3u);
  EXPECT_EQ(presets[2]["name"], "saturation_series");
  EXPECT_EQ(presets[2]["sweep"]["saturation"].size(), 5u);
  for (const auto& preset : presets) EXPECT_NO_THROW(parameters_from_json(preset["params"])) << preset["name"];

  // Every operation has its curl and Python examples (x-codeSamples, for /api/docs).
  for (const auto& [path, item] : doc["paths"].items())
    for (const auto& [method, op] : item.items()) {
      ASSERT_TRUE(op.contains("x-codeSamples")) << method << " " << path;
      std::set<std::string> labels;
      for (const auto& sample : op["x-codeSamples"]) labels.insert(sample["label"].get<std::string>());
      EXPECT_TRUE(labels.count("curl") && labels.count("Python client")) << op["operationId"];
    }
}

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

TEST_F(Dispatch, BadInputIsRefusedWithCodeAndField) {
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", "{\"width_mm\": 8,")), "400 invalid_json");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", "")), "400 invalid_json");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", "[1, 2]")), "400 invalid_json");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", std::string(100, '[') + std::string(100, ']'))), "400 invalid_json");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"saturation", "full"}})), "400 wrong_type saturation");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"seed", 1.5}})), "400 out_of_range seed");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"saturation", -0.1}})), "400 out_of_range saturation");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"satuation", 0.5}})), "400 unknown_field satuation");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"kind", "compression"}})), "400 out_of_range kind");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"kind", 3}})), "400 wrong_type kind");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"recompute", "yes"}})), "400 wrong_type recompute");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"notch_depth_mm", 30}})), "400 invalid_value notch_depth_mm");
  // Cavitation fields: the pressure is a number or null, within its range; the initial
  // pressure must lie above it.
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"cavitation", "maybe"}})), "400 out_of_range cavitation");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"cavitation_pressure_mpa", -500}})),
            "400 out_of_range cavitation_pressure_mpa");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"cavitation_pressure_mpa", "low"}})),
            "400 wrong_type cavitation_pressure_mpa");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"saturation", 1.0}, {"initial_pressure_mpa", 0.002}})),
            "400 invalid_value initial_pressure_mpa");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"liquid_eos", "ideal"}})), "400 out_of_range liquid_eos");
  EXPECT_EQ(refusal(post("/api/v1/jobs", {{"width_mm", 1000}, {"height_mm", 1000}, {"d_min_mm", 0.5}, {"d_max_mm", 0.6}})),
            "422 too_many_particles width_mm");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", "{\"x\": \"" + std::string(1 << 20, 'a') + "\"}")),
            "413 body_too_large");
  EXPECT_EQ(refusal(call("GET", "/api/v1/jobs/777")), "404 job_not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/jobs/abc")), "404 job_not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/jobs/777/curve")), "404 job_not_found");
  EXPECT_EQ(refusal(call("DELETE", "/api/v1/jobs/777")), "404 job_not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/jobs/1/nonsense")), "404 not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/nothing")), "404 not_found");
  EXPECT_EQ(refusal(call("GET", "/elsewhere")), "404 not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/jobs?status=done")), "400 invalid_query status");
  EXPECT_EQ(refusal(call("GET", "/api/v1/jobs?limit=-1")), "400 invalid_query limit");
  EXPECT_EQ(refusal(call("GET", "/api/v1/jobs?limit=many")), "400 invalid_query limit");
  EXPECT_EQ(refusal(call("GET", "/api/v1/studies/9")), "404 study_not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/studies/9/summary")), "404 study_not_found");
  EXPECT_EQ(refusal(call("DELETE", "/api/v1/studies/9")), "404 study_not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/events?job=9")), "404 job_not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/events?study=x")), "400 invalid_query study");

  auto wrong = call("PUT", "/api/v1/jobs");
  EXPECT_EQ(refusal(wrong), "405 method_not_allowed");
  EXPECT_EQ(wrong.headers["Allow"], "GET, POST");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs/1")), "405 method_not_allowed");
  EXPECT_EQ(refusal(call("DELETE", "/api/v1/openapi.json")), "405 method_not_allowed");
  EXPECT_EQ(refusal(call("POST", "/healthz")), "405 method_not_allowed");
  EXPECT_EQ(refusal(call("POST", "/api/v1/studies/1/summary")), "405 method_not_allowed");

  EXPECT_EQ(call("GET", "/api/v1/jobs").json_body()["total"], 0);  // nothing stored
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

TEST_F(Dispatch, QueueAndStudyLimits) {
  ServiceOptions limits;
  limits.max_queue = 3;
  limits.max_jobs_per_study = 4;
  open(ApiOptions{}, limits, porodem::testing::fake_runner(3000, 5));
  EXPECT_EQ(refusal(post("/api/v1/studies", {{"base", kTiny}, {"sweep", {{"seed", {1, 2, 3, 4, 5}}}}})),
            "422 too_many_jobs sweep");
  EXPECT_EQ(refusal(post("/api/v1/studies", {{"base", kTiny}, {"sweep", {{"seed", {1, 2, 3, 4}}}}})),
            "429 queue_full");
  ASSERT_EQ(post("/api/v1/studies", {{"base", kTiny}, {"sweep", {{"seed", {1, 2, 3}}}}}).status, 201);
  // Two run, one waits: room for two more.
  ASSERT_TRUE(wait_until([&] { return service_->store().status_counts().running == 2; }));
  EXPECT_EQ(post("/api/v1/jobs", {{"seed", 5}}).status, 201);
  EXPECT_EQ(post("/api/v1/jobs", {{"seed", 6}}).status, 201);
  auto full = post("/api/v1/jobs", {{"seed", 9}});
  EXPECT_EQ(refusal(full), "429 queue_full");
  EXPECT_EQ(full.headers["Retry-After"], "10");
  EXPECT_EQ(refusal(post("/api/v1/studies", {{"base", kTiny}, {"sweep", {{"seed", {7}}}}})), "429 queue_full");
}

TEST_F(Dispatch, ASweepFillingTheBodyLimitIsRefusedAtOnce) {
  // About 150,000 seeds in a body just under 1 MiB: refused by their count, before any value
  // is checked (checking each against every earlier one took tens of seconds of server CPU).
  json seeds = json::array();
  for (int s = 1; s <= 150000; ++s) seeds.push_back(s);
  const std::string body = json({{"base", kTiny}, {"sweep", {{"seed", seeds}}}}).dump();
  ASSERT_LE(body.size(), api_->options().max_body_bytes);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(refusal(call("POST", "/api/v1/studies", body)), "422 too_many_jobs sweep");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

TEST_F(Dispatch, TokenGuardsEveryMutatingRequest) {
  ApiOptions with_token;
  with_token.token = "s3cret";
  open(with_token);
  EXPECT_EQ(refusal(post("/api/v1/jobs", kTiny)), "401 unauthorized");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", kTiny.dump(), {{"Authorization", "Bearer wrong"}})), "401 unauthorized");
  EXPECT_EQ(refusal(call("POST", "/api/v1/studies", "{}", {{"Authorization", "s3cret"}})), "401 unauthorized");
  EXPECT_EQ(refusal(call("DELETE", "/api/v1/jobs/1")), "401 unauthorized");
  EXPECT_EQ(refusal(call("DELETE", "/api/v1/studies/1")), "401 unauthorized");
  EXPECT_EQ(call("POST", "/api/v1/jobs", kTiny.dump(), {{"authorization", "Bearer s3cret"}}).status, 201);
  EXPECT_EQ(call("GET", "/api/v1/jobs").status, 200);  // reading needs no token
  EXPECT_EQ(call("GET", "/api/v1/jobs").json_body()["total"], 1);
}

TEST_F(Dispatch, StudiesSummaryAndCancel) {
  EXPECT_EQ(refusal(post("/api/v1/studies", {{"base", kTiny}})), "400 invalid_value sweep");
  EXPECT_EQ(refusal(post("/api/v1/studies", {{"base", kTiny}, {"sweep", {{"seed", {1}}}}, {"name", "x"}})),
            "400 unknown_field name");
  EXPECT_EQ(refusal(post("/api/v1/studies", {{"base", kTiny}, {"sweep", {{"saturation", {0.5, 7}}}}})),
            "400 out_of_range sweep.saturation");
  EXPECT_EQ(refusal(post("/api/v1/studies", {{"base", {{"width_mm", "wide"}}}, {"sweep", {{"seed", {1}}}}})),
            "400 wrong_type base.width_mm");

  const json square = {{"width_mm", 8}, {"height_mm", 8}};
  auto r = post("/api/v1/studies", {{"base", square}, {"sweep", {{"saturation", {0.0, 1.0}}, {"strain_rate_per_s", {0.5, 1.0}}, {"seed", {1, 2}}}}});
  ASSERT_EQ(r.status, 201) << r.body;
  const json study = r.json_body();
  EXPECT_EQ(study["job_count"], 8);
  EXPECT_EQ(study["job_ids"].size(), 8u);
  const auto sid = study["id"].get<std::int64_t>();
  const std::string base = "/api/v1/studies/" + std::to_string(sid);
  ASSERT_TRUE(wait_until([&] { return call("GET", base).json_body()["status"] == "succeeded"; }));
  const json got = call("GET", base).json_body();
  EXPECT_EQ(got["counts"]["succeeded"], 8);
  EXPECT_DOUBLE_EQ(got["progress"]["fraction"].get<double>(), 1.0);
  EXPECT_EQ(call("GET", "/api/v1/studies").json_body()["studies"].size(), 1u);
  EXPECT_EQ(call("GET", "/api/v1/jobs?study=" + std::to_string(sid)).json_body()["total"], 8);

  const json summary = call("GET", base + "/summary").json_body();
  EXPECT_EQ(summary["jobs"].size(), 8u);
  EXPECT_EQ(summary["groups"].size(), 4u);
  ASSERT_EQ(summary["series"].size(), 2u);  // one per strain rate
  EXPECT_EQ(summary["series"][0]["strain_rate_per_s"], 0.5);
  ASSERT_EQ(summary["series"][0]["points"].size(), 2u);
  EXPECT_NEAR(summary["series"][0]["points"][1]["tensile_strength_mpa"].get<double>(),
              porodem::testing::fake_tensile_strength_mpa(1.0, 1) + 0.005, 1e-9);
  auto csv = call("GET", base + "/summary?format=csv");
  EXPECT_EQ(csv.content_type.rfind("text/csv", 0), 0u);
  EXPECT_EQ(std::count(csv.body.begin(), csv.body.end(), '\n'), 9);

  // Cancelling a finished study cancels nothing; a running one, everything left.
  EXPECT_EQ(call("DELETE", base).json_body()["cancelled"], 0);
  open(ApiOptions{}, {}, porodem::testing::fake_runner(3000, 5));
  auto slow = post("/api/v1/studies", {{"base", kTiny}, {"sweep", {{"seed", {1, 2, 3}}}}});
  const std::string slow_base = "/api/v1/studies/" + std::to_string(slow.json_body()["id"].get<std::int64_t>());
  auto cancelled = call("DELETE", slow_base);
  ASSERT_EQ(cancelled.status, 200);
  EXPECT_EQ(cancelled.json_body()["cancelled"], 3);
  EXPECT_EQ(cancelled.json_body()["status"], "cancelled");
}

TEST_F(Dispatch, EventsStreamStartsWithTheCurrentState) {
  const auto id = submit();
  wait_finished(id);
  auto r = call("GET", "/api/v1/events?job=" + std::to_string(id));
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "text/event-stream");
  ASSERT_TRUE(r.events);
  const std::string first = r.events->take();
  EXPECT_EQ(first.rfind("retry: ", 0), 0u);
  EXPECT_NE(first.find("event: status\ndata: {"), std::string::npos);
  EXPECT_NE(first.find("\"status\":\"succeeded\""), std::string::npos);
  EXPECT_TRUE(r.events->take().empty());

  auto all = call("GET", "/api/v1/events");
  all.events->take();
  const auto other = submit({{"width_mm", 8}, {"height_mm", 8}, {"seed", 3}});
  wait_finished(other);
  ASSERT_TRUE(wait_until([&] { return all.events->subscription().wait(std::chrono::milliseconds(10)); }));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::string text = all.events->take();
  EXPECT_NE(text.find("event: progress"), std::string::npos);
  EXPECT_NE(text.find("\"status\":\"succeeded\""), std::string::npos);
  EXPECT_NE(text.find("\"id\":" + std::to_string(other)), std::string::npos);
  // The job filter hears nothing of the other job.
  EXPECT_EQ(r.events->take().find("\"id\":" + std::to_string(other)), std::string::npos);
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


// The site rules (api/site_guard.hpp): what a web page could send to a loopback service.
TEST_F(Dispatch, MutatingRequestsNeedJsonContentType) {
  const std::string body = kTiny.dump();
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", body, {{"Content-Type", "text/plain"}})),
            "415 unsupported_media_type");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", body,
                         {{"Content-Type", "application/x-www-form-urlencoded"}})),
            "415 unsupported_media_type");
  EXPECT_EQ(refusal(call("POST", "/api/v1/studies", body, {{"Content-Type", "multipart/form-data"}})),
            "415 unsupported_media_type");
  EXPECT_EQ(service_->store().count_jobs(JobFilter{}), 0) << "a refused POST created a job";
  EXPECT_EQ(call("POST", "/api/v1/jobs", body, {{"Content-Type", "Application/JSON; charset=utf-8"}}).status, 201);
  // A DELETE carries no body and needs no type.
  EXPECT_NE(call("DELETE", "/api/v1/jobs/1").status, 415);
}

TEST_F(Dispatch, CrossSiteOriginOnAMutatingRequestIsRefused) {
  Headers evil = {{"Host", "127.0.0.1:8080"}, {"Origin", "http://evil.example"}};
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", kTiny.dump(), evil)), "403 cross_origin");
  EXPECT_EQ(refusal(call("DELETE", "/api/v1/jobs/1", "", evil)), "403 cross_origin");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", kTiny.dump(),
                         {{"Host", "127.0.0.1:8080"}, {"Origin", "null"}})),
            "403 cross_origin");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", kTiny.dump(),
                         {{"Host", "127.0.0.1:8080"}, {"Sec-Fetch-Site", "cross-site"}})),
            "403 cross_origin");
  EXPECT_EQ(service_->store().count_jobs(JobFilter{}), 0);
  // Reading is not a mutation: the page cannot read the answer without CORS anyway.
  EXPECT_EQ(call("GET", "/api/v1/jobs", "", evil).status, 200);
  // The front end served by this server: same origin.
  EXPECT_EQ(call("POST", "/api/v1/jobs", kTiny.dump(),
                 {{"Host", "127.0.0.1:8080"}, {"Origin", "http://127.0.0.1:8080"}}).status, 201);
}

TEST_F(Dispatch, HostOutsideTheServersNamesIsRefused) {
  // DNS rebinding: the page's own name, resolved to 127.0.0.1.
  EXPECT_EQ(refusal(call("GET", "/api/v1/jobs", "", {{"Host", "evil.example:8080"}})), "403 host_not_allowed");
  EXPECT_EQ(refusal(call("GET", "/healthz", "", {{"Host", "192.168.1.7"}})), "403 host_not_allowed");
  for (const char* ok : {"127.0.0.1:8080", "localhost:8080", "LOCALHOST", "app.localhost:1", "[::1]:8080",
                         "127.0.0.2"})
    EXPECT_EQ(call("GET", "/healthz", "", {{"Host", ok}}).status, 200) << ok;

  ApiOptions options;
  options.site.bound_host = "10.0.0.5";
  options.site.allowed_hosts = {"lab-server.example"};
  open(options);
  EXPECT_EQ(call("GET", "/healthz", "", {{"Host", "10.0.0.5:8080"}}).status, 200);
  EXPECT_EQ(call("GET", "/healthz", "", {{"Host", "Lab-Server.example:8080"}}).status, 200);
  EXPECT_EQ(refusal(call("GET", "/healthz", "", {{"Host", "10.0.0.6:8080"}})), "403 host_not_allowed");
  EXPECT_EQ(refusal(call("GET", "/healthz", "", {{"Host", "other.example"}})), "403 host_not_allowed");

  options.site.bound_host = "0.0.0.0";
  options.site.allowed_hosts.clear();
  open(options);
  EXPECT_EQ(call("GET", "/healthz", "", {{"Host", "10.0.0.6:8080"}}).status, 200) << "an IP literal";
  EXPECT_EQ(refusal(call("GET", "/healthz", "", {{"Host", "rebind.example"}})), "403 host_not_allowed");
  options.site.allowed_hosts = {"*"};
  open(options);
  EXPECT_EQ(call("GET", "/healthz", "", {{"Host", "rebind.example"}}).status, 200);
}

TEST(HostOfAuthority, PortsBracketsCaseAndTrailingDot) {
  EXPECT_EQ(host_of_authority("Example.ORG:8080"), "example.org");
  EXPECT_EQ(host_of_authority("[::1]:8080"), "::1");
  EXPECT_EQ(host_of_authority("localhost."), "localhost");
  EXPECT_EQ(host_of_authority("127.0.0.1"), "127.0.0.1");
}

// The rule `serve` applies before it listens without a token, and the Host check applies.
TEST(LoopbackAddress, OnlyIpLiteralsOfTheLoopbackInterface) {
  for (const char* yes : {"127.0.0.1", "127.1.2.3", "::1", "0:0:0:0:0:0:0:1"})
    EXPECT_TRUE(is_loopback_address(yes)) << yes;
  for (const char* no : {"0.0.0.0", "::", "10.0.0.1", "128.0.0.1", "127.example.org", "localhost", ""})
    EXPECT_FALSE(is_loopback_address(no)) << no;
}

// Every refusal, whichever layer makes it, has this one shape (docs/API.md).
TEST(ErrorBody, CodeMessageAndFieldNullWhenNoneIsNamed) {
  EXPECT_EQ(error_body("queue_full", "full").dump(),
            R"({"error":{"code":"queue_full","field":null,"message":"full"}})");
  EXPECT_EQ(error_body("invalid_value", "bad", "seed").dump(),
            R"({"error":{"code":"invalid_value","field":"seed","message":"bad"}})");
  const Response r = error_response(413, "body_too_large", "too large");
  EXPECT_EQ(r.status, 413);
  EXPECT_EQ(r.json_body(), error_body("body_too_large", "too large"));
}


TEST_F(Dispatch, DuplicateKeysAreRefusedNamingTheKey) {
  auto r = call("POST", "/api/v1/jobs", R"({"seed": 1, "width_mm": 8, "seed": 2})");
  EXPECT_EQ(refusal(r), "400 duplicate_key seed");
  EXPECT_NE(r.json_body()["error"]["message"].get<std::string>().find("\"seed\""), std::string::npos);
  EXPECT_EQ(refusal(call("POST", "/api/v1/studies",
                         R"({"base": {"width_mm": 8, "width_mm": 9}, "sweep": {"seed": [1, 2]}})")),
            "400 duplicate_key base.width_mm");
  EXPECT_EQ(refusal(call("POST", "/api/v1/jobs", R"({"recompute": true, "recompute": false})")),
            "400 duplicate_key recompute");
  EXPECT_EQ(service_->store().count_jobs(JobFilter{}), 0);
  // The same key in two different objects is no duplicate.
  const auto two = call("POST", "/api/v1/studies",
                        R"({"base": {"width_mm": 8, "height_mm": 8}, "sweep": {"width_mm": [8, 10]}})");
  EXPECT_EQ(refusal(two).find("duplicate_key"), std::string::npos) << two.body;
}

TEST_F(Dispatch, InternalErrorsShowARequestIdAndNoInternals) {
  // Break the store under the service: every read of the jobs table now throws.
  {
    porodem::Database db(service_->options().data_dir + "/porodem.db");
    db.execute("ALTER TABLE jobs RENAME TO jobs_gone");
  }
  ::testing::internal::CaptureStderr();
  const auto r = call("GET", "/api/v1/jobs");
  const std::string log = ::testing::internal::GetCapturedStderr();
  ASSERT_EQ(r.status, 500) << r.body;
  const json e = r.json_body()["error"];
  EXPECT_EQ(e["code"], "internal");
  ASSERT_TRUE(e["request_id"].is_string());
  const std::string id = e["request_id"];
  EXPECT_EQ(r.headers.at("X-Request-Id"), id);
  EXPECT_EQ(r.body.find("no such table"), std::string::npos) << r.body;
  EXPECT_EQ(r.body.find("SQLite"), std::string::npos) << r.body;
  // The log has what the client does not, under the same id.
  EXPECT_NE(log.find(id), std::string::npos) << log;
  EXPECT_NE(log.find("no such table"), std::string::npos) << log;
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


TEST_F(Dispatch, LowFreeSpaceRefusesNewJobsWith507AndShowsInHealthAndMetrics) {
  auto h = call("GET", "/healthz").json_body();
  EXPECT_EQ(h["status"], "ok");
  EXPECT_GT(h["storage"]["free_bytes"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(h["storage"]["accepting_jobs"], true);
  const auto id = submit();
  wait_finished(id);

  ServiceOptions tight;
  tight.min_free_bytes = std::uint64_t{1} << 62;  // more than any disk has
  open(ApiOptions{}, tight);
  const auto r = post("/api/v1/jobs", kTiny);
  EXPECT_EQ(refusal(r), "507 insufficient_storage");
  EXPECT_NE(r.json_body()["error"]["message"].get<std::string>().find("free on the data folder"),
            std::string::npos);
  EXPECT_EQ(refusal(post("/api/v1/studies", {{"base", kTiny}, {"sweep", {{"seed", {1, 2}}}}})),
            "507 insufficient_storage");
  EXPECT_EQ(service_->store().count_jobs(JobFilter{}), 0);
  h = call("GET", "/healthz").json_body();
  EXPECT_EQ(h["status"], "degraded");
  EXPECT_EQ(h["storage"]["accepting_jobs"], false);
  const std::string m = call("GET", "/metrics").body;
  for (const char* name : {"porodem_data_free_bytes ", "porodem_results_bytes ", "porodem_data_min_free_bytes "})
    EXPECT_NE(m.find(std::string("\n") + name), std::string::npos) << name;
  // Reading goes on.
  EXPECT_EQ(call("GET", "/api/v1/jobs").status, 200);
}

TEST_F(Dispatch, CalibrationsRoutesRefusalsAndEvents) {
  // The fake solver's E is 30 GPa whatever the parameters: a target of 30 is met at once.
  const json body = {{"base", kTiny}, {"free", {"contact_modulus_gpa"}},
                     {"targets", {{"elastic_modulus_gpa", 30.0}}}, {"seeds", {1, 2}}};
  auto r = post("/api/v1/calibrations", body);
  ASSERT_EQ(r.status, 201) << r.body;
  const auto id = r.json_body()["id"].get<std::int64_t>();
  EXPECT_EQ(r.headers["Location"], "/api/v1/calibrations/" + std::to_string(id));
  for (const char* k : {"status", "parameters", "iterations", "progress", "result_parameters", "stop_reason"})
    EXPECT_TRUE(r.json_body().contains(k)) << k;
  auto events = call("GET", "/api/v1/events?calibration=" + std::to_string(id));
  ASSERT_EQ(events.status, 200);
  EXPECT_NE(events.events->take().find("event: calibration\ndata: {"), std::string::npos);

  json c;
  ASSERT_TRUE(wait_until([&] {
    c = call("GET", "/api/v1/calibrations/" + std::to_string(id)).json_body();
    return c["status"] != "running";
  }));
  EXPECT_EQ(c["status"], "succeeded");
  EXPECT_EQ(c["stop_reason"], "converged");
  EXPECT_EQ(c["iterations"].size(), 1u);
  EXPECT_DOUBLE_EQ(c["iterations"][0]["targets"]["elastic_modulus_gpa"]["mean"].get<double>(), 30.0);
  EXPECT_EQ(c["parameters"]["contact_modulus_gpa"], 27.0);
  // The stored status can change just before its event is published: wait for the event.
  std::string seen;
  EXPECT_TRUE(wait_until([&] {
    seen += events.events->take();
    return seen.find("\"status\":\"succeeded\"") != std::string::npos;
  })) << seen;

  const json list = call("GET", "/api/v1/calibrations").json_body();
  EXPECT_EQ(list["total"], 1);
  EXPECT_FALSE(list["calibrations"][0].contains("iterations"));
  EXPECT_EQ(refusal(call("DELETE", "/api/v1/calibrations/" + std::to_string(id))), "409 already_finished");
  EXPECT_EQ(refusal(call("GET", "/api/v1/calibrations/99")), "404 calibration_not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/calibrations/1/x")), "404 not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/events?calibration=99")), "404 calibration_not_found");
  EXPECT_EQ(refusal(call("PUT", "/api/v1/calibrations")), "405 method_not_allowed");
  json bad = body;
  bad["free"] = {"friction_angle_deg"};
  EXPECT_EQ(refusal(post("/api/v1/calibrations", bad)), "400 out_of_range free[0]");
  bad = body;
  bad["targets"] = {{"elastic_modulus_gpa", "high"}};
  EXPECT_EQ(refusal(post("/api/v1/calibrations", bad)), "400 out_of_range targets.elastic_modulus_gpa");
  bad = body;
  bad["base"]["width_mm"] = 1e5;
  EXPECT_EQ(refusal(post("/api/v1/calibrations", bad)), "400 out_of_range base.width_mm");
  EXPECT_EQ(refusal(call("POST", "/api/v1/calibrations", "[1]")), "400 invalid_json");
}

// The reproduction on the fake solver (f_t = 2 + alpha_q + 0.01 seed MPa, E = 30 GPa): the
// quick plan's five jobs through the queue, its rows and verdicts, the report, the list.
TEST_F(Dispatch, ReproductionCreateGetListReport) {
  const auto created = post("/api/v1/reproductions", {{"quick", true}});
  ASSERT_EQ(created.status, 201) << created.body;
  const json c = created.json_body();
  EXPECT_EQ(created.headers.at("Location"), "/api/v1/reproductions/" + c["id"].dump());
  EXPECT_EQ(c["quick"], true);
  EXPECT_EQ(c["seeds"], json({1}));
  EXPECT_EQ(c["progress"]["jobs_total"], 5);
  EXPECT_EQ(c["studies"].size(), 3u);
  EXPECT_EQ(c["report_url"], "/api/v1/reproductions/" + c["id"].dump() + "/report.html");
  // Its studies are ordinary studies, its jobs ordinary jobs.
  const auto tension = call("GET", "/api/v1/studies/" + c["studies"]["tension"].dump()).json_body();
  EXPECT_EQ(tension["job_count"], 3);
  EXPECT_EQ(tension["base"]["width_mm"], 25.0);

  const std::string path = "/api/v1/reproductions/" + c["id"].dump();
  json r;
  ASSERT_TRUE(wait_until([&] {
    r = call("GET", path).json_body();
    return r["status"] == "succeeded";
  }));
  EXPECT_EQ(r["progress"]["jobs_done"], 5);
  EXPECT_EQ(r["progress"]["fraction"], 1.0);
  EXPECT_EQ(r["jobs"].size(), 5u);
  EXPECT_FALSE(r["solver"]["solver_id"].get<std::string>().empty());
  EXPECT_FALSE(r["solver"]["job_solver_ids"].empty());
  std::map<std::string, json> rows;
  for (const auto& row : r["rows"]) rows[row["id"].get<std::string>()] = row;
  const json& ft = rows.at("dry_tensile_strength_dyn");
  EXPECT_EQ(ft["verdict"], "differs");  // 2.01 MPa against 2.70
  EXPECT_NEAR(ft["ours"]["mean"].get<double>(), 2.01, 1e-9);
  EXPECT_NEAR(ft["difference"].get<double>(), (2.01 / 2.7 - 1) * 100, 1e-9);
  ASSERT_EQ(ft["job_ids"].size(), 1u);
  EXPECT_EQ(call("GET", "/api/v1/jobs/" + ft["job_ids"][0].dump()).json_body()["params"]["saturation"], 0.0);
  // Saturated 3.01 against dry 2.01: +49.75 %, the paper's +5 %.
  EXPECT_NEAR(rows.at("saturated_strength_change_dyn")["ours"]["mean"].get<double>(), (3.01 / 2.01 - 1) * 100, 1e-9);
  EXPECT_EQ(rows.at("saturated_strength_change_dyn")["verdict"], "differs");
  // mu_q halved changes nothing in the fake: 0 % against the paper's -1 %, within 5 points.
  EXPECT_EQ(rows.at("halved_viscosity_change_dyn")["verdict"], "agrees");
  // The quick plan has no quasi-static case; the fake writes no permeability.
  EXPECT_EQ(rows.at("dry_tensile_strength_qs")["verdict"], "not_run");
  EXPECT_EQ(rows.at("permeability")["verdict"], "no_result");
  EXPECT_GT(r["verdicts"]["differs"].get<int>(), 0);

  const auto list = call("GET", "/api/v1/reproductions");
  ASSERT_EQ(list.status, 200);
  EXPECT_EQ(list.json_body()["total"], 1);
  EXPECT_EQ(list.json_body()["reproductions"][0]["id"], c["id"]);
  EXPECT_FALSE(list.json_body()["reproductions"][0].contains("rows"));
  EXPECT_EQ(list.json_body()["reproductions"][0]["status"], "succeeded");

  const auto report = call("GET", path + "/report.html");
  ASSERT_EQ(report.status, 200);
  EXPECT_EQ(report.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(report.body.find("http://"), std::string::npos);
  EXPECT_EQ(report.body.find("https://"), std::string::npos);
  std::size_t svgs = 0;
  for (auto at = report.body.find("<svg"); at != std::string::npos; at = report.body.find("<svg", at + 1)) ++svgs;
  EXPECT_EQ(svgs, 5u);
  EXPECT_EQ(report.body.find("no result to draw yet"), std::string::npos);
  EXPECT_NE(report.body.find("row-dry_tensile_strength_dyn"), std::string::npos);
  // Served again from the cache: the same bytes.
  EXPECT_EQ(call("GET", path + "/report.html").body, report.body);

  // The same request again shares every result: finished at once.
  const auto again = post("/api/v1/reproductions", {{"quick", true}});
  ASSERT_EQ(again.status, 201);
  EXPECT_EQ(again.json_body()["status"], "succeeded");
  EXPECT_EQ(call("GET", "/api/v1/reproductions").json_body()["reproductions"][0]["id"], again.json_body()["id"]);
}

// The full plan (one seed here): every case of the paper, no row left not run. The fake
// writes no permeability, damage onset or crack pattern: those rows have no result.
TEST_F(Dispatch, ReproductionFullPlanRunsEveryCase) {
  const auto created = post("/api/v1/reproductions", {{"seeds", {7}}});
  ASSERT_EQ(created.status, 201) << created.body;
  const json c = created.json_body();
  EXPECT_EQ(c["quick"], false);
  EXPECT_EQ(c["progress"]["jobs_total"], 5 * 2 + 2 + 1);
  json r;
  ASSERT_TRUE(wait_until([&] {
    r = call("GET", "/api/v1/reproductions/" + c["id"].dump()).json_body();
    return r["status"] == "succeeded";
  }, 60));
  EXPECT_EQ(r["verdicts"]["not_run"], 0);
  EXPECT_EQ(r["verdicts"]["pending"], 0);
  std::set<std::string> without;
  for (const auto& row : r["rows"]) {
    if (row["verdict"] == "no_result") without.insert(row["id"].get<std::string>());
    else EXPECT_TRUE(row["ours"].is_object()) << row["id"];
  }
  EXPECT_EQ(without, (std::set<std::string>{"permeability", "dry_damage_onset_qs", "dry_damage_onset_dyn",
                                            "dry_single_macro_crack_qs", "dry_single_macro_crack_dyn"}));
  // f_t of the fake at alpha_q 0.3 and seed 7: 2.37 MPa, at both rates.
  for (const auto& j : r["jobs"]) {
    if (j["study"] == "tension" && j["saturation"] == 0.3) {
      EXPECT_NEAR(j["tensile_strength_mpa"].get<double>(), 2.37, 1e-9);
    }
  }
  EXPECT_EQ(call("GET", "/api/v1/studies/" + r["studies"]["tension"].dump()).json_body()["base"], json::object());
}

TEST_F(Dispatch, ReproductionRefusals) {
  EXPECT_EQ(refusal(post("/api/v1/reproductions", {{"quick", 1}})), "400 wrong_type quick");
  EXPECT_EQ(refusal(post("/api/v1/reproductions", {{"seeds", json::array()}})), "400 out_of_range seeds");
  EXPECT_EQ(refusal(post("/api/v1/reproductions", {{"seeds", {1, 2, 3, 4, 5, 6}}})), "400 out_of_range seeds");
  EXPECT_EQ(refusal(post("/api/v1/reproductions", {{"seeds", {1, 1}}})), "400 invalid_value seeds[1]");
  EXPECT_EQ(refusal(post("/api/v1/reproductions", {{"seeds", {"one"}}})), "400 wrong_type seeds[0]");
  EXPECT_EQ(refusal(post("/api/v1/reproductions", {{"fast", true}})), "400 unknown_field fast");
  EXPECT_EQ(refusal(call("POST", "/api/v1/reproductions", "[1]")), "400 invalid_json");
  EXPECT_EQ(refusal(call("POST", "/api/v1/reproductions", "{\"quick\": true, \"quick\": false}")),
            "400 duplicate_key quick");
  const auto msg = post("/api/v1/reproductions", {{"seeds", json::array()}}).json_body()["error"]["message"];
  EXPECT_NE(msg.get<std::string>().find("1 to 5"), std::string::npos) << msg;
  // Nothing was stored by a refusal.
  EXPECT_EQ(call("GET", "/api/v1/reproductions").json_body()["total"], 0);
  EXPECT_EQ(call("GET", "/api/v1/studies").json_body()["total"], 0);

  EXPECT_EQ(refusal(call("GET", "/api/v1/reproductions/99")), "404 reproduction_not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/reproductions/99/report.html")), "404 reproduction_not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/reproductions/x")), "404 reproduction_not_found");
  EXPECT_EQ(refusal(call("GET", "/api/v1/reproductions/1/other")), "404 not_found");
  EXPECT_EQ(refusal(call("DELETE", "/api/v1/reproductions/1")), "405 method_not_allowed");
  EXPECT_EQ(refusal(call("GET", "/api/v1/reproductions?limit=-1")), "400 invalid_query limit");

  // No room in the queue for the quick plan's five jobs: 429, nothing stored.
  ServiceOptions small_queue;
  small_queue.max_queue = 4;
  open(ApiOptions{}, small_queue);
  const auto full = post("/api/v1/reproductions", {{"quick", true}});
  EXPECT_EQ(refusal(full), "429 queue_full");
  EXPECT_EQ(full.headers.at("Retry-After"), "10");
  EXPECT_EQ(call("GET", "/api/v1/studies").json_body()["total"], 0);

  // With a token, creating needs it.
  ApiOptions secured;
  secured.token = "s3cret";
  open(secured);
  EXPECT_EQ(refusal(post("/api/v1/reproductions", {{"quick", true}})), "401 unauthorized");
  EXPECT_EQ(call("GET", "/api/v1/reproductions").status, 200);
}

TEST_F(Dispatch, OpenApiDeclaresOperationIdsSecurityAndServers) {
  const json doc = call("GET", "/api/v1/openapi.json").json_body();
  ASSERT_TRUE(doc["servers"].is_array());
  EXPECT_FALSE(doc["servers"].empty());
  EXPECT_TRUE(doc["paths"].contains("/api/v1/calibrations/{id}"));
  for (const char* path : {"/api/v1/reproductions", "/api/v1/reproductions/{id}", "/api/v1/reproductions/{id}/report.html"})
    EXPECT_TRUE(doc["paths"].contains(path)) << path;
  std::set<std::string> ids;
  for (const auto& [path, item] : doc["paths"].items())
    for (const auto& [method, op] : item.items()) {
      ASSERT_TRUE(op.contains("operationId")) << method << " " << path;
      EXPECT_TRUE(ids.insert(op["operationId"].get<std::string>()).second) << op["operationId"];
      ASSERT_TRUE(op.contains("security")) << method << " " << path;
      // Nothing on reads; this service has no token, so the writes declare it optional.
      if (method == "get") EXPECT_TRUE(op["security"].empty()) << path;
      else
        EXPECT_EQ(op["security"], json::array({json::object(), {{"bearer", json::array()}}}))
            << method << " " << path;
    }
}

TEST_F(Dispatch, OpenApiSecurityOfWritesIsWhatTheServiceChecks) {
  const json required = json::array({{{"bearer", json::array()}}});
  const json optional = json::array({json::object(), {{"bearer", json::array()}}});
  for (const std::string token : {"", "s3cret"}) {
    SCOPED_TRACE(token.empty() ? "without a token" : "with a token");
    ApiOptions options;
    options.token = token;
    open(options);
    const json doc = call("GET", "/api/v1/openapi.json").json_body();
    const json& submit = doc.at("paths").at("/api/v1/jobs").at("post");
    EXPECT_EQ(submit["security"], token.empty() ? optional : required);
    EXPECT_EQ(submit["responses"].contains("401"), !token.empty());
    for (const auto& [path, item] : doc["paths"].items())
      for (const auto& [method, op] : item.items())
        if (method != "get") {
          EXPECT_EQ(op["security"], submit["security"]) << method << " " << path;
        }
    // A write without a token is accepted exactly when the document says it may be.
    bool token_optional = false;
    for (const auto& alternative : submit["security"]) token_optional |= alternative.empty();
    const auto r = post("/api/v1/jobs", kTiny);
    EXPECT_EQ(r.status == 201, token_optional) << r.body;
    EXPECT_EQ(r.status == 401, !token_optional) << r.body;
  }
}

}  // namespace
}  // namespace porodem::api

// --- Checkpoints and continuations ----------------------------------------------------

namespace porodem::api {
namespace {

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
