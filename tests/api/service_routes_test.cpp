// What the service says about itself through dispatch: /healthz, /metrics, the OpenAPI
// document's paths and /api/v1/parameters, and low free space showing in them.
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "api/dispatch_fixture.hpp"

namespace porodem::api {
namespace {

using nlohmann::json;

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

}  // namespace
}  // namespace porodem::api
