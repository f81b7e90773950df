// The job store: jobs and studies in SQLite (WAL, synchronous=FULL so that a committed
// job survives a crash of the process or the machine), with versioned schema migrations.
// Thread-safe: one writer connection and one reader connection, each behind its mutex,
// so that readers (status requests) never wait for a writer's fsync.
#pragma once

#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "jobs/job_record.hpp"
#include "jobs/store/sqlite_database.hpp"

namespace porodem {

// "status IN ('queued', 'running')": the states a table of transitions (job_record.hpp) lets
// a row leave for `to`, as the condition of the UPDATE that makes the change; so the store
// can make no change its table does not list. A `to` no transition reaches is a bug.
template <std::size_t N>
std::string status_condition(const std::array<JobTransition, N>& table, JobStatus to) {
  std::string list;
  for (const auto& t : table)
    if (t.to == to) list += (list.empty() ? "'" : ", '") + std::string(to_string(t.from)) + "'";
  if (list.empty()) throw std::logic_error("no transition leads to status " + std::string(to_string(to)));
  return "status IN (" + list + ")";
}

struct Migration {
  int version;
  const char* description;
  const char* sql;
};
// Every migration in order; a database records the versions it has applied.
const std::vector<Migration>& job_store_migrations();

struct NewJob {
  JobKind kind = JobKind::tension;
  nlohmann::json params;
  std::int64_t seed = 0;
  std::string code_version;
  std::string solver_id;     // the solver that will run it (solver_identity())
  std::string reuse_key;
  std::optional<std::int64_t> study_id;
  std::optional<double> time_limit_s;  // the job's own wall-time limit, when it set one
  std::optional<double> checkpoint_interval_s;  // its own checkpoint interval, when it set one
  bool keep_final_state = false;
  std::optional<std::int64_t> continues_job;    // the finished job whose final state it continues
};

struct JobFilter {
  std::optional<JobStatus> status;
  std::optional<std::int64_t> study_id;
  std::int64_t limit = 100;
  std::int64_t offset = 0;
};

// Figures for /metrics, straight from the table.
struct StoreMetrics {
  StatusCounts counts;
  std::vector<double> duration_bucket_le;          // upper bounds [s]
  std::vector<std::int64_t> duration_bucket_count;  // cumulative, as Prometheus wants
  std::int64_t duration_count = 0;
  double duration_sum_s = 0;
  std::int64_t resumes = 0;          // runs that continued a checkpoint (all time)
  std::int64_t resumed_jobs = 0;     // jobs with at least one
};

class JobStore {
 public:
  // Opens (creating if needed) and migrates to the newest schema.
  explicit JobStore(const std::string& path);

  int schema_version();

  // Committed before it returns. Returns the new job's id.
  std::int64_t insert_job(const NewJob& job);
  // The study and all its jobs in one transaction; returns the study id, fills job ids.
  // reuse[i], when not null, is the succeeded job whose result jobs[i] shares.
  std::int64_t insert_study(JobKind kind, const nlohmann::json& base, const nlohmann::json& sweep,
                            const std::vector<NewJob>& jobs,
                            const std::vector<const JobRecord*>& reuse,
                            std::vector<std::int64_t>& job_ids);
  // A job that shares the result of `source` (already succeeded): stored as succeeded.
  std::int64_t insert_reused_job(const NewJob& job, const JobRecord& source);

  std::optional<JobRecord> job(std::int64_t id);
  std::vector<JobRecord> jobs(const JobFilter& filter);
  std::int64_t count_jobs(const JobFilter& filter);
  std::optional<StudyRecord> study(std::int64_t id);
  std::vector<StudyRecord> studies(std::int64_t limit, std::int64_t offset);
  std::int64_t count_studies();
  StatusCounts status_counts(std::optional<std::int64_t> study_id = std::nullopt);

  // The newest succeeded job with this reuse key, exactly these parameters, computed by
  // this solver (empty `solver_id`: by any solver).
  std::optional<JobRecord> find_reusable(const std::string& reuse_key, const nlohmann::json& params,
                                         JobKind kind, const std::string& solver_id);

  // State transitions; each applies only from the state it names and returns whether it did.
  bool mark_running(std::int64_t id, const std::string& result_path);
  bool mark_succeeded(std::int64_t id, const nlohmann::json& summary);
  // `error_code`: time_limit, storage, invalid_parameters, ...; empty: run_failed.
  bool mark_failed(std::int64_t id, const std::string& error, const std::string& error_code = "");
  bool mark_cancelled(std::int64_t id);      // from queued or running
  bool requeue(std::int64_t id);             // running -> queued (shutdown interrupted it)
  void update_progress(std::int64_t id, const JobProgress& progress);
  // The running job continued a checkpoint of `step` (once per run that resumed).
  void note_resumed(std::int64_t id, std::int64_t step);

  // Marks a finished job purged (its result files are gone), with every unpurged finished
  // job that shares its result_path (reuses of it, or the one it reused), in one
  // transaction. Returns the ids marked; empty when the job is not finished or unknown.
  // The caller deletes the files first: a crash in between leaves an unpurged row whose
  // file is missing (served as result_missing, and purged again by the next purge/sweep).
  std::vector<std::int64_t> mark_purged(std::int64_t id);
  // Finished, unpurged jobs whose finished_at (ISO UTC, compared as text) is before
  // `cutoff`, oldest first, at most `limit`.
  std::vector<std::int64_t> purgeable_before(const std::string& cutoff, std::int64_t limit);

  // On start: every job left running by a killed process goes back to queued.
  std::vector<std::int64_t> requeue_interrupted();
  // Queued jobs in submission order.
  std::vector<JobRecord> queued_jobs();

  StoreMetrics metrics();

  // Reproductions (reproduction_store.cpp): the request and the studies, inserted once.
  std::int64_t insert_reproduction(const nlohmann::json& request, const nlohmann::json& studies);
  std::optional<ReproductionRecord> reproduction(std::int64_t id);
  // Newest first.
  std::vector<ReproductionRecord> reproductions(std::int64_t limit, std::int64_t offset);
  std::int64_t count_reproductions();

  // Calibrations (calibration_store.cpp). Inserted running; the state changes only while
  // running, and finish_calibration applies once: a cancel and a last iteration cannot
  // both win.
  std::int64_t insert_calibration(const nlohmann::json& request, const nlohmann::json& state);
  std::optional<CalibrationRecord> calibration(std::int64_t id);
  std::vector<CalibrationRecord> calibrations(std::int64_t limit, std::int64_t offset);
  std::int64_t count_calibrations();
  std::vector<CalibrationRecord> running_calibrations();
  bool update_calibration_state(std::int64_t id, const nlohmann::json& state);
  bool finish_calibration(std::int64_t id, JobStatus status, const std::string& stop_reason,
                          const std::string& message, const nlohmann::json& state);

 private:
  // How the record tables (studies, reproductions, calibrations) are read, under read_mutex_:
  // the row with this id, a page of rows in `order`, how many rows there are; `read` makes
  // a record of a row of `columns`.
  template <class Read>
  auto find_row(const char* table, const char* columns, std::int64_t id, Read read)
      -> std::optional<decltype(read(std::declval<Statement&>()))> {
    std::lock_guard lock(read_mutex_);
    auto s = reader_.prepare(std::string("SELECT ") + columns + " FROM " + table + " WHERE id = ?1");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return read(s);
  }
  template <class Read>
  auto page_rows(const char* table, const char* columns, const char* order, std::int64_t limit,
                 std::int64_t offset, Read read) {
    std::lock_guard lock(read_mutex_);
    auto s = reader_.prepare(std::string("SELECT ") + columns + " FROM " + table + " ORDER BY " + order +
                             " LIMIT ?1 OFFSET ?2");
    s.bind(1, limit).bind(2, offset);
    return read_rows(s, read);
  }
  std::int64_t count_rows(const char* table);
  // Every row still to come of `s`, each made a record by `read`.
  template <class Read>
  static auto read_rows(Statement& s, Read read) {
    std::vector<decltype(read(s))> out;
    while (s.step()) out.push_back(read(s));
    return out;
  }

  void migrate();
  std::int64_t insert_locked(const NewJob& job, const JobRecord* source, const std::string& now);
  JobRecord read_job(Statement& s);

  std::mutex write_mutex_;
  Database writer_;
  std::mutex read_mutex_;
  Database reader_;
};

}  // namespace porodem
