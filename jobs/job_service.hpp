// The job service: what the API talks to. Accepts jobs and studies (validated, committed to
// the store before it returns), hands them to the Executor, keeps live progress in memory
// (and throttled in the store), publishes events, and restores the queue on start: jobs
// that a killed process left running are queued again.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "jobs/event_bus.hpp"
#include "jobs/executor.hpp"
#include "jobs/job_input.hpp"
#include "jobs/job_store.hpp"

namespace porodem {

class CalibrationService;

struct ServiceOptions {
  std::string data_dir = "data";          // holds porodem.db and results/
  std::size_t max_queue = 5000;           // queued jobs beyond which submissions are refused
  std::size_t max_jobs_per_study = 500;
  double progress_store_interval_s = 1.0; // progress reaches the store at most this often
  std::string code_version;               // stored with each job; part of the reuse key
};

struct StudyCreated {
  StudyRecord study;
  std::vector<std::int64_t> job_ids;
  std::size_t reused = 0;
};

enum class CancelOutcome { not_found, already_finished, cancelled };

class JobService final : public ExecutionListener {
 public:
  JobService(ServiceOptions options, std::unique_ptr<Executor> executor);
  ~JobService() override;
  JobService(const JobService&) = delete;
  JobService& operator=(const JobService&) = delete;

  // Re-queues interrupted jobs, hands every queued job to the executor, starts it; then
  // the calibrations carry on where they were.
  void start();
  // Stops the calibrations' thread, interrupts running jobs (they stay queued in the
  // store) and joins the workers.
  void stop();

  // Throws InputError. A job whose inputs match a succeeded one shares its result unless
  // `recompute`; it is then stored as succeeded with reused_from set.
  JobRecord submit(JobKind kind, const nlohmann::json& fields, bool recompute);
  StudyCreated submit_study(JobKind kind, const nlohmann::json& base, const nlohmann::json& sweep,
                            bool recompute);

  // Running jobs show their live progress.
  std::optional<JobRecord> job(std::int64_t id);
  std::vector<JobRecord> jobs(const JobFilter& filter);
  CancelOutcome cancel_job(std::int64_t id);
  // Cancels every queued or running job of the study; returns how many.
  std::optional<std::size_t> cancel_study(std::int64_t id);

  JobStore& store() { return *store_; }
  // Calibrations: iterations of studies driven from the job events (calibration_service.hpp).
  CalibrationService& calibrations() { return *calibrations_; }
  EventBus& events() { return events_; }
  const Executor& executor() const { return *executor_; }
  const ServiceOptions& options() const { return options_; }
  std::string result_path(std::int64_t id) const;
  // The "status" event of a job as it stands (also what followers get first).
  JobEvent status_event(const JobRecord& job) const;

  // ExecutionListener
  bool on_start(const JobSpec& job) override;
  void on_progress(std::int64_t id, const Progress& progress) override;
  void on_success(std::int64_t id, const nlohmann::json& summary) override;
  void on_failure(std::int64_t id, const std::string& error) override;
  void on_cancelled(std::int64_t id) override;
  void on_interrupted(std::int64_t id) override;

 private:
  struct Live {
    JobProgress progress;
    std::chrono::steady_clock::time_point stored;  // last progress written to the store
    std::optional<std::int64_t> study_id;
  };
  void check_queue_room(std::size_t adding);
  // The record to insert for these parameters, and in `source` the succeeded job whose
  // result it can share (none when `recompute` or when that result file is gone).
  NewJob new_job(JobKind kind, const Parameters& params, bool recompute,
                 std::optional<JobRecord>& source) const;
  JobSpec spec_of(const JobRecord& r) const;
  void publish_status(std::int64_t id);
  void finished(std::int64_t id);

  ServiceOptions options_;
  std::unique_ptr<JobStore> store_;
  std::unique_ptr<Executor> executor_;
  EventBus events_;
  std::mutex submit_mutex_;  // queue-length check and insert as one step
  std::mutex live_mutex_;
  std::map<std::int64_t, Live> live_;
  // Last: it submits through this service, so it goes first.
  std::unique_ptr<CalibrationService> calibrations_;
  bool started_ = false;
};

// Summary JSON of a job as events and the API show its progress.
nlohmann::json progress_to_json(const JobProgress& p);

}  // namespace porodem
