// The Slurm cluster as the service sees it (docs/CLUSTER.md): SlurmCluster submits job
// arrays, reads their state and cancels them. The executor on top is slurm_executor.hpp.
//
// SlurmCluster speaks to the cluster through its commands (sbatch, squeue, scontrol,
// scancel, sacct) and a shared results folder, one folder per job:
//   <results>/job-<id>/params.json    the job's parameters (what `porodem run --params` reads)
//   <results>/job-<id>/batch          the submission it belongs to (its token)
//   <results>/job-<id>/slurm_id       "<array job id>_<task index>", written after sbatch
//   <results>/job-<id>/started        "<array>_<index> <raw job id> <host> <pid> <restarts>",
//                                     by the task (restarts: Slurm's count of its requeues)
//   <results>/job-<id>/checkpoint_interval_s  seconds between the run's checkpoints
//   <results>/job-<id>/progress.json  the run's latest progress, by `porodem run`
//   <results>/job-<id>/result.h5      the HDF5 result (written as .part, renamed at the end)
//   <results>/job-<id>/result.h5.checkpoint  the run's state, kept across a requeue
//   <results>/job-<id>/summary.json   `porodem run --json` output, once the run succeeded
//   <results>/job-<id>/exit           porodem's exit status, by the task when it ends
//   <results>/job-<id>/task.log       porodem's standard error, every run of the task
//   <results>/batches/<token>/        jobs.txt (task index -> job id), task.sh, task-N.out
// A batch of jobs is one job array (`--array=0-N%throttle`); each task runs task.sh, which
// looks its job up in jobs.txt and runs the same porodem binary as the service.
//
// Time limits and preemption (docs/CLUSTER.md): tasks are submitted with --requeue and
// --signal=B:USR1@<grace>. On that warning the task has porodem write its checkpoint and
// requeues itself (scontrol requeue); a preempted task is requeued by Slurm. Either way it
// runs again later, continues from result.h5.checkpoint, and its folder says nothing of an
// end meanwhile (no exit file), so the service sees it pending, then running again.
//
// The state of a task comes from the task's own files first (exit, summary, result), then
// from squeue/scontrol (which keep finished jobs for MinJobAge seconds), then from sacct
// (slurmdbd) or `sacct -c` (JobCompType=jobcomp/filetxt) once the controller forgot it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "jobs/job_record.hpp"
#include "jobs/execution/slurm_settings.hpp"

namespace porodem {

// What the cluster and the task's files say about one task.
struct SlurmTaskState {
  enum class Phase { pending, running, succeeded, failed, cancelled, unknown };
  Phase phase = Phase::unknown;
  std::string slurm_state;     // PENDING, RUNNING, COMPLETED, FAILED, TIMEOUT, ... ("" if none)
  std::string error;           // for failed: why, with the task's log tail
  std::optional<JobProgress> progress;
  nlohmann::json summary;      // for succeeded: the `porodem run --json` object
  std::string result_path;     // <results>/job-<id>/result.h5
  // The run continued a checkpoint of this step (its progress file or summary says so); -1: no.
  std::int64_t resumed_from_step = -1;
};

std::string_view to_string(SlurmTaskState::Phase phase);

// A command failed to run, timed out or exited non-zero where that means failure.
class SlurmError : public std::runtime_error {
 public:
  explicit SlurmError(const std::string& what, bool transient = false)
      : std::runtime_error(what), transient_(transient) {}
  // The controller could not be reached or did not answer in time: worth trying again.
  bool transient() const { return transient_; }

 private:
  bool transient_;
};

// One job handed to the cluster.
struct SlurmJob {
  std::int64_t job_id = 0;
  JobKind kind = JobKind::tension;
  nlohmann::json params;  // every field, as `porodem run --params` takes them
  double checkpoint_interval_s = 60;  // porodem run --checkpoint-interval (0: only when signalled)
};

class SlurmCluster {
 public:
  explicit SlurmCluster(SlurmSettings settings);

  const SlurmSettings& settings() const { return settings_; }
  std::filesystem::path job_dir(std::int64_t job_id) const;
  std::filesystem::path result_path(std::int64_t job_id) const;

  // Writes each job's folder and one job array for all of them (one sbatch call). Returns
  // the Slurm ids ("<array>_<index>") in the order of `jobs`. `label` goes into the Slurm
  // job name (porodem-<label>-<token>). Throws SlurmError when sbatch refuses.
  std::vector<std::string> submit(const std::vector<SlurmJob>& jobs, const std::string& label);

  // The state of each task (by job id), from the job folders and the cluster, in a handful
  // of commands whatever the number of tasks.
  std::map<std::int64_t, SlurmTaskState> observe(
      const std::map<std::int64_t, std::string>& slurm_ids);

  // scancel for these tasks. Throws SlurmError when scancel fails for another reason than
  // the task having ended already.
  void cancel(const std::vector<std::string>& slurm_ids);

  // The Slurm id an earlier process gave this job, when its folder holds exactly these
  // parameters: the folder's slurm_id or started file, else (stopped between sbatch and
  // writing slurm_id) the array named after its batch in squeue.
  std::optional<std::string> recover_slurm_id(std::int64_t job_id, const nlohmann::json& params);

 private:
  struct ClusterRow {
    std::string state, reason, raw_id, exit_code;
  };
  std::map<std::string, ClusterRow> query_cluster(const std::vector<std::string>& slurm_ids,
                                                  const std::map<std::string, std::string>& raw_ids);
  SlurmTaskState from_files(std::int64_t job_id, const std::string& slurm_id);
  std::string log_tail(std::int64_t job_id, const std::string& slurm_id) const;

  SlurmSettings settings_;
  // Tasks whose cluster state said they ended while their exit file was not there yet; the
  // file is given a few polls to appear (shared file systems cache attributes).
  std::map<std::int64_t, int> waiting_for_files_;
};

}  // namespace porodem
