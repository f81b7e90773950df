// Running jobs on a Slurm cluster instead of the service's worker threads (docs/CLUSTER.md).
//
// SlurmCluster speaks to the cluster through its commands (sbatch, squeue, scontrol,
// scancel, sacct) and a shared results folder, one folder per job:
//   <results>/job-<id>/params.json    the job's parameters (what `porodem run --params` reads)
//   <results>/job-<id>/batch          the submission it belongs to (its token)
//   <results>/job-<id>/slurm_id       "<array job id>_<task index>", written after sbatch
//   <results>/job-<id>/started        "<array>_<index> <raw job id> <host> <pid>", by the task
//   <results>/job-<id>/progress.json  the run's latest progress, by `porodem run`
//   <results>/job-<id>/result.h5      the HDF5 result (written as .part, renamed at the end)
//   <results>/job-<id>/summary.json   `porodem run --json` output, once the run succeeded
//   <results>/job-<id>/exit           porodem's exit status, by the task when it ends
//   <results>/job-<id>/task.log       porodem's standard error
//   <results>/batches/<token>/        jobs.txt (task index -> job id), task.sh, task-N.out
// A batch of jobs is one job array (`--array=0-N%throttle`); each task runs task.sh, which
// looks its job up in jobs.txt and runs the same porodem binary as the service.
//
// The state of a task comes from the task's own files first (exit, summary, result), then
// from squeue/scontrol (which keep finished jobs for MinJobAge seconds), then from sacct
// (slurmdbd) or `sacct -c` (JobCompType=jobcomp/filetxt) once the controller forgot it.
//
// SlurmExecutor is the service's Executor on top of a SlurmCluster (see its comment).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "jobs/executor.hpp"
#include "jobs/job_record.hpp"

namespace porodem {

struct SlurmSettings {
  std::string partition;            // empty: the cluster's default partition
  std::string account;              // empty: the user's default account
  std::string time_limit;           // sbatch --time ("30", "2:00:00", "1-0"); empty: partition's
  int cpus_per_task = 1;
  int array_throttle = 0;           // at most this many tasks of one array at once; 0: no limit
  std::filesystem::path results_dir;  // shared between the service and every compute node
  std::string porodem_binary;       // the binary tasks run; empty: this process's executable
  std::vector<std::string> extra_sbatch_args;  // e.g. "--qos=short", "--mem=2G"
  double poll_interval_s = 1.0;
  double command_timeout_s = 60.0;  // a Slurm command taking longer counts as failed

  // Every field of slurm_setting_fields() whose environment variable is set, over these
  // defaults. Throws std::invalid_argument for a bad value.
  static SlurmSettings from_environment(SlurmSettings defaults);
};

// The settings as `porodem serve` flags and environment variables: one table, so that the
// flags, the variables and `serve --help` cannot drift apart.
struct SlurmSettingField {
  std::string_view flag;  // without "--": "slurm-partition"
  std::string_view env;   // "PORODEM_SLURM_PARTITION"
  std::string_view help;
};
const std::vector<SlurmSettingField>& slurm_setting_fields();
// Sets the field named by `flag` (as in the table). Throws std::invalid_argument for an
// unknown flag or a bad value.
void set_slurm_setting(SlurmSettings& s, std::string_view flag, const std::string& value);
bool is_slurm_setting_flag(std::string_view flag);
// For `porodem serve --executor slurm`: its flags (name without "--" -> value; keys that
// are not Slurm settings are ignored) over the environment over the defaults, the results
// folder defaulting to <data_dir>/results/slurm. Throws std::invalid_argument.
SlurmSettings slurm_settings_for_serve(const std::map<std::string, std::string>& flags,
                                       const std::string& data_dir);
// The settings' lines for `porodem serve --help`.
std::string slurm_settings_help();

// What the cluster and the task's files say about one task.
struct SlurmTaskState {
  enum class Phase { pending, running, succeeded, failed, cancelled, unknown };
  Phase phase = Phase::unknown;
  std::string slurm_state;     // PENDING, RUNNING, COMPLETED, FAILED, TIMEOUT, ... ("" if none)
  std::string error;           // for failed: why, with the task's log tail
  std::optional<JobProgress> progress;
  nlohmann::json summary;      // for succeeded: the `porodem run --json` object
  std::string result_path;     // <results>/job-<id>/result.h5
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

// The service's executor on a Slurm cluster. Jobs handed to submit() within a moment of each
// other (a study is submitted in one go) become one job array. One thread polls the cluster
// every poll_interval_s: it reports a task as started when Slurm runs it, its progress from
// the task's progress file, and its end from the task's files and Slurm's final state.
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

  const SlurmCluster& cluster() const { return cluster_; }
  // The Slurm id of a job followed here ("<array>_<index>"), empty when not submitted yet.
  std::string slurm_id(std::int64_t id) const;

 private:
  enum class Stage { waiting, submitting, submitted, running };
  struct Task {
    JobSpec spec;
    nlohmann::json params_json;
    Stage stage = Stage::waiting;
    std::string slurm_id;
    bool cancel_requested = false;
    int submit_failures = 0;
    int polls_unknown = 0;
  };
  void loop();
  void submit_waiting();
  void poll_cluster();
  // Calls on_start once per task; false when the service no longer wants the job.
  bool ensure_started(std::int64_t id);

  SlurmCluster cluster_;
  ExecutionListener* listener_ = nullptr;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::int64_t, Task> tasks_;
  std::chrono::steady_clock::time_point last_submit_;
  std::chrono::steady_clock::time_point retry_submit_at_;  // after an unreachable controller
  bool stopping_ = false;
  std::thread thread_;
};

// Output of a finished command.
struct ProcessResult {
  int exit_status = -1;  // the exit code, or 128 + signal, or -1 when it could not start
  std::string out, err;
  bool timed_out = false;
};
// Runs argv[0] (looked up in PATH) without a shell, collecting stdout and stderr. Safe to
// call from many threads.
ProcessResult run_process(const std::vector<std::string>& argv, double timeout_s);

}  // namespace porodem
