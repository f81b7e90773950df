// What the service knows about a job and a study: the rows of the job store, in memory.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace porodem {

enum class JobKind { tension, permeability };
enum class JobStatus { queued, running, succeeded, failed, cancelled };

std::string_view to_string(JobKind kind);
std::string_view to_string(JobStatus status);
std::optional<JobKind> parse_job_kind(std::string_view text);
std::optional<JobStatus> parse_job_status(std::string_view text);
inline bool is_finished(JobStatus s) {
  return s == JobStatus::succeeded || s == JobStatus::failed || s == JobStatus::cancelled;
}

// The life of a job (jobs/README.md, "State machines"): every change of a job's status the
// store makes is one of these; each mark_* of JobStore refuses any other. A job is born
// queued, or succeeded when it reuses a result.
struct JobTransition {
  JobStatus from, to;
};
inline constexpr std::array<JobTransition, 6> kJobTransitions{{
    {JobStatus::queued, JobStatus::running},      // a worker took it
    {JobStatus::running, JobStatus::succeeded},
    {JobStatus::running, JobStatus::failed},
    {JobStatus::queued, JobStatus::cancelled},
    {JobStatus::running, JobStatus::cancelled},
    {JobStatus::running, JobStatus::queued},      // interrupted (shutdown, Slurm requeue)
}};
constexpr bool can_transition(JobStatus from, JobStatus to) {
  for (const auto& t : kJobTransitions)
    if (t.from == from && t.to == to) return true;
  return false;
}

// A calibration's status (CalibrationRecord::status): born running, finished once.
inline constexpr std::array<JobTransition, 3> kCalibrationTransitions{{
    {JobStatus::running, JobStatus::succeeded},   // converged
    {JobStatus::running, JobStatus::failed},      // iteration limit, unreachable, a job failed
    {JobStatus::running, JobStatus::cancelled},
}};
constexpr bool can_calibration_transition(JobStatus from, JobStatus to) {
  for (const auto& t : kCalibrationTransitions)
    if (t.from == from && t.to == to) return true;
  return false;
}

// Progress in user units, as the API shows it.
struct JobProgress {
  double fraction = 0;
  double strain_percent = 0;
  double stress_mpa = 0;
  std::int64_t steps = 0;
  double steps_per_s = 0;
  double eta_s = 0;
};

struct JobRecord {
  std::int64_t id = 0;
  JobKind kind = JobKind::tension;
  JobStatus status = JobStatus::queued;
  JobProgress progress;
  nlohmann::json params;          // to_json(Parameters): every field
  std::int64_t seed = 0;
  std::string code_version;
  std::string reuse_key;          // hash of kind + params + code version
  std::optional<std::int64_t> study_id;
  std::optional<std::int64_t> reused_from;  // the job whose result this one shares
  std::string created_at, started_at, finished_at;  // ISO 8601 UTC; empty when not yet
  std::string error;
  std::string error_code;         // why it failed: run_failed, time_limit, storage, ...
  nlohmann::json summary;         // null until succeeded
  std::string result_path;        // empty when the kind writes no result file
  std::int64_t attempts = 0;      // runs started (more than 1 after a restart)
  std::optional<double> time_limit_s;  // set by the submitter; else the service's default
  std::string solver_id;          // identity of the solver it ran (or will run) with
  // When its result files were deleted (purge or retention); the row and summary stay.
  std::string purged_at;
  bool purged() const { return !purged_at.empty(); }
  // Checkpoints (jobs/execution/checkpoint_file.hpp): the job's own interval (else the service's), its
  // final state kept for a continuation, the job it continues; the step its latest run
  // resumed from and how many runs resumed.
  std::optional<double> checkpoint_interval_s;
  bool keep_final_state = false;
  std::optional<std::int64_t> continues_job;
  std::optional<std::int64_t> resumed_from_step;
  std::int64_t resumes = 0;
  // Live state, not stored: a running job whose progress has not moved for the service's
  // stall_after_s, and for how long.
  bool stalled = false;
  double stalled_for_s = 0;
};

struct StudyRecord {
  std::int64_t id = 0;
  JobKind kind = JobKind::tension;
  nlohmann::json base;            // as submitted
  nlohmann::json sweep;           // axis -> list of values, as expanded
  std::int64_t job_count = 0;
  std::string created_at;
};

// A calibration: its request and its iteration state (jobs/calibration/calibration_service.cpp says
// what the state holds), both JSON. Running until it stops; then `stop_reason` says why.
struct CalibrationRecord {
  std::int64_t id = 0;
  JobStatus status = JobStatus::running;  // running, succeeded, failed, cancelled
  nlohmann::json request;         // CalibrationRequest::to_json()
  nlohmann::json state;
  std::string stop_reason;        // converged, iteration_limit, unreachable, jobs_failed, invalid_request, cancelled
  std::string message;
  std::string created_at, finished_at;
};

// A reproduction of the paper (jobs/reproduction/reproduction.hpp): its request and the studies it
// submitted, by name ("tension", "halved_viscosity", "permeability"); its state is theirs.
struct ReproductionRecord {
  std::int64_t id = 0;
  nlohmann::json request;   // {"quick", "seeds", "recompute"} as validated
  nlohmann::json studies;   // name -> study id
  std::string created_at;
};

// Job counts by status (of one study, or of the whole store).
struct StatusCounts {
  std::int64_t queued = 0, running = 0, succeeded = 0, failed = 0, cancelled = 0;
  std::int64_t total() const { return queued + running + succeeded + failed + cancelled; }
};

// Current UTC time as "2026-12-14T18:58:02.123Z".
std::string utc_now_iso();
// The same format for any time point (the retention sweep's cutoff).
std::string utc_iso(std::chrono::system_clock::time_point t);

}  // namespace porodem
