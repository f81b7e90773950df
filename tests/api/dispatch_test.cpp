// api::Api::dispatch without sockets: the refusals every route shares (with their status,
// code and field), the bearer token, duplicate keys and internal errors. The routes of each
// group are tested beside it (job_routes_test.cpp, study_routes_test.cpp, ...).
#include <gtest/gtest.h>

#include "api/dispatch_fixture.hpp"
#include "jobs/store/sqlite_database.hpp"

namespace porodem::api {
namespace {

using nlohmann::json;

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

}  // namespace
}  // namespace porodem::api
