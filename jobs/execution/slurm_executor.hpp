// Running jobs on a Slurm cluster instead of the service's worker threads (docs/CLUSTER.md):
// SlurmExecutor is the service's Executor on top of a SlurmCluster (slurm_cluster.hpp).
#pragma once

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "jobs/execution/executor.hpp"
#include "jobs/execution/slurm_cluster.hpp"

namespace porodem {

// The service's executor on a Slurm cluster. Jobs handed to submit() within a moment of each
// other (a study is submitted in one go) become one job array. One thread polls the cluster
// every poll_interval_s: it reports a task as started when Slurm runs it, its progress from
// the task's progress file, and its end from the task's files and Slurm's final state.
//
// Requeue: a task that ran and is pending on the cluster again (it checkpointed near its time
// limit and requeued itself, or Slurm requeued it after a preemption or a node failure) goes
// back to queued in the service (on_interrupted), and is started again when it runs; the run
// that continues a checkpoint says so (Progress::resumed_from_step, from the task's progress
// file or, with today's `porodem run`, its summary at the end).
//
// Restart: a job handed to submit() whose folder shows it was submitted before (same
// parameters, a Slurm id on record) is followed again, not submitted again, so a service
// killed mid-study picks up its tasks where they are; only a task the cluster has no record
// of and that never started is submitted anew. stop() leaves tasks running on the cluster:
// they are the cluster's now, and the next start re-attaches to them.
class SlurmExecutor final : public Executor {
 public:
  explicit SlurmExecutor(SlurmSettings settings);
  ~SlurmExecutor() override;
  SlurmExecutor(const SlurmExecutor&) = delete;
  SlurmExecutor& operator=(const SlurmExecutor&) = delete;

  void start(ExecutionListener& listener) override;
  void submit(JobSpec job) override;
  bool cancel(std::int64_t id) override;
  void stop() override;
  std::size_t queued() const override;
  std::size_t running() const override;
  // Tasks that may run at once: the array throttle, or 0 when the cluster decides.
  std::size_t workers() const override;

  // Where a followed job is on the way to the cluster and back (jobs/README.md, "State
  // machines"). A task enters waiting and leaves the table when it ends, is cancelled or
  // cannot be submitted; every change between stages is one of kStageTransitions.
  enum class Stage { waiting, submitting, submitted, running };
  struct StageTransition {
    Stage from, to;
  };
  static constexpr std::array<StageTransition, 7> kStageTransitions{{
      {Stage::waiting, Stage::submitting},    // taken into a batch for sbatch
      {Stage::submitting, Stage::submitted},  // sbatch named its Slurm id (or one was found)
      {Stage::submitting, Stage::waiting},    // the controller was unreachable: retried later
      {Stage::submitted, Stage::running},     // the cluster runs it and the service was told
      {Stage::running, Stage::submitted},     // requeued: pending on the cluster again
      {Stage::submitted, Stage::waiting},     // unknown to the cluster and never started
      {Stage::running, Stage::waiting},       // the same, its start marker missing
  }};
  static constexpr bool can_transition(Stage from, Stage to) {
    for (const auto& t : kStageTransitions)
      if (t.from == from && t.to == to) return true;
    return false;
  }
  // Tests: called (under the executor's lock) with every change of stage the executor makes.
  using StageObserver = std::function<void(std::int64_t id, Stage from, Stage to)>;
  void observe_stages(StageObserver observer) { stage_observer_ = std::move(observer); }

  const SlurmCluster& cluster() const { return cluster_; }
  // The Slurm id of a job followed here ("<array>_<index>"), empty when not submitted yet.
  std::string slurm_id(std::int64_t id) const;

 private:
  struct Task {
    JobSpec spec;
    nlohmann::json params_json;
    Stage stage = Stage::waiting;
    std::string slurm_id;
    bool cancel_requested = false;
    int submit_failures = 0;
    int polls_unknown = 0;
    std::optional<Progress> last_progress;  // as last reported to the service
  };
  // The one place a task's stage changes: throws std::logic_error on a change the table
  // does not list.
  void set_stage(std::int64_t id, Task& task, Stage to);
  void loop();
  void submit_waiting();
  void poll_cluster();
  // Calls on_start once per run of the task (again after a requeue); false when the service
  // no longer wants the job.
  bool ensure_started(std::int64_t id);
  // The task ran, and the cluster has it pending again: tells the service it is queued.
  void note_requeued(std::int64_t id, const std::string& slurm_id);
  void report_progress(std::int64_t id, const SlurmTaskState& s);
  void remove_checkpoint(std::int64_t id) const;

  SlurmCluster cluster_;
  ExecutionListener* listener_ = nullptr;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::int64_t, Task> tasks_;
  std::chrono::steady_clock::time_point last_submit_;
  std::chrono::steady_clock::time_point retry_submit_at_;  // after an unreachable controller
  bool stopping_ = false;
  std::thread thread_;
  StageObserver stage_observer_;
};

}  // namespace porodem
