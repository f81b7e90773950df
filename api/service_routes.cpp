// What the service says about itself: /healthz (with storage), /metrics (Prometheus text,
// with storage and stalled jobs) and /api/v1/parameters (the field table, the presets, the
// calibration table and the service's limits, from which the browser builds its forms).
#include "api/api.hpp"

#include <cstdio>

#include "jobs/calibration/calibration.hpp"
#include "jobs/calibration/calibration_service.hpp"
#include "solver/parameters.hpp"
#include "solver/simulation.hpp"

namespace porodem::api {
namespace {

nlohmann::json parameter_table() {
  nlohmann::json rows = nlohmann::json::array();
  const Parameters defaults;
  for (const auto& f : parameter_fields()) {
    nlohmann::json row = {{"name", std::string(f.name)},
                          {"unit", std::string(f.unit)},
                          {"description", std::string(f.description)},
                          {"group", std::string(f.group)}};
    row["default"] = field_value(defaults, f);
    if (f.nullable) {
      row["nullable"] = true;
      row["unset"] = std::string(f.unset);
    }
    if (!f.keyword.empty()) row["keyword"] = std::string(f.keyword);
    row["primary"] = f.primary;
    if (!f.paper.empty()) row["paper"] = std::string(f.paper);
    if (!f.choices.empty()) {
      row["type"] = "string";
      for (auto c : f.choices) row["choices"].push_back(std::string(c));
    } else {
      row["type"] = std::holds_alternative<std::int64_t Parameters::*>(f.member) ? "integer" : "number";
      row["min"] = f.min;
      row["max"] = f.max;
    }
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json preset_table() {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& p : parameter_presets())
    rows.push_back({{"name", std::string(p.name)}, {"label", std::string(p.label)},
                    {"description", std::string(p.description)}, {"params", p.params}, {"sweep", p.sweep}});
  return rows;
}

// What a calibration may vary and aim at, and its limits (the browser's form is built from it).
nlohmann::json calibration_table() {
  nlohmann::json free = nlohmann::json::array(), targets = nlohmann::json::array();
  for (const auto& f : free_parameters()) free.push_back(std::string(f.name));
  for (const auto& t : calibration_targets())
    targets.push_back({{"name", std::string(t.name)}, {"unit", std::string(t.unit)},
                       {"label", std::string(t.label)}, {"kind", std::string(to_string(t.kind))}});
  return {{"free", free},
          {"targets", targets},
          {"limits", {{"max_seeds", kMaxCalibrationSeeds},
                      {"max_iterations", kMaxCalibrationIterations},
                      {"default_iterations", kDefaultCalibrationIterations},
                      {"min_tolerance", kMinCalibrationTolerance},
                      {"max_tolerance", kMaxCalibrationTolerance},
                      {"max_running", kMaxRunningCalibrations}}}};
}

}  // namespace

Response Api::parameters() {
  return Response::json(200, {{"fields", parameter_table()},
                              {"presets", preset_table()},
                              {"calibration", calibration_table()},
                              {"limits", {{"max_particles_per_job", kMaxParticlesPerJob},
                                          {"max_jobs_per_study", service_.options().max_jobs_per_study},
                                          {"max_queue", service_.options().max_queue},
                                          {"max_body_bytes", options_.max_body_bytes}}}});
}

Response Api::health() {
  nlohmann::json h = {{"status", "ok"},
                      {"version", code_version()},
                      {"schema_version", service_.schema_version()},
                      {"workers", service_.executor().workers()},
                      {"running", service_.executor().running()},
                      {"queued", service_.executor().queued()}};
  const StorageState st = service_.storage();
  h["storage"] = {{"free_bytes", st.free_bytes},
                  {"results_bytes", st.results_bytes},
                  {"min_free_bytes", st.min_free_bytes},
                  {"accepting_jobs", !st.low()}};
  if (st.low()) h["status"] = "degraded";
  return Response::json(200, h);
}

Response Api::metrics() {
  const StoreMetrics m = service_.store_metrics();
  std::string s;
  auto metric = [&](const char* name, const char* type, const char* help) {
    s += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n";
  };
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  metric("porodem_queue_depth", "gauge", "Jobs queued, waiting for a worker.");
  s += "porodem_queue_depth " + std::to_string(m.counts.queued) + "\n";
  metric("porodem_jobs_running", "gauge", "Jobs running now.");
  s += "porodem_jobs_running " + std::to_string(m.counts.running) + "\n";
  metric("porodem_workers", "gauge", "Worker threads of the local executor.");
  s += "porodem_workers " + std::to_string(service_.executor().workers()) + "\n";
  metric("porodem_jobs_finished_total", "counter", "Jobs finished, by final status (all time).");
  s += "porodem_jobs_finished_total{status=\"succeeded\"} " + std::to_string(m.counts.succeeded) + "\n";
  s += "porodem_jobs_finished_total{status=\"failed\"} " + std::to_string(m.counts.failed) + "\n";
  s += "porodem_jobs_finished_total{status=\"cancelled\"} " + std::to_string(m.counts.cancelled) + "\n";
  metric("porodem_jobs_failed_total", "counter", "Jobs that failed (all time).");
  s += "porodem_jobs_failed_total " + std::to_string(m.counts.failed) + "\n";
  metric("porodem_job_duration_seconds", "histogram",
         "Wall time of computed (not reused) succeeded jobs.");
  for (std::size_t i = 0; i < m.duration_bucket_le.size(); ++i)
    s += "porodem_job_duration_seconds_bucket{le=\"" + num(m.duration_bucket_le[i]) + "\"} " +
         std::to_string(m.duration_bucket_count[i]) + "\n";
  s += "porodem_job_duration_seconds_bucket{le=\"+Inf\"} " + std::to_string(m.duration_count) + "\n";
  s += "porodem_job_duration_seconds_sum " + num(m.duration_sum_s) + "\n";
  s += "porodem_job_duration_seconds_count " + std::to_string(m.duration_count) + "\n";
  metric("porodem_job_resumes_total", "counter",
         "Runs that continued a checkpoint instead of starting from step 0 (all time).");
  s += "porodem_job_resumes_total " + std::to_string(m.resumes) + "\n";
  metric("porodem_jobs_resumed_total", "counter", "Jobs that resumed from a checkpoint at least once.");
  s += "porodem_jobs_resumed_total " + std::to_string(m.resumed_jobs) + "\n";
  metric("porodem_jobs_stalled", "gauge",
         "Running jobs whose progress has not moved for the service's stall time.");
  s += "porodem_jobs_stalled " + std::to_string(service_.stalled_count()) + "\n";
  const StorageState st = service_.storage();
  metric("porodem_data_free_bytes", "gauge", "Free space on the data folder's file system.");
  s += "porodem_data_free_bytes " + std::to_string(st.free_bytes) + "\n";
  metric("porodem_data_min_free_bytes", "gauge", "Below this free space new jobs are refused (507).");
  s += "porodem_data_min_free_bytes " + std::to_string(st.min_free_bytes) + "\n";
  metric("porodem_results_bytes", "gauge", "Size of the result files (recounted every 10 s).");
  s += "porodem_results_bytes " + std::to_string(st.results_bytes) + "\n";
  metric("porodem_event_subscribers", "gauge", "Open event streams.");
  s += "porodem_event_subscribers " + std::to_string(service_.events().subscribers()) + "\n";
  metric("porodem_http_responses_total", "counter", "API responses by status class (this process).");
  s += "porodem_http_responses_total{class=\"2xx\"} " + std::to_string(responses_2xx_.load()) + "\n";
  s += "porodem_http_responses_total{class=\"4xx\"} " + std::to_string(responses_4xx_.load()) + "\n";
  s += "porodem_http_responses_total{class=\"5xx\"} " + std::to_string(responses_5xx_.load()) + "\n";
  return Response::text(200, s, "text/plain; version=0.0.4; charset=utf-8");
}

}  // namespace porodem::api
