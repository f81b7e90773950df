// The REST API of the service: dispatch(request) -> response, no sockets. Routes, JSON
// shapes, validation and refusals (docs/API.md); every refusal is
// {"error": {"code", "message", "field"}} with a 4xx status.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <cstddef>
#include <list>
#include <mutex>
#include <string>
#include <utility>

#include "api/http_message.hpp"
#include "api/site_guard.hpp"
#include "jobs/calibration/calibration_service.hpp"
#include "jobs/job_service.hpp"
#include "jobs/results/result_file.hpp"

namespace porodem::api {

struct ApiOptions {
  std::string token;                       // empty: no authentication
  std::size_t max_body_bytes = 1 << 20;    // 1 MiB
  std::size_t max_list = 1000;             // largest ?limit= of a list
  std::size_t body_cache_bytes = 64 << 20; // rendered curves kept in memory
  SiteGuard site;                          // Host, Origin and Content-Type rules
};

class Api {
 public:
  // The two services it answers for: the jobs and, a client of those, the calibrations.
  Api(JobService& service, CalibrationService& calibrations, ApiOptions options);

  Response dispatch(const Request& request);

  const ApiOptions& options() const { return options_; }

 private:
  struct Route;
  Response route(const Request& request);
  Response jobs_collection(const Request& r, const Target& t);
  Response job_resource(const Request& r, const Target& t, const std::vector<std::string>& seg);
  // DELETE /api/v1/jobs/{id}?purge=true: the stored result files, not the job.
  Response purge_job(std::int64_t id);
  Response continue_job(std::int64_t id, const Request& r);
  Response studies_collection(const Request& r, const Target& t);
  Response study_resource(const Request& r, const Target& t, const std::vector<std::string>& seg);
  Response calibrations_collection(const Request& r, const Target& t);
  Response calibration_resource(const Request& r, const Target& t, const std::vector<std::string>& seg);
  // The paper's cases as studies, with rows, verdicts and the HTML report (jobs/reproduction/reproduction.hpp).
  Response reproductions_collection(const Request& r, const Target& t);
  Response reproduction_resource(const Request& r, const Target& t, const std::vector<std::string>& seg);
  Response events(const Target& t);
  Response metrics();
  Response health();
  // The field table, presets, calibration table and limits the browser builds its forms from.
  Response parameters();
  // A job as every route shows it, with the wall-time limit that applies to it.
  nlohmann::json job_json(const JobRecord& job) const;
  ResultFile result_of(const JobRecord& job);
  // A rendered answer from a complete result file (immutable): built once, then served.
  std::shared_ptr<const std::string> cached(const std::string& key,
                                            const std::function<std::string()>& render);
  // Drops the open file and the rendered bodies of a result file that was deleted (purged).
  void forget_result(const std::string& path);

  JobService& service_;
  CalibrationService& calibrations_;
  ApiOptions options_;
  // Opened result files (immutable once complete): a curve request skips the HDF5 open.
  std::mutex results_mutex_;
  std::list<std::pair<std::string, ResultFile>> results_;
  std::list<std::pair<std::string, std::shared_ptr<const std::string>>> bodies_;
  std::size_t bodies_bytes_ = 0;
  std::atomic<std::uint64_t> responses_2xx_{0}, responses_4xx_{0}, responses_5xx_{0};
};

// JSON of a job and of a study, as every route shows them.
// `time_limit_s`: the limit that applies (else the job's own, or null).
nlohmann::json job_to_json(const JobRecord& job, std::optional<double> time_limit_s = std::nullopt);
nlohmann::json study_to_json(const StudyRecord& study, const StatusCounts& counts,
                             const std::vector<JobRecord>* jobs);
// The OpenAPI 3 document of this API (parameters from parameters_schema()). `token_required`:
// the service checks a bearer token on POST and DELETE (it was started with one); without,
// those operations declare the token optional.
nlohmann::json openapi_document(bool token_required);

}  // namespace porodem::api
