// The fixture of the api tests (suite Dispatch): an Api on a JobService whose jobs run on
// the fake solver into real HDF5 result files, called without sockets, and the calls and
// checks every route test makes (call, post, refusal as "400 code field", submit, wait).
#pragma once

#include <memory>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "api/api.hpp"
#include "jobs/service_fixture.hpp"

namespace porodem::api {

inline const nlohmann::json kTiny = {{"width_mm", 8}, {"height_mm", 8}, {"strain_rate_per_s", 1.0}};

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
  Response post(const std::string& target, const nlohmann::json& body) { return call("POST", target, body.dump()); }

  // Status, code and field of a refusal, as "400 wrong_type saturation".
  std::string refusal(const Response& r) {
    const nlohmann::json j = r.json_body();
    if (!j.is_object() || !j.contains("error")) return std::to_string(r.status) + " (no error body)";
    const auto& e = j["error"];
    EXPECT_TRUE(e.contains("message") && e["message"].is_string() && !e["message"].get<std::string>().empty());
    return std::to_string(r.status) + " " + e["code"].get<std::string>() +
           (e["field"].is_string() ? " " + e["field"].get<std::string>() : "");
  }

  std::int64_t submit(nlohmann::json fields = kTiny) {
    const auto r = post("/api/v1/jobs", fields);
    EXPECT_EQ(r.status, 201) << r.body;
    return r.json_body()["id"].get<std::int64_t>();
  }

  nlohmann::json wait_finished(std::int64_t id) {
    nlohmann::json j;
    EXPECT_TRUE(porodem::testing::wait_until([&] {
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

}  // namespace porodem::api
