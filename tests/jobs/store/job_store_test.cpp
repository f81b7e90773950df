// The SQLite job store: schema migrations, WAL, durability across reopening, the state
// machine of a job, result reuse lookup, requeue after a crash, metrics.
#include "jobs/store/job_store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "jobs/job_input.hpp"
#include "jobs/temp_dir.hpp"

namespace porodem {
namespace {

NewJob new_job(double saturation, std::int64_t seed = 1) {
  Parameters p;
  p.saturation = saturation;
  p.seed = seed;
  NewJob j;
  j.params = to_json(p);
  j.seed = seed;
  j.code_version = "v-test";
  j.solver_id = "solver-a";
  j.reuse_key = reuse_key(JobKind::tension, j.params);
  return j;
}

TEST(JobStore, FreshDatabaseHasEveryMigrationAndWal) {
  const auto path = testing::fresh_dir("store") + "/jobs.db";
  JobStore store(path);
  EXPECT_EQ(store.schema_version(), job_store_migrations().back().version);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &s, nullptr);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)), "wal");
  sqlite3_finalize(s);
  sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM schema_migrations", -1, &s, nullptr);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(s, 0), static_cast<int>(job_store_migrations().size()));
  sqlite3_finalize(s);
  sqlite3_close(db);
}

TEST(JobStore, OlderSchemaIsMigratedAndDataKept) {
  const auto path = testing::fresh_dir("store") + "/jobs.db";
  {
    // A database as version 1 left it, with one job in it.
    Database db(path);
    db.execute("CREATE TABLE schema_migrations (version INTEGER PRIMARY KEY, "
               "description TEXT NOT NULL, applied_at TEXT NOT NULL)");
    db.execute(job_store_migrations()[0].sql);
    db.execute("INSERT INTO schema_migrations VALUES (1, 'jobs and studies', 'then')");
    db.execute("INSERT INTO jobs (kind, status, params, seed, code_version, reuse_key, created_at) "
               "VALUES ('tension', 'queued', '{}', 1, 'old', 'k', 'then')");
  }
  JobStore store(path);
  EXPECT_EQ(store.schema_version(), job_store_migrations().back().version);
  ASSERT_TRUE(store.job(1));
  EXPECT_EQ(store.job(1)->code_version, "old");
  Database check(path);
  auto s = check.prepare("SELECT COUNT(*) FROM sqlite_master WHERE name = 'jobs_by_reuse_key'");
  ASSERT_TRUE(s.step());
  EXPECT_EQ(s.integer(0), 1);
  // Opening again applies nothing twice.
  JobStore again(path);
  EXPECT_EQ(again.schema_version(), job_store_migrations().back().version);
}

TEST(JobStore, EveryEarlierSchemaIsMigratedWithItsData) {
  const auto& migrations = job_store_migrations();
  for (std::size_t applied = 1; applied < migrations.size(); ++applied) {
    SCOPED_TRACE("from schema " + std::to_string(migrations[applied - 1].version));
    const auto path = testing::fresh_dir("store-v" + std::to_string(applied)) + "/jobs.db";
    {
      // The database as that version left it: its migrations, a study, a succeeded job in
      // it with a summary, and a queued one.
      Database db(path);
      db.execute("CREATE TABLE schema_migrations (version INTEGER PRIMARY KEY, "
                 "description TEXT NOT NULL, applied_at TEXT NOT NULL)");
      for (std::size_t i = 0; i < applied; ++i) {
        db.execute(migrations[i].sql);
        db.prepare("INSERT INTO schema_migrations VALUES (?1, ?2, 'then')")
            .bind(1, static_cast<std::int64_t>(migrations[i].version))
            .bind(2, std::string_view(migrations[i].description))
            .run();
      }
      db.execute("INSERT INTO studies (kind, base, sweep, job_count, created_at) "
                 "VALUES ('tension', '{}', '{\"seed\": [1, 2]}', 2, 'then')");
      db.execute("INSERT INTO jobs (kind, status, params, seed, code_version, reuse_key, study_id, "
                 "created_at, finished_at, summary, result_path, duration_s) VALUES ('tension', "
                 "'succeeded', '{\"seed\": 1}', 1, 'old', 'k1', 1, 'then', 'later', "
                 "'{\"tensile_strength_mpa\": 3.5}', 'results/1.h5', 12.5)");
      db.execute("INSERT INTO jobs (kind, status, params, seed, code_version, reuse_key, study_id, "
                 "created_at) VALUES ('tension', 'queued', '{\"seed\": 2}', 2, 'old', 'k2', 1, 'then')");
    }
    JobStore store(path);
    EXPECT_EQ(store.schema_version(), migrations.back().version);
    const auto done = store.job(1).value();
    EXPECT_EQ(done.status, JobStatus::succeeded);
    EXPECT_EQ(done.code_version, "old");
    EXPECT_DOUBLE_EQ(done.summary["tensile_strength_mpa"].get<double>(), 3.5);
    EXPECT_EQ(done.result_path, "results/1.h5");
    EXPECT_EQ(done.study_id, 1);
    EXPECT_EQ(done.solver_id, "") << "an unknown solver: never reused";
    EXPECT_FALSE(done.time_limit_s);
    EXPECT_EQ(store.queued_jobs().size(), 1u);
    EXPECT_EQ(store.study(1)->job_count, 2);
    EXPECT_EQ(store.metrics().duration_count, 1);
    // The migrated store works as a new one: a job goes through its states.
    ASSERT_TRUE(store.mark_running(2, "results/2.h5"));
    ASSERT_TRUE(store.mark_failed(2, "boom", "time_limit"));
    EXPECT_EQ(store.job(2)->error_code, "time_limit");
    EXPECT_FALSE(done.purged()) << "nothing was purged before purging existed";
    EXPECT_EQ(store.mark_purged(1), std::vector<std::int64_t>{1});
    EXPECT_TRUE(store.job(1)->purged());
  }
}

TEST(JobStore, PurgeMarksOnlyFinishedJobsAndTheirSharersAndHidesThemFromReuse) {
  JobStore store(testing::fresh_dir("store") + "/jobs.db");
  const auto queued = store.insert_job(new_job(0.3));
  EXPECT_TRUE(store.mark_purged(queued).empty()) << "a queued job is never purged";
  EXPECT_TRUE(store.mark_purged(999).empty());
  const auto done = store.insert_job(new_job(0.4));
  ASSERT_TRUE(store.mark_running(done, "r/done.h5"));
  ASSERT_TRUE(store.mark_succeeded(done, {{"x", 1}}));
  const auto src = store.job(done).value();
  const auto reused = store.insert_reused_job(new_job(0.4), src);
  ASSERT_TRUE(store.find_reusable(src.reuse_key, src.params, src.kind, ""));
  // Nothing finished before the cutoff yet; then both are.
  EXPECT_TRUE(store.purgeable_before("2000-01-01T00:00:00.000Z", 10).empty());
  EXPECT_EQ(store.purgeable_before("9999-01-01T00:00:00.000Z", 10),
            (std::vector<std::int64_t>{done, reused}));
  EXPECT_EQ(store.mark_purged(done), (std::vector<std::int64_t>{done, reused}));
  EXPECT_TRUE(store.job(reused)->purged());
  EXPECT_FALSE(store.job(queued)->purged());
  EXPECT_FALSE(store.find_reusable(src.reuse_key, src.params, src.kind, ""));
  EXPECT_TRUE(store.purgeable_before("9999-01-01T00:00:00.000Z", 10).empty());
  EXPECT_TRUE(store.mark_purged(done).empty()) << "already purged: nothing new marked";
}

TEST(JobStore, CommittedJobSurvivesReopening) {
  const auto path = testing::fresh_dir("store") + "/jobs.db";
  std::int64_t id = 0;
  {
    JobStore store(path);
    id = store.insert_job(new_job(0.5, 3));
  }
  JobStore store(path);
  auto j = store.job(id);
  ASSERT_TRUE(j);
  EXPECT_EQ(j->status, JobStatus::queued);
  EXPECT_EQ(j->seed, 3);
  EXPECT_DOUBLE_EQ(j->params["saturation"].get<double>(), 0.5);
  EXPECT_FALSE(j->created_at.empty());
}

TEST(JobStore, TransitionsOnlyFromTheStateTheyName) {
  JobStore store(testing::fresh_dir("store") + "/jobs.db");
  const auto id = store.insert_job(new_job(0));
  EXPECT_FALSE(store.mark_succeeded(id, {{"x", 1}}));  // not running yet
  EXPECT_TRUE(store.mark_running(id, "r.h5"));
  EXPECT_FALSE(store.mark_running(id, "r.h5"));       // already running
  store.update_progress(id, JobProgress{0.5, 0.01, 2.0, 100, 1000, 3});
  EXPECT_DOUBLE_EQ(store.job(id)->progress.fraction, 0.5);
  EXPECT_TRUE(store.mark_succeeded(id, {{"tensile_strength_mpa", 2.5}}));
  EXPECT_FALSE(store.mark_cancelled(id));             // finished jobs stay finished
  EXPECT_FALSE(store.mark_failed(id, "late"));
  const auto j = store.job(id).value();
  EXPECT_EQ(j.status, JobStatus::succeeded);
  EXPECT_EQ(j.result_path, "r.h5");
  EXPECT_EQ(j.attempts, 1);
  EXPECT_DOUBLE_EQ(j.summary["tensile_strength_mpa"].get<double>(), 2.5);
  EXPECT_FALSE(j.finished_at.empty());

  const auto c = store.insert_job(new_job(0.1));
  EXPECT_TRUE(store.mark_cancelled(c));
  EXPECT_FALSE(store.mark_running(c, "x"));           // a cancelled job never starts
  const auto f = store.insert_job(new_job(0.2));
  store.mark_running(f, "");
  EXPECT_TRUE(store.mark_failed(f, "diverged"));
  EXPECT_EQ(store.job(f)->error, "diverged");
}

TEST(JobStore, InterruptedJobsAreQueuedAgainInOrder) {
  const auto path = testing::fresh_dir("store") + "/jobs.db";
  std::int64_t a, b, c;
  {
    JobStore store(path);
    a = store.insert_job(new_job(0));
    b = store.insert_job(new_job(0.1));
    c = store.insert_job(new_job(0.2));
    store.mark_running(a, "a.h5");
    store.mark_running(c, "c.h5");
    store.update_progress(a, JobProgress{0.7, 0, 0, 7, 0, 0});
  }  // the process dies here with a and c running
  JobStore store(path);
  EXPECT_EQ(store.requeue_interrupted(), (std::vector<std::int64_t>{a, c}));
  const auto queued = store.queued_jobs();
  ASSERT_EQ(queued.size(), 3u);
  EXPECT_EQ(queued[0].id, a);
  EXPECT_EQ(queued[1].id, b);
  EXPECT_EQ(queued[2].id, c);
  EXPECT_DOUBLE_EQ(queued[0].progress.fraction, 0.0);
  EXPECT_TRUE(store.requeue_interrupted().empty());
}

TEST(JobStore, ReuseNeedsEqualInputsAndSuccess) {
  JobStore store(testing::fresh_dir("store") + "/jobs.db");
  const NewJob job = new_job(0.3, 2);
  const auto id = store.insert_job(job);
  EXPECT_FALSE(store.find_reusable(job.reuse_key, job.params, JobKind::tension, "solver-a"));
  store.mark_running(id, "1.h5");
  store.mark_succeeded(id, {{"tensile_strength_mpa", 3.0}});
  auto found = store.find_reusable(job.reuse_key, job.params, JobKind::tension, "solver-a");
  ASSERT_TRUE(found);
  EXPECT_EQ(found->id, id);
  EXPECT_EQ(found->solver_id, "solver-a");
  // Another solver build never shares it, unless any solver will do ("").
  EXPECT_FALSE(store.find_reusable(job.reuse_key, job.params, JobKind::tension, "solver-b"));
  EXPECT_TRUE(store.find_reusable(job.reuse_key, job.params, JobKind::tension, ""));
  EXPECT_FALSE(store.find_reusable(job.reuse_key, job.params, JobKind::permeability, "solver-a"));
  const NewJob other = new_job(0.3, 3);
  EXPECT_FALSE(store.find_reusable(job.reuse_key, other.params, JobKind::tension, "solver-a"));
  EXPECT_NE(job.reuse_key, other.reuse_key);

  const auto copy = store.insert_reused_job(job, *found);
  const auto r = store.job(copy).value();
  EXPECT_EQ(r.status, JobStatus::succeeded);
  EXPECT_EQ(r.reused_from, id);
  EXPECT_EQ(r.result_path, "1.h5");
  EXPECT_DOUBLE_EQ(r.summary["tensile_strength_mpa"].get<double>(), 3.0);
}

TEST(JobStore, StudyAndItsJobsInOneTransaction) {
  JobStore store(testing::fresh_dir("store") + "/jobs.db");
  std::vector<NewJob> jobs = {new_job(0), new_job(0.5), new_job(1.0)};
  std::vector<std::int64_t> ids;
  const auto sid = store.insert_study(JobKind::tension, {{"width_mm", 8}},
                                      {{"saturation", {0, 0.5, 1.0}}}, jobs, {}, ids);
  ASSERT_EQ(ids.size(), 3u);
  const auto s = store.study(sid).value();
  EXPECT_EQ(s.job_count, 3);
  EXPECT_EQ(s.sweep["saturation"].size(), 3u);
  const auto mine = store.jobs(JobFilter{std::nullopt, sid, 100, 0});
  ASSERT_EQ(mine.size(), 3u);
  for (const auto& j : mine) EXPECT_EQ(j.study_id, sid);
  EXPECT_EQ(store.status_counts(sid).queued, 3);
  EXPECT_EQ(store.count_studies(), 1);
}

TEST(JobStore, MetricsCountStatusesAndDurations) {
  JobStore store(testing::fresh_dir("store") + "/jobs.db");
  for (int i = 0; i < 3; ++i) {
    const auto id = store.insert_job(new_job(0.1 * i));
    store.mark_running(id, "");
    store.mark_succeeded(id, {});
  }
  store.insert_job(new_job(0.9));
  const auto m = store.metrics();
  EXPECT_EQ(m.counts.succeeded, 3);
  EXPECT_EQ(m.counts.queued, 1);
  EXPECT_EQ(m.duration_count, 3);
  ASSERT_FALSE(m.duration_bucket_count.empty());
  EXPECT_EQ(m.duration_bucket_count.back(), 3);  // all well under two hours
}

// Every (from, to) pair of statuses: the store makes the change exactly when the table
// (kJobTransitions) lists it, and refuses it otherwise.
TEST(JobStore, EveryStatusChangeIsTheTablesAndNoOther) {
  const auto path = testing::fresh_dir("store") + "/jobs.db";
  JobStore store(path);
  constexpr JobStatus all[] = {JobStatus::queued, JobStatus::running, JobStatus::succeeded,
                               JobStatus::failed, JobStatus::cancelled};
  // A fresh job brought to `from` along the table's own transitions.
  auto job_in = [&](JobStatus from) {
    const auto id = store.insert_job(new_job(0));
    if (from == JobStatus::queued) return id;
    EXPECT_TRUE(store.mark_running(id, "r.h5"));
    if (from == JobStatus::succeeded) {
      EXPECT_TRUE(store.mark_succeeded(id, {{"f", 1}}));
    } else if (from == JobStatus::failed) {
      EXPECT_TRUE(store.mark_failed(id, "boom"));
    } else if (from == JobStatus::cancelled) {
      EXPECT_TRUE(store.mark_cancelled(id));
    }
    EXPECT_EQ(store.job(id)->status, from);
    return id;
  };
  auto change = [&](std::int64_t id, JobStatus to) {
    switch (to) {
      case JobStatus::queued: return store.requeue(id);
      case JobStatus::running: return store.mark_running(id, "r.h5");
      case JobStatus::succeeded: return store.mark_succeeded(id, {{"f", 1}});
      case JobStatus::failed: return store.mark_failed(id, "boom");
      case JobStatus::cancelled: return store.mark_cancelled(id);
    }
    return false;
  };
  int allowed = 0;
  for (JobStatus from : all)
    for (JobStatus to : all) {
      const auto id = job_in(from);
      const bool changed = change(id, to);
      EXPECT_EQ(changed, can_transition(from, to)) << to_string(from) << " -> " << to_string(to);
      EXPECT_EQ(store.job(id)->status, changed ? to : from) << to_string(from) << " -> " << to_string(to);
      allowed += changed;
    }
  EXPECT_EQ(allowed, static_cast<int>(kJobTransitions.size()));
  EXPECT_FALSE(can_transition(JobStatus::succeeded, JobStatus::running));
  EXPECT_FALSE(can_transition(JobStatus::cancelled, JobStatus::queued));
}

// A calibration finishes once, from running, and only to a finished status.
TEST(JobStore, CalibrationStatusChangesAreTheTables) {
  const auto path = testing::fresh_dir("store") + "/jobs.db";
  JobStore store(path);
  const auto id = store.insert_calibration({{"r", 1}}, {{"s", 1}});
  EXPECT_THROW(store.finish_calibration(id, JobStatus::queued, "x", "x", {}), std::logic_error);
  EXPECT_EQ(store.calibration(id)->status, JobStatus::running);
  EXPECT_TRUE(store.finish_calibration(id, JobStatus::succeeded, "converged", "done", {}));
  EXPECT_FALSE(store.finish_calibration(id, JobStatus::failed, "iteration_limit", "again", {}));
  EXPECT_EQ(store.calibration(id)->status, JobStatus::succeeded);
  EXPECT_TRUE(can_calibration_transition(JobStatus::running, JobStatus::cancelled));
  EXPECT_FALSE(can_calibration_transition(JobStatus::succeeded, JobStatus::cancelled));
}

}  // namespace
}  // namespace porodem
