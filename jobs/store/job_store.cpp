#include "jobs/store/job_store.hpp"

#include <array>

namespace porodem {

namespace {
std::string from_states_sql(JobStatus to) { return status_condition(kJobTransitions, to); }
}  // namespace
namespace {

constexpr const char* kJobColumns =
    "id, kind, status, params, seed, code_version, reuse_key, study_id, reused_from, "
    "created_at, started_at, finished_at, error, summary, result_path, attempts, "
    "progress_fraction, progress_strain_percent, progress_stress_mpa, progress_steps, "
    "progress_steps_per_s, progress_eta_s, time_limit_s, error_code, solver_id, purged_at, "
    "checkpoint_interval_s, keep_final_state, continues_job, resumed_from_step, resumes";

// Upper bounds of the job duration histogram [s].
constexpr std::array<double, 10> kDurationBuckets = {0.5, 1, 2, 5, 10, 30, 60, 300, 1800, 7200};

nlohmann::json parse_or_null(const std::string& text) {
  if (text.empty()) return nullptr;
  return nlohmann::json::parse(text, nullptr, false);
}

std::string where_clause(const JobFilter& f) {
  std::string w = " WHERE 1=1";
  if (f.status) w += " AND status = ?1";
  if (f.study_id) w += " AND study_id = ?2";
  return w;
}

void bind_filter(Statement& s, const JobFilter& f) {
  if (f.status) s.bind(1, to_string(*f.status));
  if (f.study_id) s.bind(2, *f.study_id);
}

}  // namespace

const std::vector<Migration>& job_store_migrations() {
  static const std::vector<Migration> migrations = {
      {1, "jobs and studies",
       R"sql(
CREATE TABLE studies (
  id          INTEGER PRIMARY KEY AUTOINCREMENT,
  kind        TEXT NOT NULL CHECK (kind IN ('tension', 'permeability')),
  base        TEXT NOT NULL,
  sweep       TEXT NOT NULL,
  job_count   INTEGER NOT NULL,
  created_at  TEXT NOT NULL
);
CREATE TABLE jobs (
  id           INTEGER PRIMARY KEY AUTOINCREMENT,
  kind         TEXT NOT NULL CHECK (kind IN ('tension', 'permeability')),
  status       TEXT NOT NULL
               CHECK (status IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  params       TEXT NOT NULL,
  seed         INTEGER NOT NULL,
  code_version TEXT NOT NULL,
  reuse_key    TEXT NOT NULL,
  study_id     INTEGER REFERENCES studies(id),
  reused_from  INTEGER REFERENCES jobs(id),
  created_at   TEXT NOT NULL,
  started_at   TEXT,
  finished_at  TEXT,
  duration_s   REAL,
  error        TEXT,
  summary      TEXT,
  result_path  TEXT,
  attempts     INTEGER NOT NULL DEFAULT 0,
  progress_fraction       REAL NOT NULL DEFAULT 0,
  progress_strain_percent REAL NOT NULL DEFAULT 0,
  progress_stress_mpa     REAL NOT NULL DEFAULT 0,
  progress_steps          INTEGER NOT NULL DEFAULT 0,
  progress_steps_per_s    REAL NOT NULL DEFAULT 0,
  progress_eta_s          REAL NOT NULL DEFAULT 0
);
CREATE INDEX jobs_by_status ON jobs(status, id);
CREATE INDEX jobs_by_study ON jobs(study_id, id);
)sql"},
      {2, "result reuse lookup",
       "CREATE INDEX jobs_by_reuse_key ON jobs(reuse_key, status, id);"},
      // solver_id '' on older rows: no result of an unknown solver is ever reused.
      {3, "wall-time limits, failure codes, solver identity",
       R"sql(
ALTER TABLE jobs ADD COLUMN time_limit_s REAL;
ALTER TABLE jobs ADD COLUMN error_code TEXT;
ALTER TABLE jobs ADD COLUMN solver_id TEXT NOT NULL DEFAULT '';
)sql"},
      {4, "calibrations",
       R"sql(
CREATE TABLE calibrations (
  id          INTEGER PRIMARY KEY AUTOINCREMENT,
  status      TEXT NOT NULL CHECK (status IN ('running', 'succeeded', 'failed', 'cancelled')),
  request     TEXT NOT NULL,
  state       TEXT NOT NULL,
  stop_reason TEXT,
  message     TEXT,
  created_at  TEXT NOT NULL,
  finished_at TEXT
);
CREATE INDEX calibrations_by_status ON calibrations(status, id);
)sql"},
      // NULL on every older row: nothing was purged before purging existed. The index
      // serves the retention sweep (finished, unpurged, oldest first).
      {5, "result purging",
       R"sql(
ALTER TABLE jobs ADD COLUMN purged_at TEXT;
CREATE INDEX jobs_by_finished ON jobs(purged_at, finished_at);
)sql"},
      // A reproduction is its studies: no state of its own beyond the request.
      {6, "reproductions",
       R"sql(
CREATE TABLE reproductions (
  id          INTEGER PRIMARY KEY AUTOINCREMENT,
  request     TEXT NOT NULL,
  studies     TEXT NOT NULL,
  created_at  TEXT NOT NULL
);
)sql"},
      // Older rows: no checkpoint settings of their own (the service's apply), never resumed.
      {7, "checkpoints and continuations",
       R"sql(
ALTER TABLE jobs ADD COLUMN checkpoint_interval_s REAL;
ALTER TABLE jobs ADD COLUMN keep_final_state INTEGER NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN continues_job INTEGER REFERENCES jobs(id);
ALTER TABLE jobs ADD COLUMN resumed_from_step INTEGER;
ALTER TABLE jobs ADD COLUMN resumes INTEGER NOT NULL DEFAULT 0;
)sql"},
  };
  return migrations;
}

JobStore::JobStore(const std::string& path) : writer_(path), reader_(path) {
  writer_.execute("PRAGMA journal_mode=WAL");
  writer_.execute("PRAGMA synchronous=FULL");
  writer_.execute("PRAGMA foreign_keys=ON");
  migrate();
}

void JobStore::migrate() {
  std::lock_guard lock(write_mutex_);
  writer_.execute(
      "CREATE TABLE IF NOT EXISTS schema_migrations (version INTEGER PRIMARY KEY, "
      "description TEXT NOT NULL, applied_at TEXT NOT NULL)");
  for (const auto& m : job_store_migrations()) {
    Transaction t(writer_);
    auto check = writer_.prepare("SELECT 1 FROM schema_migrations WHERE version = ?1");
    check.bind(1, static_cast<std::int64_t>(m.version));
    if (check.step()) continue;
    writer_.execute(m.sql);
    writer_.prepare("INSERT INTO schema_migrations (version, description, applied_at) "
                    "VALUES (?1, ?2, ?3)")
        .bind(1, static_cast<std::int64_t>(m.version))
        .bind(2, std::string_view(m.description))
        .bind(3, utc_now_iso())
        .run();
    t.commit();
  }
}

int JobStore::schema_version() {
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare("SELECT COALESCE(MAX(version), 0) FROM schema_migrations");
  s.step();
  return static_cast<int>(s.integer(0));
}

JobRecord JobStore::read_job(Statement& s) {
  JobRecord r;
  r.id = s.integer(0);
  r.kind = parse_job_kind(s.text(1)).value_or(JobKind::tension);
  r.status = parse_job_status(s.text(2)).value_or(JobStatus::failed);
  r.params = parse_or_null(s.text(3));
  r.seed = s.integer(4);
  r.code_version = s.text(5);
  r.reuse_key = s.text(6);
  r.study_id = s.optional_integer(7);
  r.reused_from = s.optional_integer(8);
  r.created_at = s.text(9);
  r.started_at = s.text(10);
  r.finished_at = s.text(11);
  r.error = s.text(12);
  r.summary = parse_or_null(s.text(13));
  r.result_path = s.text(14);
  r.attempts = s.integer(15);
  r.progress = {s.real(16), s.real(17), s.real(18), s.integer(19), s.real(20), s.real(21)};
  if (!s.is_null(22)) r.time_limit_s = s.real(22);
  r.error_code = s.text(23);
  r.solver_id = s.text(24);
  r.purged_at = s.text(25);
  if (!s.is_null(26)) r.checkpoint_interval_s = s.real(26);
  r.keep_final_state = s.integer(27) != 0;
  r.continues_job = s.optional_integer(28);
  r.resumed_from_step = s.optional_integer(29);
  r.resumes = s.integer(30);
  return r;
}

namespace {
void bind_new_job(Statement& s, const NewJob& job, std::string_view status,
                  const std::string& now) {
  s.bind(1, to_string(job.kind))
      .bind(2, status)
      .bind(3, job.params.dump())
      .bind(4, job.seed)
      .bind(5, job.code_version)
      .bind(6, job.reuse_key)
      .bind(7, job.study_id)
      .bind(8, now)
      .bind(15, job.time_limit_s)
      .bind(16, job.solver_id)
      .bind(17, job.checkpoint_interval_s)
      .bind(18, static_cast<std::int64_t>(job.keep_final_state))
      .bind(19, job.continues_job);
}
constexpr const char* kInsertJob =
    "INSERT INTO jobs (kind, status, params, seed, code_version, reuse_key, study_id, "
    "created_at, time_limit_s, solver_id, checkpoint_interval_s, keep_final_state, continues_job) "
    "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?15, ?16, ?17, ?18, ?19)";
}  // namespace

std::int64_t JobStore::insert_locked(const NewJob& job, const JobRecord* source,
                                     const std::string& now) {
  if (!source) {
    auto s = writer_.prepare(kInsertJob);
    bind_new_job(s, job, "queued", now);
    s.run();
    return writer_.last_insert_id();
  }
  auto s = writer_.prepare(
      "INSERT INTO jobs (kind, status, params, seed, code_version, reuse_key, study_id, "
      "created_at, reused_from, started_at, finished_at, summary, result_path, "
      "progress_fraction, progress_strain_percent, progress_stress_mpa, progress_steps, "
      "time_limit_s, solver_id, checkpoint_interval_s, keep_final_state, continues_job) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?8, ?8, ?10, ?11, 1, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19)");
  bind_new_job(s, job, "succeeded", now);
  // A chain of reuses points at the job that computed the result.
  s.bind(9, source->reused_from.value_or(source->id))
      .bind(10, source->summary.dump())
      .bind(11, source->result_path)
      .bind(12, source->progress.strain_percent)
      .bind(13, source->progress.stress_mpa)
      .bind(14, source->progress.steps);
  s.run();
  return writer_.last_insert_id();
}

std::int64_t JobStore::insert_job(const NewJob& job) {
  std::lock_guard lock(write_mutex_);
  return insert_locked(job, nullptr, utc_now_iso());
}

std::int64_t JobStore::insert_reused_job(const NewJob& job, const JobRecord& source) {
  std::lock_guard lock(write_mutex_);
  return insert_locked(job, &source, utc_now_iso());
}

std::int64_t JobStore::insert_study(JobKind kind, const nlohmann::json& base,
                                    const nlohmann::json& sweep, const std::vector<NewJob>& jobs,
                                    const std::vector<const JobRecord*>& reuse,
                                    std::vector<std::int64_t>& job_ids) {
  std::lock_guard lock(write_mutex_);
  Transaction t(writer_);
  const auto now = utc_now_iso();
  writer_.prepare("INSERT INTO studies (kind, base, sweep, job_count, created_at) "
                  "VALUES (?1, ?2, ?3, ?4, ?5)")
      .bind(1, to_string(kind))
      .bind(2, base.dump())
      .bind(3, sweep.dump())
      .bind(4, static_cast<std::int64_t>(jobs.size()))
      .bind(5, now)
      .run();
  const std::int64_t study_id = writer_.last_insert_id();
  job_ids.clear();
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    NewJob job = jobs[i];
    job.study_id = study_id;
    job_ids.push_back(insert_locked(job, i < reuse.size() ? reuse[i] : nullptr, now));
  }
  t.commit();
  return study_id;
}

std::optional<JobRecord> JobStore::job(std::int64_t id) {
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?1");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_job(s);
}

std::vector<JobRecord> JobStore::jobs(const JobFilter& filter) {
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare(std::string("SELECT ") + kJobColumns + " FROM jobs" +
                           where_clause(filter) + " ORDER BY id LIMIT ?3 OFFSET ?4");
  bind_filter(s, filter);
  s.bind(3, filter.limit).bind(4, filter.offset);
  std::vector<JobRecord> out;
  while (s.step()) out.push_back(read_job(s));
  return out;
}

std::int64_t JobStore::count_jobs(const JobFilter& filter) {
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare("SELECT COUNT(*) FROM jobs" + where_clause(filter));
  bind_filter(s, filter);
  s.step();
  return s.integer(0);
}

namespace {
constexpr const char* kStudyColumns = "id, kind, base, sweep, job_count, created_at";

StudyRecord read_study(Statement& s) {
  StudyRecord r;
  r.id = s.integer(0);
  r.kind = parse_job_kind(s.text(1)).value_or(JobKind::tension);
  r.base = parse_or_null(s.text(2));
  r.sweep = parse_or_null(s.text(3));
  r.job_count = s.integer(4);
  r.created_at = s.text(5);
  return r;
}
}  // namespace

std::optional<StudyRecord> JobStore::study(std::int64_t id) {
  return find_row("studies", kStudyColumns, id, read_study);
}

std::vector<StudyRecord> JobStore::studies(std::int64_t limit, std::int64_t offset) {
  return page_rows("studies", kStudyColumns, "id", limit, offset, read_study);
}

std::int64_t JobStore::count_studies() { return count_rows("studies"); }

std::int64_t JobStore::count_rows(const char* table) {
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare(std::string("SELECT COUNT(*) FROM ") + table);
  s.step();
  return s.integer(0);
}

StatusCounts JobStore::status_counts(std::optional<std::int64_t> study_id) {
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare(study_id ? "SELECT status, COUNT(*) FROM jobs WHERE study_id = ?1 "
                                      "GROUP BY status"
                                    : "SELECT status, COUNT(*) FROM jobs GROUP BY status");
  if (study_id) s.bind(1, *study_id);
  StatusCounts c;
  while (s.step()) {
    const auto n = s.integer(1);
    switch (parse_job_status(s.text(0)).value_or(JobStatus::failed)) {
      case JobStatus::queued: c.queued += n; break;
      case JobStatus::running: c.running += n; break;
      case JobStatus::succeeded: c.succeeded += n; break;
      case JobStatus::failed: c.failed += n; break;
      case JobStatus::cancelled: c.cancelled += n; break;
    }
  }
  return c;
}

std::optional<JobRecord> JobStore::find_reusable(const std::string& reuse_key,
                                                 const nlohmann::json& params, JobKind kind,
                                                 const std::string& solver_id) {
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare(std::string("SELECT ") + kJobColumns +
                           " FROM jobs WHERE reuse_key = ?1 AND status = 'succeeded' "
                           "AND purged_at IS NULL ORDER BY id DESC");
  s.bind(1, reuse_key);
  const std::string wanted = params.dump();
  while (s.step()) {
    JobRecord r = read_job(s);
    // The key is a hash: equal keys are only a hint, equal inputs decide.
    if (r.kind == kind && (solver_id.empty() || r.solver_id == solver_id) &&
        r.params.dump() == wanted)
      return r;
  }
  return std::nullopt;
}

bool JobStore::mark_running(std::int64_t id, const std::string& result_path) {
  std::lock_guard lock(write_mutex_);
  writer_.prepare("UPDATE jobs SET status = 'running', started_at = ?2, result_path = ?3, "
                  "attempts = attempts + 1, error = NULL, error_code = NULL "
                  "WHERE id = ?1 AND " + from_states_sql(JobStatus::running))
      .bind(1, id)
      .bind(2, utc_now_iso())
      .bind(3, result_path)
      .run();
  return writer_.changes() == 1;
}

namespace {
// Seconds between two of our ISO timestamps (same format, UTC).
double seconds_between(const std::string& a, const std::string& b) {
  auto parse = [](const std::string& t) -> double {
    std::tm tm{};
    int ms = 0;
    if (std::sscanf(t.c_str(), "%d-%d-%dT%d:%d:%d.%dZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                    &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &ms) != 7)
      return 0;
    tm.tm_year -= 1900;
    tm.tm_mon -= 1;
    return static_cast<double>(timegm(&tm)) + ms * 1e-3;
  };
  return parse(b) - parse(a);
}
}  // namespace

bool JobStore::mark_succeeded(std::int64_t id, const nlohmann::json& summary) {
  std::lock_guard lock(write_mutex_);
  Transaction t(writer_);
  auto q = writer_.prepare("SELECT started_at FROM jobs WHERE id = ?1 AND " +
                           from_states_sql(JobStatus::succeeded));
  q.bind(1, id);
  if (!q.step()) return false;
  const std::string started = q.text(0);
  const std::string now = utc_now_iso();
  writer_.prepare("UPDATE jobs SET status = 'succeeded', finished_at = ?2, duration_s = ?3, "
                  "summary = ?4, progress_fraction = 1, progress_eta_s = 0 "
                  "WHERE id = ?1 AND " + from_states_sql(JobStatus::succeeded))
      .bind(1, id)
      .bind(2, now)
      .bind(3, seconds_between(started, now))
      .bind(4, summary.dump())
      .run();
  t.commit();
  return true;
}

bool JobStore::mark_failed(std::int64_t id, const std::string& error,
                           const std::string& error_code) {
  std::lock_guard lock(write_mutex_);
  writer_.prepare("UPDATE jobs SET status = 'failed', finished_at = ?2, error = ?3, "
                  "error_code = ?4 WHERE id = ?1 AND " + from_states_sql(JobStatus::failed))
      .bind(1, id)
      .bind(2, utc_now_iso())
      .bind(3, error)
      .bind(4, error_code.empty() ? std::string("run_failed") : error_code)
      .run();
  return writer_.changes() == 1;
}

bool JobStore::mark_cancelled(std::int64_t id) {
  std::lock_guard lock(write_mutex_);
  writer_.prepare("UPDATE jobs SET status = 'cancelled', finished_at = ?2 WHERE id = ?1 AND " +
                  from_states_sql(JobStatus::cancelled))
      .bind(1, id)
      .bind(2, utc_now_iso())
      .run();
  return writer_.changes() == 1;
}

namespace {
constexpr const char* kResetProgress =
    "progress_fraction = 0, progress_strain_percent = 0, progress_stress_mpa = 0, "
    "progress_steps = 0, progress_steps_per_s = 0, progress_eta_s = 0";
}

bool JobStore::requeue(std::int64_t id) {
  std::lock_guard lock(write_mutex_);
  writer_.prepare(std::string("UPDATE jobs SET status = 'queued', started_at = NULL, ") +
                  kResetProgress + " WHERE id = ?1 AND " + from_states_sql(JobStatus::queued))
      .bind(1, id)
      .run();
  return writer_.changes() == 1;
}

void JobStore::note_resumed(std::int64_t id, std::int64_t step) {
  std::lock_guard lock(write_mutex_);
  writer_.prepare("UPDATE jobs SET resumed_from_step = ?2, resumes = resumes + 1 WHERE id = ?1")
      .bind(1, id)
      .bind(2, step)
      .run();
}

void JobStore::update_progress(std::int64_t id, const JobProgress& p) {
  std::lock_guard lock(write_mutex_);
  writer_.prepare("UPDATE jobs SET progress_fraction = ?2, progress_strain_percent = ?3, "
                  "progress_stress_mpa = ?4, progress_steps = ?5, progress_steps_per_s = ?6, "
                  "progress_eta_s = ?7 WHERE id = ?1 AND status = 'running'")
      .bind(1, id)
      .bind(2, p.fraction)
      .bind(3, p.strain_percent)
      .bind(4, p.stress_mpa)
      .bind(5, p.steps)
      .bind(6, p.steps_per_s)
      .bind(7, p.eta_s)
      .run();
}

std::vector<std::int64_t> JobStore::requeue_interrupted() {
  std::lock_guard lock(write_mutex_);
  Transaction t(writer_);
  std::vector<std::int64_t> ids;
  auto q = writer_.prepare("SELECT id FROM jobs WHERE status = 'running' ORDER BY id");
  while (q.step()) ids.push_back(q.integer(0));
  static_assert(can_transition(JobStatus::running, JobStatus::queued));
  writer_.execute(std::string("UPDATE jobs SET status = 'queued', started_at = NULL, ") +
                  kResetProgress + " WHERE status = 'running'");
  t.commit();
  return ids;
}

std::vector<std::int64_t> JobStore::mark_purged(std::int64_t id) {
  std::lock_guard lock(write_mutex_);
  Transaction t(writer_);
  auto q = writer_.prepare("SELECT result_path FROM jobs WHERE id = ?1 AND "
                           "status IN ('succeeded', 'failed', 'cancelled')");
  q.bind(1, id);
  if (!q.step()) return {};
  const std::string path = q.text(0);
  // Jobs that reused this one's result share its file: once the file is gone, all are purged.
  std::vector<std::int64_t> ids;
  auto sel = writer_.prepare(
      path.empty() ? "SELECT id FROM jobs WHERE id = ?1 AND purged_at IS NULL"
                   : "SELECT id FROM jobs WHERE (id = ?1 OR result_path = ?2) AND purged_at IS NULL "
                     "AND status IN ('succeeded', 'failed', 'cancelled') ORDER BY id");
  sel.bind(1, id);
  if (!path.empty()) sel.bind(2, path);
  while (sel.step()) ids.push_back(sel.integer(0));
  const std::string now = utc_now_iso();
  for (auto j : ids)
    writer_.prepare("UPDATE jobs SET purged_at = ?2 WHERE id = ?1").bind(1, j).bind(2, now).run();
  t.commit();
  return ids;
}

std::vector<std::int64_t> JobStore::purgeable_before(const std::string& cutoff, std::int64_t limit) {
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare("SELECT id FROM jobs WHERE purged_at IS NULL AND finished_at IS NOT NULL "
                           "AND finished_at < ?1 AND status IN ('succeeded', 'failed', 'cancelled') "
                           "ORDER BY finished_at, id LIMIT ?2");
  s.bind(1, cutoff).bind(2, limit);
  std::vector<std::int64_t> ids;
  while (s.step()) ids.push_back(s.integer(0));
  return ids;
}

std::vector<JobRecord> JobStore::queued_jobs() {
  return jobs(JobFilter{JobStatus::queued, std::nullopt, INT64_MAX, 0});
}

StoreMetrics JobStore::metrics() {
  StoreMetrics m;
  m.counts = status_counts();
  std::string sql = "SELECT COUNT(duration_s), COALESCE(SUM(duration_s), 0)";
  for (std::size_t i = 0; i < kDurationBuckets.size(); ++i)
    sql += ", COALESCE(SUM(duration_s <= ?" + std::to_string(i + 1) + "), 0)";
  sql += " FROM jobs WHERE duration_s IS NOT NULL";
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare(sql);
  for (std::size_t i = 0; i < kDurationBuckets.size(); ++i)
    s.bind(static_cast<int>(i + 1), kDurationBuckets[i]);
  s.step();
  m.duration_count = s.integer(0);
  m.duration_sum_s = s.real(1);
  for (std::size_t i = 0; i < kDurationBuckets.size(); ++i) {
    m.duration_bucket_le.push_back(kDurationBuckets[i]);
    m.duration_bucket_count.push_back(s.integer(static_cast<int>(i + 2)));
  }
  auto r = reader_.prepare("SELECT COALESCE(SUM(resumes), 0), COALESCE(SUM(resumes > 0), 0) FROM jobs");
  r.step();
  m.resumes = r.integer(0);
  m.resumed_jobs = r.integer(1);
  return m;
}

}  // namespace porodem
