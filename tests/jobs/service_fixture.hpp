// A JobService on a temp folder with the fake solver and real HDF5 result files; shared by
// the jobs, api and server tests.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "jobs/fake_solver.hpp"
#include "jobs/results/hdf5_result_writer.hpp"
#include "jobs/job_service.hpp"
#include "jobs/execution/local_executor.hpp"
#include "jobs/store/sqlite_database.hpp"
#include "jobs/temp_dir.hpp"

namespace porodem::testing {

inline SinkFactory test_sinks() {
  return [](const JobSpec& job) -> std::unique_ptr<ResultSink> {
    if (job.result_path.empty()) return std::make_unique<NullResultSink>();
    return std::make_unique<Hdf5ResultWriter>(job.result_path);
  };
}

inline std::unique_ptr<JobService> make_service(const std::string& dir, std::size_t workers = 2,
                                                JobRunner runner = fake_runner(),
                                                ServiceOptions options = {}) {
  options.data_dir = dir;
  if (options.code_version.empty()) options.code_version = "test-version";
  return std::make_unique<JobService>(
      options, std::make_unique<LocalExecutor>(workers, std::move(runner), test_sinks()));
}

inline bool wait_until(const std::function<bool()>& done, double timeout_s = 20) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

inline bool job_has_status(JobService& s, std::int64_t id, JobStatus status) {
  auto j = s.job(id);
  return j && j->status == status;
}

// After a load: the store's database passes SQLite's integrity check and holds no job twice
// (the load gave every job a seed of its own).
inline void expect_store_intact(const std::string& database_path) {
  Database db(database_path);
  auto check = db.prepare("PRAGMA integrity_check");
  ASSERT_TRUE(check.step());
  EXPECT_EQ(check.text(0), "ok");
  auto per_seed = db.prepare("SELECT COUNT(*), COUNT(DISTINCT seed) FROM jobs");
  ASSERT_TRUE(per_seed.step());
  EXPECT_EQ(per_seed.integer(0), per_seed.integer(1));
}

}  // namespace porodem::testing
