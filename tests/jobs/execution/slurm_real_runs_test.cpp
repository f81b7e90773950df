// The real porodem binary (tiny specimens) through the Slurm executor on the one-node
// cluster: the same summaries and result files as the local executor, and a run warned of
// its time limit that resumes to the result of a run left alone.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "jobs/job_service.hpp"
#include "jobs/execution/local_executor.hpp"
#include "jobs/results/result_file.hpp"
#include "jobs/slurm_executor_fixture.hpp"
#include "jobs/execution/slurm_task_report.hpp"
#include "jobs/execution/solver_runner.hpp"

namespace porodem {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::SlurmExecutorTest;
using testing::wait_for;

// A summary without the figures that measure the machine rather than the run.
nlohmann::json physics_of(nlohmann::json summary) {
  for (const char* k : {"wall_s", "wall_dem_s", "wall_fluid_s", "wall_remesh_s"}) summary.erase(k);
  return summary;
}

// Runs a study through one service and returns each job's summary, by seed.
std::map<std::int64_t, nlohmann::json> run_study(const fs::path& data, std::unique_ptr<Executor> ex,
                                                 std::map<std::int64_t, std::string>* results) {
  ServiceOptions options;
  options.data_dir = data.string();
  JobService service(options, std::move(ex));
  service.start();
  const nlohmann::json base = {{"width_mm", 8},           {"height_mm", 8},
                               {"notch_depth_mm", 1.0},   {"max_strain_percent", 0.03},
                               {"snapshot_interval_strain_percent", 0.01}};
  const auto created = service.submit_study(JobKind::tension, base, {{"seed", {1, 2, 3}}}, true);
  const bool done = wait_for([&] {
    const auto c = service.store().status_counts();
    return c.succeeded + c.failed + c.cancelled == 3;
  }, 120s);
  std::map<std::int64_t, nlohmann::json> out;
  EXPECT_TRUE(done);
  for (auto id : created.job_ids) {
    const auto job = service.store().job(id).value();
    EXPECT_EQ(job.status, JobStatus::succeeded) << job.error;
    out[job.seed] = job.summary;
    if (results) (*results)[job.seed] = job.result_path;
  }
  return out;
}

TEST_F(SlurmExecutorTest, RealRunsMatchTheLocalExecutor) {
  const auto help = run_process({PORODEM_BINARY, "run", "--help"}, 30);
  PORODEM_REQUIRE_PIECE(help.exit_status == 0, PORODEM_BINARY << " run is not available: " << help.err);
  settings_.porodem_binary = PORODEM_BINARY;
  settings_.array_throttle = 2;
  std::map<std::int64_t, std::string> files;
  const auto on_slurm = run_study(dir_ / "slurm-data", std::make_unique<SlurmExecutor>(settings_), &files);
  const auto local = run_study(dir_ / "local-data",
                               std::make_unique<LocalExecutor>(2, solver_runner(), hdf5_sinks()), nullptr);
  ASSERT_EQ(on_slurm.size(), 3u);
  ASSERT_EQ(local.size(), 3u);
  for (const auto& [seed, summary] : local) {
    ASSERT_TRUE(summary.contains("tensile_strength_mpa")) << summary.dump();
    EXPECT_EQ(physics_of(on_slurm.at(seed)), physics_of(summary)) << "seed " << seed;
    // The result in the shared folder is complete and says the same.
    const ResultFile f = ResultFile::open(files.at(seed));
    EXPECT_EQ(physics_of(f.summary()), physics_of(summary));
    EXPECT_EQ(files.at(seed).rfind(settings_.results_dir.string(), 0), 0u) << files.at(seed);
  }
  // The progress the executor reads from a real run's stderr line (guards its format).
  const fs::path folder = fs::path(files.at(1)).parent_path();
  const std::int64_t id = std::stoll(folder.filename().string().substr(4));  // "job-<id>"
  std::ifstream in(folder / "slurm_id");
  std::string slurm_id;
  in >> slurm_id;
  SlurmCluster cluster(settings_);
  const auto state = cluster.observe({{id, slurm_id}}).at(id);
  ASSERT_TRUE(state.progress.has_value()) << "no progress line in " << folder / "task.log";
  EXPECT_GT(state.progress->strain_percent, 0.0);
  EXPECT_GT(state.progress->steps_per_s, 0.0);
  EXPECT_GT(state.progress->fraction, 0.0);
}

// The real binary, end to end through the service: a saturated specimen that runs for some
// seconds is warned mid-run as at its time limit (USR1 to the batch shell), checkpoints,
// requeues itself, resumes, and succeeds once with the same result as a run left alone.
TEST_F(SlurmExecutorTest, RealRunWarnedOfItsTimeLimitResumesAndMatchesAnUninterruptedRun) {
  const auto help = run_process({PORODEM_BINARY, "run", "--help"}, 30);
  PORODEM_REQUIRE_PIECE(help.out.find("--checkpoint") != std::string::npos,
                        PORODEM_BINARY << " run has no --checkpoint in this build");
  settings_.porodem_binary = PORODEM_BINARY;
  ServiceOptions options;
  options.data_dir = (dir_ / "data").string();
  auto executor = std::make_unique<SlurmExecutor>(settings_);
  SlurmExecutor* ex = executor.get();
  JobService service(options, std::move(executor));
  service.start();
  const nlohmann::json fields = {{"width_mm", 20}, {"height_mm", 20}, {"strain_rate_per_s", 0.05},
                                 {"saturation", 1.0}, {"seed", 3}};
  const std::int64_t id = service.submit(JobKind::tension, fields, true).id;
  // Under way: its progress line is in the log.
  ASSERT_TRUE(wait_for([&] { return job_file(*ex, id, "task.log").find("steps/s") != std::string::npos; }, 60s))
      << job_file(*ex, id, "task.log");
  const std::string task = ex->slurm_id(id);
  ASSERT_EQ(run_process({"scancel", "--signal=USR1", "--batch", task}, 30).exit_status, 0);
  ASSERT_TRUE(wait_for([&] { return service.store().job(id)->status == JobStatus::queued; }, 30s))
      << "status " << to_string(service.store().job(id)->status) << ", error " << service.store().job(id)->error;
  EXPECT_TRUE(fs::exists(ex->cluster().job_dir(id) / "result.h5.checkpoint"));
  end_requeue_hold(task);

  ASSERT_TRUE(wait_for([&] { return is_finished(service.store().job(id)->status); }, 90s));
  const JobRecord job = service.store().job(id).value();
  ASSERT_EQ(job.status, JobStatus::succeeded) << job.error;
  ASSERT_TRUE(job.resumed_from_step.has_value()) << job.summary.dump();
  EXPECT_GT(*job.resumed_from_step, 0);
  EXPECT_EQ(*job.resumed_from_step, job.summary.value("resumed_from_step", -1));
  EXPECT_EQ(job.resumes, 1);
  EXPECT_EQ(job.attempts, 2) << "ran twice on the cluster";
  EXPECT_FALSE(fs::exists(ex->cluster().job_dir(id) / "result.h5.checkpoint"));
  EXPECT_NE(job_file(*ex, id, "task.log").find("continued from step"), std::string::npos);

  // The same inputs, run straight through.
  const auto straight = run_process({PORODEM_BINARY, "run", "--params", (ex->cluster().job_dir(id) / "params.json").string(),
                                     "--out", (dir_ / "straight.h5").string(), "--json"}, 300);
  ASSERT_EQ(straight.exit_status, 0) << straight.err;
  nlohmann::json resumed = physics_of(job.summary);
  resumed.erase("resumed_from_step");
  EXPECT_EQ(resumed, physics_of(parse_summary(straight.out)));
  const ResultFile f = ResultFile::open(job.result_path);
  EXPECT_EQ(physics_of(f.summary()), physics_of(ResultFile::open((dir_ / "straight.h5").string()).summary()));
}

}  // namespace
}  // namespace porodem
