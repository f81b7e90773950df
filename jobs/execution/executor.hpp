// Where jobs run. The service hands each queued job to an Executor and hears back through
// an ExecutionListener; it never knows whether the job ran on a local worker thread
// (LocalExecutor) or elsewhere (a batch-system executor implements the same interface).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "jobs/job_record.hpp"
#include "solver/parameters.hpp"
#include "solver/result_sink.hpp"
#include "solver/run_control.hpp"

namespace porodem {

struct JobSpec {
  std::int64_t id = 0;
  JobKind kind = JobKind::tension;
  Parameters params;
  std::string result_path;  // where the complete result must end up; empty: no file
  // Checkpoints beside the result (jobs/execution/checkpointed_run.hpp): every checkpoint_interval_s
  // of wall time (0: only when interrupted), the final state kept for a continuation, and the
  // finished run's final state this job continues (empty: none).
  double checkpoint_interval_s = 0;
  bool keep_final_state = false;
  std::string continue_from;
};

// Runs one job to completion through `sink` and `control`; returns the summary JSON (the
// fields of `porodem run --json`). Throws RunCancelled when cancelled, anything else on failure.
using JobRunner =
    std::function<nlohmann::json(const JobSpec& job, ResultSink& sink, const RunControl& control)>;
// The sink a job writes its result through.
using SinkFactory = std::function<std::unique_ptr<ResultSink>(const JobSpec& job)>;

// Called by an executor from its own threads.
class ExecutionListener {
 public:
  virtual ~ExecutionListener() = default;
  // The job is about to run; false: skip it (cancelled since it was queued).
  virtual bool on_start(const JobSpec& job) = 0;
  virtual void on_progress(std::int64_t id, const Progress& progress) = 0;
  virtual void on_success(std::int64_t id, const nlohmann::json& summary) = 0;
  virtual void on_failure(std::int64_t id, const std::string& error) = 0;
  virtual void on_cancelled(std::int64_t id) = 0;
  // Stopped by a shutdown, not by the user: it must run again later. Also a Slurm task sent
  // back to the cluster's queue (requeued after a checkpoint): the job is queued again, and
  // the executor calls on_start when it runs.
  virtual void on_interrupted(std::int64_t id) = 0;
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual void start(ExecutionListener& listener) = 0;
  // Queue a job (already committed as queued in the store).
  virtual void submit(JobSpec job) = 0;
  // Drop a queued job or stop a running one (within a second); false when unknown here.
  virtual bool cancel(std::int64_t id) = 0;
  // Stop accepting, interrupt running jobs (on_interrupted) and wait for the workers.
  virtual void stop() = 0;
  virtual std::size_t queued() const = 0;
  virtual std::size_t running() const = 0;
  virtual std::size_t workers() const = 0;
};

}  // namespace porodem
