// The SQLite job store: schema migrations, WAL, durability across reopening, the state
// machine of a job, result reuse lookup, requeue after a crash, metrics.
#include "jobs/job_store.hpp"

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
  j.reuse_key = reuse_key(JobKind::tension, j.params, j.code_version);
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
  EXPECT_FALSE(store.find_reusable(job.reuse_key, job.params, JobKind::tension, "v-test"));
  store.mark_running(id, "1.h5");
  store.mark_succeeded(id, {{"tensile_strength_mpa", 3.0}});
  auto found = store.find_reusable(job.reuse_key, job.params, JobKind::tension, "v-test");
  ASSERT_TRUE(found);
  EXPECT_EQ(found->id, id);
  EXPECT_FALSE(store.find_reusable(job.reuse_key, job.params, JobKind::tension, "v-other"));
  EXPECT_FALSE(store.find_reusable(job.reuse_key, job.params, JobKind::permeability, "v-test"));
  const NewJob other = new_job(0.3, 3);
  EXPECT_FALSE(store.find_reusable(job.reuse_key, other.params, JobKind::tension, "v-test"));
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

}  // namespace
}  // namespace porodem
