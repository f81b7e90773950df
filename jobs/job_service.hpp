// The job service: what the API talks to. Accepts jobs and studies (validated, committed to
// the store before it returns), hands them to the Executor, keeps live progress in memory
// (and throttled in the store), publishes events, and restores the queue on start: jobs
// that a killed process left running are queued again.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <thread>
#include <vector>

#include "jobs/store/data_folder_lock.hpp"
#include "jobs/event_bus.hpp"
#include "jobs/execution/executor.hpp"
#include "jobs/job_input.hpp"
#include "jobs/store/job_store.hpp"

namespace porodem {

struct ServiceOptions {
  std::string data_dir = "data";          // holds porodem.db and results/
  std::size_t max_queue = 5000;           // queued jobs beyond which submissions are refused
  std::size_t max_jobs_per_study = 500;
  double progress_store_interval_s = 1.0; // progress reaches the store at most this often
  std::string code_version;               // stored with each job (shown, not matched)
  std::string solver_id;                  // matched for reuse; empty: solver_identity()
  // Wall-time limit of a job that sets none; 0: default_time_limit_s() of its parameters.
  double time_limit_s = 0;
  // A running job whose progress has not moved for this long is shown as stalled.
  double stall_after_s = 300;
  double watch_interval_s = 1.0;          // how often time limits and stalls are checked
  // Below this much free space on the data folder's file system, submissions are refused.
  std::uint64_t min_free_bytes = 256ull << 20;
  // Results of jobs finished longer ago than this are purged by a periodic sweep; 0: kept
  // forever.
  double retention_days = 0;
  double retention_sweep_interval_s = 3600;
  // Wall seconds between two checkpoints of a running tension job that sets none (0: only
  // when interrupted). The solver also keeps checkpoints under 2 % of the run's wall time.
  double checkpoint_interval_s = 60;
};

// Free space and what the results take, for /metrics and /healthz.
struct StorageState {
  std::uint64_t free_bytes = 0;     // available to this process on the data folder's file system
  std::uint64_t results_bytes = 0;  // every file under <data>/results
  std::uint64_t min_free_bytes = 0;
  bool low() const { return free_bytes < min_free_bytes; }
};

// What a submission may say besides the parameters.
struct SubmitOptions {
  bool recompute = false;         // run again even when an identical result exists
  bool reuse_any_solver = false;  // share a result computed by another solver build too
  std::optional<double> time_limit_s;
  std::optional<double> checkpoint_interval_s;  // else the service's
  bool keep_final_state = false;  // keep the end state for POST /jobs/{id}/continue (never reuses)
};

// A continuation of a finished job to a later end (jobs/execution/checkpointed_run.hpp): the new end
// condition, each unset one kept.
struct ContinueRequest {
  std::optional<double> max_strain_percent;
  std::optional<double> stop_stress_fraction;
  bool keep_final_state = false;
  std::optional<double> time_limit_s;
};

struct StudyCreated {
  StudyRecord study;
  std::vector<std::int64_t> job_ids;
  std::size_t reused = 0;
};

enum class CancelOutcome { not_found, already_finished, cancelled };

enum class PurgeOutcome { not_found, not_finished, failed, purged };
struct PurgeResult {
  PurgeOutcome outcome = PurgeOutcome::not_found;
  std::vector<std::int64_t> job_ids;  // every job marked purged (sharers of the file too)
  std::size_t files_deleted = 0;
  std::uint64_t bytes_freed = 0;
  std::string error;                  // failed: which file and why; nothing was marked
};

class JobService final : public ExecutionListener {
 public:
  JobService(ServiceOptions options, std::unique_ptr<Executor> executor);
  ~JobService() override;
  JobService(const JobService&) = delete;
  JobService& operator=(const JobService&) = delete;

  // Re-queues interrupted jobs, hands every queued job to the executor, starts it. Clients
  // driven by the events (the calibrations) start after it and stop before it.
  void start();
  // Interrupts running jobs (they stay queued in the store) and joins the workers.
  void stop();

  // Throws InputError. A job whose inputs match a succeeded one shares its result unless
  // `recompute`; it is then stored as succeeded with reused_from set.
  JobRecord submit(JobKind kind, const nlohmann::json& fields, bool recompute);
  JobRecord submit(JobKind kind, const nlohmann::json& fields, const SubmitOptions& how);
  StudyCreated submit_study(JobKind kind, const nlohmann::json& base, const nlohmann::json& sweep,
                            bool recompute);
  StudyCreated submit_study(JobKind kind, const nlohmann::json& base, const nlohmann::json& sweep,
                            const SubmitOptions& how);

  // A new job that continues the finished job `id` from its final state to a later end.
  // Throws InputError: not_found, not_continuable (not a succeeded tension job that kept its
  // final state, or the state is gone) or invalid_value (an end no later than the job's).
  JobRecord continue_job(std::int64_t id, const ContinueRequest& request);

  // The wall-time limit that applies to the job: its own, the server's, or the default.
  double time_limit_of(const JobRecord& job) const;
  // Running jobs shown as stalled now.
  std::size_t stalled_count();
  // The results size is recounted at most every 10 s (a walk over every file).
  StorageState storage();

  // Running jobs show their live progress.
  std::optional<JobRecord> job(std::int64_t id);
  std::vector<JobRecord> jobs(const JobFilter& filter);
  // The reads the API needs beyond jobs(), straight from the store: the API asks the
  // service, never the store behind it.
  std::int64_t count_jobs(const JobFilter& filter) { return store_->count_jobs(filter); }
  std::optional<StudyRecord> study(std::int64_t id) { return store_->study(id); }
  std::vector<StudyRecord> studies(std::int64_t limit, std::int64_t offset) {
    return store_->studies(limit, offset);
  }
  std::int64_t count_studies() { return store_->count_studies(); }
  StatusCounts status_counts(std::int64_t study_id) { return store_->status_counts(study_id); }
  std::optional<ReproductionRecord> reproduction(std::int64_t id) { return store_->reproduction(id); }
  std::vector<ReproductionRecord> reproductions(std::int64_t limit, std::int64_t offset) {
    return store_->reproductions(limit, offset);
  }
  std::int64_t count_reproductions() { return store_->count_reproductions(); }
  bool calibration_exists(std::int64_t id) { return store_->calibration(id).has_value(); }
  int schema_version() { return store_->schema_version(); }
  StoreMetrics store_metrics() { return store_->metrics(); }
  CancelOutcome cancel_job(std::int64_t id);
  // Deletes a finished job's result files (HDF5, XDMF and any leftover .part), then marks
  // it, and every job sharing that file, purged. Idempotent: a purged job purges again
  // with nothing to delete.
  PurgeResult purge_job(std::int64_t id);
  // Purges every finished job whose finished_at is more than retention_days before `now`
  // (a parameter so that tests can move the clock); returns how many jobs were purged.
  // Does nothing when retention_days is 0.
  std::size_t sweep_retention(std::chrono::system_clock::time_point now);
  // Cancels every queued or running job of the study; returns how many.
  std::optional<std::size_t> cancel_study(std::int64_t id);

  JobStore& store() { return *store_; }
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
  using Clock = std::chrono::steady_clock;
  struct Live {
    JobProgress progress;
    Clock::time_point stored;  // last progress written to the store
    std::optional<std::int64_t> study_id;
    Clock::time_point started, moved;  // run start, last progress that changed anything
    double time_limit_s = 0;
    bool stall_published = false;
    bool resume_noted = false;  // this run's resume is in the store
  };
  void check_queue_room(std::size_t adding);
  void check_storage();  // throws InputError insufficient_storage
  void apply_live(JobRecord& r, const Live& live, Clock::time_point now) const;
  // The watchdog: fails jobs past their time limit, publishes newly stalled ones.
  void watch();
  void check_running();
  // The record to insert for these parameters, and in `source` the succeeded job whose
  // result it can share (none when `recompute` or when that result file is gone).
  NewJob new_job(JobKind kind, const Parameters& params, const SubmitOptions& how,
                 std::optional<JobRecord>& source) const;
  JobSpec spec_of(const JobRecord& r) const;
  void publish_status(std::int64_t id);
  void finished(std::int64_t id);

  ServiceOptions options_;
  std::unique_ptr<DataFolderLock> lock_;  // before the store: released after it closes
  std::unique_ptr<JobStore> store_;
  std::unique_ptr<Executor> executor_;
  EventBus events_;
  std::mutex submit_mutex_;  // queue-length check and insert as one step
  // Submissions hold it shared from the reuse lookup to the insert, a purge exclusively:
  // no new job can start sharing a file that a purge is deleting.
  std::shared_mutex purge_mutex_;
  Clock::time_point last_sweep_{};
  std::mutex live_mutex_;
  std::map<std::int64_t, Live> live_;
  bool started_ = false;
  std::mutex watch_mutex_;
  std::condition_variable watch_wake_;
  bool watch_stop_ = false;
  std::thread watcher_;
  std::mutex storage_mutex_;
  std::chrono::steady_clock::time_point results_counted_;
  std::uint64_t results_bytes_ = 0;
};

// Summary JSON of a job as events and the API show its progress.
nlohmann::json progress_to_json(const JobProgress& p);

}  // namespace porodem
