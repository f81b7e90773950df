// The reproduction routes through dispatch on the fake solver: the quick and the full
// plan, their rows, verdicts and HTML report, and every refusal.
#include <gtest/gtest.h>

#include "api/dispatch_fixture.hpp"

namespace porodem::api {
namespace {

using nlohmann::json;
using porodem::testing::wait_until;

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

}  // namespace
}  // namespace porodem::api
