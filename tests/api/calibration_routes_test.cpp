// The calibration routes through dispatch on the fake solver: create, follow its events,
// get, list, and every refusal.
#include <gtest/gtest.h>

#include "api/dispatch_fixture.hpp"
#include "api/event_stream.hpp"

namespace porodem::api {
namespace {

using nlohmann::json;
using porodem::testing::wait_until;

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

}  // namespace
}  // namespace porodem::api
