// The study routes through dispatch: sweeps submitted, summarised (JSON and CSV) and
// cancelled, and the queue and study limits.
#include <algorithm>
#include <chrono>

#include <gtest/gtest.h>

#include "api/dispatch_fixture.hpp"

namespace porodem::api {
namespace {

using nlohmann::json;
using porodem::testing::wait_until;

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

}  // namespace
}  // namespace porodem::api
