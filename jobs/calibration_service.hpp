// Calibrations as a kind of work beside jobs and studies: each iteration is a study over
// the seeds (one per job kind the targets need) run by the JobService, so it runs on the
// local workers or on Slurm and reuses cached results. A thread of its own follows the job
// events and, when an iteration's studies have finished, measures them and submits the next
// guess (calibration.hpp), or stops: converged, iteration limit, a target out of reach, a
// failed job. Everything is in the store before it happens, so a restart carries on where
// the killed process was.
//
// The state JSON of a calibration:
//   {"iterations": [{"index", "from", "parameters": {free: value}, "studies": {kind: id},
//                    "status": "running" | "measured", "targets": {name: {mean, std, min,
//                    max, n, error, values: [{seed, job_id, value}]}}, "max_error"}],
//    "jacobian": [[d log target / d log free]], "best": index | null}
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "jobs/job_service.hpp"

namespace porodem {

// At most this many calibrations run at once; more are refused (429 too_many_calibrations).
inline constexpr std::size_t kMaxRunningCalibrations = 4;

class CalibrationService {
 public:
  explicit CalibrationService(JobService& jobs);
  ~CalibrationService();
  CalibrationService(const CalibrationService&) = delete;
  CalibrationService& operator=(const CalibrationService&) = delete;

  void start();
  void stop();

  // Validates (InputError), stores, submits the first iteration; returns the calibration's JSON.
  nlohmann::json submit(const nlohmann::json& body);
  // The JSON the API shows (status, parameters, iterations, progress, ...).
  std::optional<nlohmann::json> get(std::int64_t id);
  nlohmann::json list(std::int64_t limit, std::int64_t offset);
  // Stops a running calibration and cancels its current studies.
  CancelOutcome cancel(std::int64_t id);

  // One pass over the running calibrations (the thread calls it; tests may too).
  void advance_all();
  // A job has finished: look at the calibrations now rather than at the next tick.
  void wake();

 private:
  void run();
  void advance(const CalibrationRecord& record);
  void submit_missing_studies(std::int64_t id, const nlohmann::json& request, nlohmann::json& iteration);
  void finish(std::int64_t id, JobStatus status, const std::string& reason, const std::string& message,
              const nlohmann::json& state);
  nlohmann::json view(const CalibrationRecord& record);
  void publish(std::int64_t id);

  JobService& jobs_;
  std::mutex mutex_;  // one calibration changes at a time (the thread, submit and cancel)
  std::map<std::int64_t, std::string> published_;  // last progress published, per calibration
  std::atomic<bool> stopping_{false};
  std::mutex wake_mutex_;
  std::condition_variable wake_cv_;
  bool woken_ = false;
  std::thread thread_;
};

}  // namespace porodem
