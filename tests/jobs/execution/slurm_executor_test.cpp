// The Slurm executor against a real one-node Slurm (tests/jobs/slurm_cluster.sh) with the
// stand-in porodem of slurm_executor_fixture.hpp: a study as one throttled array, progress,
// cancel, kill, failure, sbatch's refusal, the stage table, and restarts of the executor and
// of the whole service. Where Slurm is missing, every test here says why and skips, or fails
// under CI=true (jobs/slurm_test_cluster.hpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "jobs/job_service.hpp"
#include "jobs/slurm_executor_fixture.hpp"

namespace porodem {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// The one cluster of this test program, stopped after its last test: it serves the Slurm
// tests of every file here (slurm_requeue_test.cpp, slurm_real_runs_test.cpp too).
const auto* g_cluster = ::testing::AddGlobalTestEnvironment(new testing::SlurmTestCluster);
using testing::Recorder;
using testing::SlurmExecutorTest;
using testing::wait_for;

TEST_F(SlurmExecutorTest, StudyRunsAsOneThrottledArrayWithProgressAndResults) {
  settings_.array_throttle = 2;
  SlurmExecutor ex(settings_);
  Recorder rec;
  for (std::int64_t id = 1; id <= 4; ++id) ex.submit(spec(id, 1010 + id));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return rec.ended(1) && rec.ended(2) && rec.ended(3) && rec.ended(4); }, 60s))
      << "events: " << ::testing::PrintToString(rec.events);

  std::set<std::string> arrays;
  for (std::int64_t id = 1; id <= 4; ++id) {
    EXPECT_EQ(rec.count("start " + std::to_string(id)), 1);
    ASSERT_EQ(rec.count("success " + std::to_string(id)), 1) << rec.errors[id];
    EXPECT_EQ(rec.summaries[id].value("f", 0), 1010 + id);
    // The result lives in the shared results folder, and the service is told so.
    EXPECT_EQ(rec.result_paths[id], ex.cluster().result_path(id).string());
    EXPECT_TRUE(fs::exists(ex.cluster().result_path(id)));
    EXPECT_FALSE(fs::exists(ex.cluster().result_path(id).string() + ".part"));
    std::ifstream in(ex.cluster().job_dir(id) / "slurm_id");
    std::string slurm_id;
    in >> slurm_id;
    EXPECT_EQ(slurm_id.substr(slurm_id.find('_') + 1), std::to_string(id - 1));
    arrays.insert(slurm_id.substr(0, slurm_id.find('_')));
    EXPECT_EQ(slurm_state(slurm_id), "COMPLETED");
  }
  EXPECT_EQ(arrays.size(), 1u) << "one study, one job array";
  // 1.1 to 1.4 s per task: the executor polls every 0.2 s, so it sees the progress file.
  EXPECT_GE(rec.progress_reports[4], 1);

  // The array carried the throttle.
  const auto r = run_process({"scontrol", "show", "job", *arrays.begin() + "_0"}, 30);
  EXPECT_NE(r.out.find("ArrayTaskThrottle=2"), std::string::npos) << r.out;
}

TEST_F(SlurmExecutorTest, ProgressFromTheRunsStderrLineWithoutAProgressFile) {
  SlurmExecutor ex(settings_);
  Recorder rec;
  ASSERT_NO_FATAL_FAILURE(run_alone_to_end(ex, rec, spec(1, 4000)));
  ASSERT_EQ(rec.count("success 1"), 1) << rec.errors[1];
  std::lock_guard l(rec.m);
  ASSERT_TRUE(rec.last_progress.count(1));
  const Progress& p = rec.last_progress[1];
  EXPECT_DOUBLE_EQ(p.strain, 0.025e-2);
  EXPECT_DOUBLE_EQ(p.stress, 3e6);
  EXPECT_DOUBLE_EQ(p.steps_per_s, 500);
  EXPECT_DOUBLE_EQ(p.eta_s, 1);
  EXPECT_DOUBLE_EQ(p.fraction, 0.5) << "strain over max_strain_percent (0.05 % by default)";
}

TEST_F(SlurmExecutorTest, CancelReachesScancel) {
  SlurmExecutor ex(settings_);
  Recorder rec;
  ASSERT_NO_FATAL_FAILURE(start_alone(ex, rec, spec(1, 3000)));
  const std::string slurm_id = ex.slurm_id(1);
  ASSERT_EQ(slurm_state(slurm_id), "RUNNING");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(ex.cancel(1));
  // Waits on the events and the cluster's state, not on a time: the bound only has to
  // be shorter than the minute the run would take if the cancel never reached it.
  ASSERT_TRUE(wait_for([&] { return rec.ended(1); }, 45s));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 45s);
  EXPECT_EQ(rec.count("cancelled 1"), 1);
  EXPECT_TRUE(wait_for([&] { return slurm_state(slurm_id) == "CANCELLED"; }, 30s)) << slurm_state(slurm_id);
  EXPECT_FALSE(fs::exists(ex.cluster().job_dir(1) / "exit")) << "the task was stopped, not finished";
  EXPECT_FALSE(ex.cancel(1)) << "no longer known to the executor";
}

// The stage table itself (no cluster needed): no stage goes to itself, a task reaches the
// cluster only through sbatch, and only the cluster's word makes it running.
TEST(SlurmStages, TheTableRefusesWhatNoCodePathMay) {
  using Stage = SlurmExecutor::Stage;
  constexpr Stage all[] = {Stage::waiting, Stage::submitting, Stage::submitted, Stage::running};
  for (Stage s : all) EXPECT_FALSE(SlurmExecutor::can_transition(s, s));
  EXPECT_FALSE(SlurmExecutor::can_transition(Stage::waiting, Stage::submitted));
  EXPECT_FALSE(SlurmExecutor::can_transition(Stage::waiting, Stage::running));
  EXPECT_FALSE(SlurmExecutor::can_transition(Stage::submitting, Stage::running));
  EXPECT_FALSE(SlurmExecutor::can_transition(Stage::running, Stage::submitting));
  EXPECT_TRUE(SlurmExecutor::can_transition(Stage::waiting, Stage::submitting));
  EXPECT_TRUE(SlurmExecutor::can_transition(Stage::running, Stage::submitted));
}

// Every change of stage the executor makes on the way of a success, a failure and a
// cancel is in the table, and a success goes the whole way in order.
TEST_F(SlurmExecutorTest, EveryStageChangeIsInTheTable) {
  using Stage = SlurmExecutor::Stage;
  SlurmExecutor ex(settings_);
  std::mutex m;
  std::map<std::int64_t, std::vector<Stage>> path;
  ex.observe_stages([&](std::int64_t id, Stage from, Stage to) {
    std::lock_guard l(m);
    EXPECT_TRUE(SlurmExecutor::can_transition(from, to));
    if (path[id].empty()) path[id].push_back(from);
    EXPECT_EQ(path[id].back(), from) << "job " << id;
    path[id].push_back(to);
  });
  Recorder rec;
  ex.submit(spec(1, 1005));
  ex.submit(spec(2, 2000));
  ex.submit(spec(3, 3000));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return rec.count("start 3") == 1; }, 60s));
  EXPECT_TRUE(ex.cancel(3));
  ASSERT_TRUE(wait_for([&] { return rec.ended(1) && rec.ended(2) && rec.ended(3); }, 60s))
      << ::testing::PrintToString(rec.events);
  std::lock_guard l(m);
  EXPECT_EQ(path[1], (std::vector<Stage>{Stage::waiting, Stage::submitting, Stage::submitted,
                                         Stage::running}));
  for (std::int64_t id : {2, 3}) {
    ASSERT_GE(path[id].size(), 4u) << "job " << id;
    EXPECT_EQ(path[id].back(), Stage::running) << "job " << id;
  }
}

TEST_F(SlurmExecutorTest, CancelWhileQueuedOnTheClusterStopsItBeforeItRuns) {
  settings_.array_throttle = 1;
  SlurmExecutor ex(settings_);
  Recorder rec;
  ex.submit(spec(1, 3000));
  ex.submit(spec(2, 1001));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return rec.count("start 1") == 1; }, 30s));
  const std::string second = ex.slurm_id(2);
  ASSERT_EQ(slurm_state(second), "PENDING");
  EXPECT_TRUE(ex.cancel(2));
  EXPECT_TRUE(ex.cancel(1));
  ASSERT_TRUE(wait_for([&] { return rec.ended(1) && rec.ended(2); }, 20s));
  EXPECT_EQ(rec.count("cancelled 2"), 1);
  EXPECT_EQ(rec.count("start 2"), 0) << "never ran";
  EXPECT_EQ(slurm_state(second), "CANCELLED");
}

TEST_F(SlurmExecutorTest, TaskKilledOnTheClusterFailsWithStateAndLogTail) {
  SlurmExecutor ex(settings_);
  Recorder rec;
  ASSERT_NO_FATAL_FAILURE(start_alone(ex, rec, spec(1, 3000)));
  ASSERT_TRUE(wait_for([&] { return fs::exists(ex.cluster().job_dir(1) / "task.log") &&
                                    fs::file_size(ex.cluster().job_dir(1) / "task.log") > 0; }, 10s));
  // What the kernel's OOM killer or an administrator on the node does: SIGKILL to every
  // process of the task at once (the batch script's process group), so that the task
  // writes nothing more and only Slurm knows how it ended.
  std::ifstream started(ex.cluster().job_dir(1) / "started");
  std::string array_task, raw, host, pid;
  started >> array_task >> raw >> host >> pid;
  ASSERT_FALSE(pid.empty());
  ASSERT_EQ(kill(-getpgid(std::stoi(pid)), SIGKILL), 0) << std::strerror(errno);
  ASSERT_TRUE(wait_for([&] { return rec.ended(1); }, 30s));
  ASSERT_EQ(rec.count("failure 1"), 1) << ::testing::PrintToString(rec.events);
  const std::string& error = rec.errors[1];
  EXPECT_NE(error.find("FAILED"), std::string::npos) << error;
  EXPECT_NE(error.find("signal 9 (SIGKILL)"), std::string::npos) << error;
  EXPECT_NE(error.find("step 10: long run"), std::string::npos) << "log tail: " << error;
}

TEST_F(SlurmExecutorTest, CancelledOnTheClusterIsAFailureNotAUserCancel) {
  SlurmExecutor ex(settings_);
  Recorder rec;
  ASSERT_NO_FATAL_FAILURE(start_alone(ex, rec, spec(1, 3000)));
  ASSERT_EQ(run_process({"scancel", ex.slurm_id(1)}, 30).exit_status, 0);
  ASSERT_TRUE(wait_for([&] { return rec.ended(1); }, 30s));
  ASSERT_EQ(rec.count("failure 1"), 1);
  EXPECT_NE(rec.errors[1].find("CANCELLED"), std::string::npos) << rec.errors[1];
  EXPECT_NE(rec.errors[1].find("not through the service"), std::string::npos) << rec.errors[1];
}

TEST_F(SlurmExecutorTest, FailingRunShowsExitStatusAndLogTail) {
  SlurmExecutor ex(settings_);
  Recorder rec;
  ASSERT_NO_FATAL_FAILURE(run_alone_to_end(ex, rec, spec(7, 2000)));
  ASSERT_EQ(rec.count("failure 7"), 1);
  const std::string& error = rec.errors[7];
  EXPECT_NE(error.find("exited with status 3"), std::string::npos) << error;
  EXPECT_NE(error.find("specimen exploded"), std::string::npos) << error;
  EXPECT_NE(error.find("step 20"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(ex.cluster().result_path(7)));
}

TEST_F(SlurmExecutorTest, SbatchRefusalFailsTheJobsWithSlurmsMessage) {
  settings_.partition = "no-such-partition";
  SlurmExecutor ex(settings_);
  Recorder rec;
  ASSERT_NO_FATAL_FAILURE(run_alone_to_end(ex, rec, spec(1, 1001)));
  ASSERT_EQ(rec.count("failure 1"), 1);
  EXPECT_NE(rec.errors[1].find("invalid partition"), std::string::npos) << rec.errors[1];
}

TEST_F(SlurmExecutorTest, RestartReattachesInsteadOfResubmitting) {
  settings_.array_throttle = 2;
  std::map<std::int64_t, std::string> first_ids;
  {
    SlurmExecutor ex(settings_);
    Recorder rec;
    for (std::int64_t id = 1; id <= 5; ++id) ex.submit(spec(id, 1015));
    ex.start(rec);
    ASSERT_TRUE(wait_for([&] { return rec.count("start 1") + rec.count("start 2") >= 1; }, 30s));
    for (std::int64_t id = 1; id <= 5; ++id) first_ids[id] = ex.slurm_id(id);
    ex.stop();  // the service goes away; the array goes on
  }
  // Jobs 1-2 may finish, 3-5 wait or run, while no service watches.
  std::this_thread::sleep_for(1s);
  SlurmExecutor ex(settings_);
  Recorder rec;
  for (std::int64_t id = 1; id <= 5; ++id) ex.submit(spec(id, 1015));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] {
    for (std::int64_t id = 1; id <= 5; ++id)
      if (!rec.ended(id)) return false;
    return true;
  }, 60s)) << ::testing::PrintToString(rec.events);
  for (std::int64_t id = 1; id <= 5; ++id) {
    EXPECT_EQ(rec.count("success " + std::to_string(id)), 1) << rec.errors[id];
    EXPECT_EQ(ex.cluster().result_path(id), rec.result_paths[id]);
    std::ifstream in(ex.cluster().job_dir(id) / "slurm_id");
    std::string now;
    in >> now;
    EXPECT_EQ(now, first_ids[id]) << "job " << id << " was submitted again";
  }
  // The cluster ran exactly five tasks under this test's folder: one array, nothing more.
  const auto array = first_ids[1].substr(0, first_ids[1].find('_'));
  const auto q = run_process({"squeue", "-h", "-r", "-t", "all", "-o", "%F|%j"}, 30);
  int tasks = 0, other_arrays = 0;
  std::istringstream lines(q.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(array + "|", 0) == 0) ++tasks;
  }
  (void)other_arrays;
  EXPECT_EQ(tasks, 5) << q.out;
}

// The whole service (store, queue, executor) stopped mid-study and started again on the
// same data folder: every job ends succeeded once, none is lost, none submitted twice.
TEST_F(SlurmExecutorTest, ServiceRestartMidStudyLosesAndDuplicatesNothing) {
  settings_.array_throttle = 2;
  ServiceOptions options;
  options.data_dir = (dir_ / "data").string();
  std::vector<std::int64_t> ids;
  std::map<std::int64_t, std::string> first_ids;
  {
    auto executor = std::make_unique<SlurmExecutor>(settings_);
    SlurmExecutor* ex = executor.get();
    JobService service(options, std::move(executor));
    service.start();
    auto created = service.submit_study(JobKind::tension, nlohmann::json::object(),
                                        {{"seed", {1012, 1013, 1014, 1015, 1016, 1017}}}, true);
    ids = created.job_ids;
    ASSERT_EQ(ids.size(), 6u);
    ASSERT_TRUE(wait_for([&] { return service.store().status_counts().running >= 1; }, 30s));
    for (auto id : ids) first_ids[id] = ex->slurm_id(id);
  }  // the service stops; its tasks go on on the cluster

  auto executor = std::make_unique<SlurmExecutor>(settings_);
  JobService service(options, std::move(executor));
  service.start();
  ASSERT_TRUE(wait_for([&] { return service.store().status_counts().succeeded == 6; }, 90s))
      << "counts: running " << service.store().status_counts().running << ", failed "
      << service.store().status_counts().failed;
  EXPECT_EQ(service.store().status_counts().total(), 6);
  std::set<std::string> arrays;
  for (auto id : ids) {
    const auto job = service.store().job(id).value();
    EXPECT_EQ(job.status, JobStatus::succeeded) << job.error;
    EXPECT_EQ(job.summary.value("f", 0), job.seed);
    EXPECT_TRUE(fs::exists(job.result_path)) << job.result_path;
    std::ifstream in(fs::path(settings_.results_dir) / ("job-" + std::to_string(id)) / "slurm_id");
    std::string now;
    in >> now;
    EXPECT_EQ(now, first_ids[id]);
    arrays.insert(now.substr(0, now.find('_')));
  }
  EXPECT_EQ(arrays.size(), 1u);
}

TEST_F(SlurmExecutorTest, StoppedBetweenSbatchAndRecordingTheIdFindsTheArrayByName) {
  SlurmCluster cluster(settings_);
  const nlohmann::json params = to_json(spec(4, 1001).params);
  const auto ids = cluster.submit({SlurmJob{3, JobKind::tension, to_json(spec(3, 1001).params)},
                                   SlurmJob{4, JobKind::tension, params}}, "t");
  ASSERT_EQ(ids.size(), 2u);
  fs::remove(cluster.job_dir(4) / "slurm_id");
  fs::remove(cluster.job_dir(4) / "started");  // may already be there: the task is quick
  EXPECT_EQ(cluster.recover_slurm_id(4, params), ids[1]);
  // Other parameters in the folder: not this job's task.
  nlohmann::json other = params;
  other["seed"] = 1002;
  EXPECT_FALSE(cluster.recover_slurm_id(4, other));
}

}  // namespace
}  // namespace porodem
