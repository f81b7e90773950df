// The Slurm executor against a real one-node Slurm (tests/jobs/slurm_cluster.sh), with a
// stand-in for the porodem binary whose behaviour the job's seed picks, so that each case
// (quick success, failure with a log, a long run to cancel or kill) takes seconds:
//   seed 1xxx: progress, then success after (seed - 1000) / 10 s, summary {"f": seed}
//   seed 2xxx: three lines on stderr, exit status 3
//   seed 3xxx: runs for a minute (to be cancelled or killed)
//   seed 4xxx: no progress file, but porodem run's progress line on stderr; success after 2 s
//   seed 5xxx: a checkpointing run, as `porodem run --checkpoint FILE` behaves: on USR1 or
//              TERM it writes FILE ("4096", the step) and exits 75; started again with FILE
//              there, it continues (progress and summary say "resumed_from_step": 4096),
//              succeeds after 1.5 s and deletes FILE. Its arguments go to fake-args.
// RealRunsMatchTheLocalExecutor runs the real porodem binary (tiny specimens) through both
// executors and compares the summaries.
// Where Slurm or a piece of the binary is missing, every test here says why and skips, or fails
// under CI=true (jobs/slurm_test_cluster.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "jobs/job_service.hpp"
#include "jobs/local_executor.hpp"
#include "jobs/result_file.hpp"
#include "jobs/process.hpp"
#include "jobs/slurm_executor.hpp"
#include "jobs/slurm_task_report.hpp"
#include "jobs/solver_runner.hpp"
#include "jobs/slurm_test_cluster.hpp"
#include "jobs/text_utilities.hpp"

namespace porodem {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const char* kFakePorodem = R"(#!/bin/bash
# Stand-in for `porodem run` in the Slurm executor's tests.
if [ "$2" = --help ]; then echo "  --progress-file FILE"; echo "  --checkpoint FILE"; exit 0; fi
all="$*"
while [ $# -gt 0 ]; do
  case "$1" in
    --params) params="$2"; shift ;;
    --out) out="$2"; shift ;;
    --progress-file) progress="$2"; shift ;;
    --checkpoint) checkpoint="$2"; shift ;;
    --checkpoint-interval) shift ;;
  esac
  shift
done
seed=$(sed -n 's/^ *"seed": *\([0-9]*\).*/\1/p' "$params")
case $seed in
  1*) echo '{"fraction": 0.5, "strain_percent": 0.01, "stress_mpa": 2.5, "steps": 1000, "steps_per_s": 10, "eta_s": 1}' > "$progress.tmp"
      mv "$progress.tmp" "$progress"
      sleep $(( (seed - 1000) / 10 )).$(( (seed - 1000) % 10 ))
      echo data > "$out.part" && mv "$out.part" "$out"
      echo "{\"f\": $seed, \"stop_reason\": \"softened\"}" ;;
  2*) echo "step 10: stress 1 MPa" >&2; echo "step 20: stress 2 MPa" >&2
      echo "porodem run: specimen exploded" >&2; exit 3 ;;
  3*) echo "step 10: long run" >&2; sleep 60 ;;
  4*) printf '\rstrain 0.01000 %%  stress 1.000 MPa  400 steps/s  ETA 3 s   ' >&2
      printf '\rstrain 0.02500 %%  stress 3.000 MPa  500 steps/s  ETA 1 s   ' >&2
      sleep 2; printf '\r%78s\r' "" >&2
      echo data > "$out.part" && mv "$out.part" "$out"; echo "{\"f\": $seed}" ;;
  5*) echo "$all" > fake-args
      if [ -f "$checkpoint" ]; then
        step=$(cat "$checkpoint")
        echo "continuing the checkpoint of step $step" >&2
        echo "{\"fraction\": 0.6, \"steps\": 5000, \"resumed_from_step\": $step}" > "$progress.tmp"
        mv "$progress.tmp" "$progress"
        sleep 1.5
        echo data > "$out.part" && mv "$out.part" "$out"; rm -f "$checkpoint"
        echo "{\"f\": $seed, \"resumed_from_step\": $step}"
        exit 0
      fi
      trap 'echo 4096 > "$checkpoint.tmp" && mv "$checkpoint.tmp" "$checkpoint"; echo "interrupted; the state is in $checkpoint" >&2; exit 75' USR1 TERM
      echo "step 10: checkpointing run" >&2
      for i in $(seq 600); do sleep 0.1; done ;;
esac
)";

const auto* g_cluster = ::testing::AddGlobalTestEnvironment(new testing::SlurmTestCluster);
using testing::wait_for;

// Everything the executor tells the service, in order.
struct Recorder final : ExecutionListener {
  std::mutex m;
  std::vector<std::string> events;  // "start 3", "success 3", ...
  std::map<std::int64_t, nlohmann::json> summaries;
  std::map<std::int64_t, std::string> errors, result_paths;
  std::map<std::int64_t, int> progress_reports;
  std::map<std::int64_t, Progress> last_progress;
  std::map<std::int64_t, long long> resumed_from_step;  // from a progress with it set
  std::set<std::int64_t> refuse;    // on_start answers false for these

  bool on_start(const JobSpec& job) override {
    std::lock_guard l(m);
    events.push_back("start " + std::to_string(job.id));
    result_paths[job.id] = job.result_path;
    return !refuse.count(job.id);
  }
  void on_progress(std::int64_t id, const Progress& p) override {
    std::lock_guard l(m);
    if (p.fraction == 0.5 && p.stress == 2.5e6) ++progress_reports[id];
    last_progress[id] = p;
    if (p.resumed_from_step >= 0) resumed_from_step[id] = p.resumed_from_step;
  }
  void on_success(std::int64_t id, const nlohmann::json& summary) override {
    std::lock_guard l(m);
    events.push_back("success " + std::to_string(id));
    summaries[id] = summary;
  }
  void on_failure(std::int64_t id, const std::string& error) override {
    std::lock_guard l(m);
    events.push_back("failure " + std::to_string(id));
    errors[id] = error;
  }
  void on_cancelled(std::int64_t id) override {
    std::lock_guard l(m);
    events.push_back("cancelled " + std::to_string(id));
  }
  void on_interrupted(std::int64_t id) override {
    std::lock_guard l(m);
    events.push_back("interrupted " + std::to_string(id));
  }
  int count(const std::string& event) {
    std::lock_guard l(m);
    return static_cast<int>(std::count(events.begin(), events.end(), event));
  }
  bool ended(std::int64_t id) {
    const auto s = std::to_string(id);
    return count("success " + s) + count("failure " + s) + count("cancelled " + s) > 0;
  }
};

class SlurmExecutorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    PORODEM_REQUIRE_SLURM();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(PORODEM_TEST_OUTPUT) / "slurm-executor" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fake_ = dir_ / "fake-porodem";
    std::ofstream(fake_) << kFakePorodem;
    fs::permissions(fake_, fs::perms::owner_all);
    settings_.results_dir = dir_ / "results";
    settings_.porodem_binary = fake_.string();
    settings_.poll_interval_s = 0.2;
  }

  JobSpec spec(std::int64_t id, std::int64_t seed) {
    JobSpec s;
    s.id = id;
    s.params.seed = seed;
    s.result_path = (dir_ / ("service-" + std::to_string(id) + ".h5")).string();
    return s;
  }

  // The Slurm state of one task as the controller reports it.
  static std::string slurm_state(const std::string& slurm_id) {
    const auto r = run_process({"squeue", "-h", "-r", "-t", "all", "-j", slurm_id, "-o", "%T"}, 30);
    return r.out.substr(0, r.out.find('\n'));
  }

  // A file of a job's folder ("" when absent).
  std::string job_file(const SlurmExecutor& ex, std::int64_t id, const std::string& name) const {
    std::ifstream in(ex.cluster().job_dir(id) / name);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  // Slurm holds a requeued job back for two minutes (Reason BeginTime); the tests let it
  // start again sooner, as it would after that hold. Not at once: slurmd refuses to launch a
  // job in the same second as it killed it ("already killed, do not launch batch job": the
  // revoked credential is compared by the second).
  static void end_requeue_hold(const std::string& slurm_id) {
    ASSERT_TRUE(wait_for([&] { return slurm_state(slurm_id) == "PENDING"; }, 20s)) << slurm_state(slurm_id);
    std::this_thread::sleep_for(2s);
    const auto r = run_process({"scontrol", "update", "JobId=" + slurm_id, "StartTime=now"}, 30);
    ASSERT_EQ(r.exit_status, 0) << r.err;
  }

  static std::string show_job(const std::string& slurm_id) {
    return run_process({"scontrol", "show", "job", slurm_id}, 30).out;
  }

  fs::path dir_, fake_;
  SlurmSettings settings_;
};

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
  ex.submit(spec(1, 4000));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return rec.ended(1); }, 30s));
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
  ex.submit(spec(1, 3000));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return rec.count("start 1") == 1; }, 30s));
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
  ex.submit(spec(1, 3000));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return rec.count("start 1") == 1; }, 30s));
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
  ex.submit(spec(1, 3000));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return rec.count("start 1") == 1; }, 30s));
  ASSERT_EQ(run_process({"scancel", ex.slurm_id(1)}, 30).exit_status, 0);
  ASSERT_TRUE(wait_for([&] { return rec.ended(1); }, 30s));
  ASSERT_EQ(rec.count("failure 1"), 1);
  EXPECT_NE(rec.errors[1].find("CANCELLED"), std::string::npos) << rec.errors[1];
  EXPECT_NE(rec.errors[1].find("not through the service"), std::string::npos) << rec.errors[1];
}

// What Slurm does `slurm-signal-grace` seconds before a task's time limit
// (sbatch --signal=B:USR1@grace): USR1 to the batch shell only, as `scancel --signal=USR1
// --batch` sends it. The task has porodem checkpoint, requeues itself, and its next run
// continues; the service sees the job queued, then running again, then succeeded once.
TEST_F(SlurmExecutorTest, TaskWarnedOfItsTimeLimitCheckpointsRequeuesItselfAndResumes) {
  SlurmExecutor ex(settings_);
  Recorder rec;
  JobSpec job = spec(1, 5000);
  job.checkpoint_interval_s = 42;
  ex.submit(job);
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return job_file(ex, 1, "task.log").find("checkpointing run") != std::string::npos; }, 30s));
  const std::string task = ex.slurm_id(1);
  EXPECT_NE(job_file(ex, 1, "fake-args").find("--checkpoint result.h5.checkpoint --checkpoint-interval 42"),
            std::string::npos) << job_file(ex, 1, "fake-args");
  ASSERT_EQ(run_process({"scancel", "--signal=USR1", "--batch", task}, 30).exit_status, 0);

  ASSERT_TRUE(wait_for([&] { return rec.count("interrupted 1") == 1; }, 20s)) << ::testing::PrintToString(rec.events);
  EXPECT_EQ(job_file(ex, 1, "result.h5.checkpoint"), "4096\n") << "the state, kept for the next run";
  EXPECT_FALSE(fs::exists(ex.cluster().job_dir(1) / "exit")) << "nothing says the task ended: " << job_file(ex, 1, "exit");
  EXPECT_NE(job_file(ex, 1, "task.log").find("requeueing Slurm job"), std::string::npos) << job_file(ex, 1, "task.log");
  end_requeue_hold(task);

  ASSERT_TRUE(wait_for([&] { return rec.ended(1); }, 30s)) << ::testing::PrintToString(rec.events);
  {
    std::lock_guard l(rec.m);
    ASSERT_EQ(rec.events, (std::vector<std::string>{"start 1", "interrupted 1", "start 1", "success 1"}))
        << rec.errors[1];
    EXPECT_EQ(rec.summaries[1].value("resumed_from_step", -1), 4096);
    EXPECT_EQ(rec.resumed_from_step[1], 4096) << "the resume, reported to the service";
  }
  EXPECT_TRUE(fs::exists(ex.cluster().result_path(1)));
  EXPECT_FALSE(fs::exists(ex.cluster().job_dir(1) / "result.h5.checkpoint"));
  EXPECT_EQ(slurm_state(task), "COMPLETED");
  EXPECT_NE(show_job(task).find("Restarts=1"), std::string::npos) << show_job(task);
  EXPECT_EQ(ex.slurm_id(1), "") << "done: no longer followed";
}

// A cluster that will not requeue the task (here: the user's --no-requeue): the job fails,
// saying what happened, with Slurm's own words in the log tail.
TEST_F(SlurmExecutorTest, RefusedRequeueFailsTheJobSayingSo) {
  settings_.extra_sbatch_args = {"--no-requeue"};
  SlurmExecutor ex(settings_);
  Recorder rec;
  ex.submit(spec(1, 5000));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return job_file(ex, 1, "task.log").find("checkpointing run") != std::string::npos; }, 30s));
  ASSERT_EQ(run_process({"scancel", "--signal=USR1", "--batch", ex.slurm_id(1)}, 30).exit_status, 0);
  ASSERT_TRUE(wait_for([&] { return rec.ended(1); }, 30s));
  ASSERT_EQ(rec.count("failure 1"), 1) << ::testing::PrintToString(rec.events);
  EXPECT_EQ(rec.count("interrupted 1"), 0);
  const std::string& error = rec.errors[1];
  EXPECT_NE(error.find("interrupted and wrote its checkpoint, but the task was not requeued"), std::string::npos) << error;
  EXPECT_NE(error.find("the requeue was refused"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(ex.cluster().job_dir(1) / "result.h5.checkpoint")) << "the job is over";
}

// Preemption: a job of the higher-priority partition takes the node; Slurm sends TERM to
// every process of the task and, as it was submitted with --requeue, requeues it itself.
TEST_F(SlurmExecutorTest, PreemptedTaskIsRequeuedBySlurmAndResumes) {
  SlurmExecutor ex(settings_);
  Recorder rec;
  ex.submit(spec(1, 5000));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return job_file(ex, 1, "task.log").find("checkpointing run") != std::string::npos; }, 30s));
  const std::string task = ex.slurm_id(1);
  const auto urgent = run_process({"sbatch", "--parsable", "--partition=urgent", "--cpus-per-task=4",
                                   "--output=/dev/null", "--wrap=sleep 1"}, 30);
  ASSERT_EQ(urgent.exit_status, 0) << urgent.err;

  ASSERT_TRUE(wait_for([&] { return rec.count("interrupted 1") == 1; }, 20s)) << ::testing::PrintToString(rec.events);
  EXPECT_EQ(job_file(ex, 1, "result.h5.checkpoint"), "4096\n");
  EXPECT_FALSE(fs::exists(ex.cluster().job_dir(1) / "exit")) << job_file(ex, 1, "exit");
  EXPECT_EQ(job_file(ex, 1, "task.log").find("requeueing"), std::string::npos) << "Slurm requeued it, not the task";
  ASSERT_TRUE(wait_for([&] { return slurm_state(trim(urgent.out)) == "COMPLETED"; }, 20s));
  end_requeue_hold(task);

  ASSERT_TRUE(wait_for([&] { return rec.ended(1); }, 30s)) << ::testing::PrintToString(rec.events);
  std::lock_guard l(rec.m);
  ASSERT_EQ(rec.events, (std::vector<std::string>{"start 1", "interrupted 1", "start 1", "success 1"}))
      << rec.errors[1];
  EXPECT_EQ(rec.summaries[1].value("resumed_from_step", -1), 4096);
  EXPECT_TRUE(fs::exists(ex.cluster().result_path(1)));
}

// TERM to the whole task is also what scancel sends: the checkpoint porodem writes then must
// not bring the task back. It stays cancelled, and its checkpoint goes.
TEST_F(SlurmExecutorTest, ScancelIsNotUndoneByTheCheckpoint) {
  SlurmExecutor ex(settings_);
  Recorder rec;
  ex.submit(spec(1, 5000));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return job_file(ex, 1, "task.log").find("checkpointing run") != std::string::npos; }, 30s));
  const std::string task = ex.slurm_id(1);
  ASSERT_EQ(run_process({"scancel", task}, 30).exit_status, 0);
  ASSERT_TRUE(wait_for([&] { return rec.ended(1); }, 30s));
  EXPECT_EQ(rec.count("failure 1"), 1) << ::testing::PrintToString(rec.events);
  EXPECT_EQ(rec.count("interrupted 1"), 0);
  EXPECT_NE(rec.errors[1].find("CANCELLED"), std::string::npos) << rec.errors[1];
  EXPECT_NE(job_file(ex, 1, "task.log").find("interrupted; the state is in"), std::string::npos)
      << "porodem did checkpoint: " << job_file(ex, 1, "task.log");
  std::this_thread::sleep_for(2s);
  EXPECT_EQ(slurm_state(task), "CANCELLED");
  EXPECT_EQ(show_job(task).find("Restarts=1"), std::string::npos) << show_job(task);
  EXPECT_FALSE(fs::exists(ex.cluster().job_dir(1) / "result.h5.checkpoint")) << "nothing left to resume";
}

TEST_F(SlurmExecutorTest, FailingRunShowsExitStatusAndLogTail) {
  SlurmExecutor ex(settings_);
  Recorder rec;
  ex.submit(spec(7, 2000));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return rec.ended(7); }, 30s));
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
  ex.submit(spec(1, 1001));
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return rec.ended(1); }, 30s));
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

// Without a cluster: stand-in Slurm commands first in PATH, for what a real controller only
// shows after MinJobAge (the job forgotten by squeue) and only with slurmdbd.
class SlurmHistoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(PORODEM_TEST_OUTPUT) / "slurm-history" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "bin");
    saved_path_ = std::getenv("PATH") ? std::getenv("PATH") : "";
    setenv("PATH", ((dir_ / "bin").string() + ":" + saved_path_).c_str(), 1);
    // squeue no longer knows any of these jobs.
    command("squeue", "echo 'slurm_load_jobs error: Invalid job id specified' >&2; exit 1");
    settings_.results_dir = dir_ / "results";
    settings_.porodem_binary = "/bin/true";
  }
  void TearDown() override { setenv("PATH", saved_path_.c_str(), 1); }

  void command(const std::string& name, const std::string& body) {
    std::ofstream(dir_ / "bin" / name) << "#!/bin/bash\n" << body << "\n";
    fs::permissions(dir_ / "bin" / name, fs::perms::owner_all);
  }
  // A job folder as a task leaves it when it is killed outright: started, a log, no exit.
  void killed_task(SlurmCluster& cluster, std::int64_t id, const std::string& raw) {
    fs::create_directories(cluster.job_dir(id));
    std::ofstream(cluster.job_dir(id) / "started") << "12_" << id << " " << raw << " node7 4242\n";
    std::ofstream(cluster.job_dir(id) / "task.log") << "step 99: still going\n";
  }

  fs::path dir_;
  std::string saved_path_;
  SlurmSettings settings_;
};

TEST_F(SlurmHistoryTest, ForgottenJobsComeFromAccountingWithSlurmdbd) {
  command("sacct", R"(echo "$@" > "$(dirname "$0")/sacct.args"
echo '12_0|OUT_OF_MEMORY|0:125|None'
echo '12_1|CANCELLED by 0|0:15|None')");
  SlurmCluster cluster(settings_);
  killed_task(cluster, 1, "20");
  killed_task(cluster, 2, "21");
  const auto states = cluster.observe({{1, "12_0"}, {2, "12_1"}});
  EXPECT_EQ(states.at(1).phase, SlurmTaskState::Phase::failed);
  EXPECT_NE(states.at(1).error.find("OUT_OF_MEMORY"), std::string::npos) << states.at(1).error;
  EXPECT_NE(states.at(1).error.find("ran out of memory"), std::string::npos) << states.at(1).error;
  EXPECT_NE(states.at(1).error.find("step 99"), std::string::npos) << states.at(1).error;
  EXPECT_EQ(states.at(2).phase, SlurmTaskState::Phase::cancelled);
  std::ifstream args(dir_ / "bin" / "sacct.args");
  std::string line;
  std::getline(args, line);
  EXPECT_NE(line.find("--jobs=12_0,12_1"), std::string::npos) << line;
}

TEST_F(SlurmHistoryTest, ForgottenJobsComeFromTheCompletionLogWithoutSlurmdbd) {
  command("sacct", R"(if [[ " $* " != *" --completion "* ]]; then
  echo 'sacct: error: Slurm accounting storage is disabled' >&2; exit 1
fi
echo "$@" > "$(dirname "$0")/sacct.args"
echo 'sacct: error: Unknown type ArrayJobId: 12' >&2
echo '20|TIMEOUT|0:15')");
  SlurmCluster cluster(settings_);
  killed_task(cluster, 1, "20");
  const auto states = cluster.observe({{1, "12_0"}});
  ASSERT_EQ(states.at(1).phase, SlurmTaskState::Phase::failed);
  const std::string& error = states.at(1).error;
  EXPECT_NE(error.find("Slurm task 12_0 ended TIMEOUT"), std::string::npos) << error;
  EXPECT_NE(error.find("time limit"), std::string::npos) << error;
  EXPECT_NE(error.find("SIGTERM"), std::string::npos) << error;
  std::ifstream args(dir_ / "bin" / "sacct.args");
  std::string line;
  std::getline(args, line);
  EXPECT_NE(line.find("--jobs=20"), std::string::npos) << "the raw id from the started file: " << line;
}

TEST_F(SlurmHistoryTest, NoRecordAnywhereIsUnknownSoTheExecutorDecides) {
  command("sacct", "echo 'sacct: error: Slurm accounting storage is disabled' >&2; exit 1");
  SlurmCluster cluster(settings_);
  fs::create_directories(cluster.job_dir(1));  // submitted, never started
  EXPECT_EQ(cluster.observe({{1, "12_0"}}).at(1).phase, SlurmTaskState::Phase::unknown);
}

TEST_F(SlurmHistoryTest, SubmittedToBeWarnedBeforeTheTimeLimitAndRequeued) {
  command("sbatch", R"(echo "$@" >> "$(dirname "$0")/sbatch.args"; echo 77)");
  settings_.signal_grace_s = 90;
  SlurmCluster warned(settings_);
  warned.submit({SlurmJob{1, JobKind::tension, {{"seed", 1}}, 42}}, "t");
  settings_.signal_grace_s = 0;
  SlurmCluster unwarned(settings_);
  unwarned.submit({SlurmJob{2, JobKind::tension, {{"seed", 2}}, 60}}, "t");

  std::ifstream args(dir_ / "bin" / "sbatch.args");
  std::string first, second;
  std::getline(args, first);
  std::getline(args, second);
  EXPECT_NE(first.find(" --requeue "), std::string::npos) << first;
  EXPECT_NE(first.find(" --signal=B:USR1@90 "), std::string::npos) << first;
  EXPECT_NE(second.find(" --requeue "), std::string::npos) << "0 turns the warning off, not the requeue: " << second;
  EXPECT_EQ(second.find("--signal"), std::string::npos) << second;
  std::ifstream interval(warned.job_dir(1) / "checkpoint_interval_s");
  std::string seconds;
  interval >> seconds;
  EXPECT_EQ(seconds, "42");
}

TEST_F(SlurmHistoryTest, UnreachableControllerIsRetriedARefusalIsNot) {
  // The first sbatch finds no controller (a restart, a fail-over); the second gets through.
  command("sbatch", R"(n=$(cat "$(dirname "$0")/calls" 2>/dev/null || echo 0); echo $((n + 1)) > "$(dirname "$0")/calls"
if [ "$n" = 0 ]; then
  echo 'sbatch: error: Batch job submission failed: Unable to contact slurm controller (connect failure)' >&2; exit 1
fi
echo 77)");
  command("squeue", "echo '77_0|PENDING|Priority|78|0|'");
  SlurmExecutor ex(settings_);
  Recorder rec;
  JobSpec job;
  job.id = 1;
  ex.submit(job);
  ex.start(rec);
  ASSERT_TRUE(wait_for([&] { return ex.slurm_id(1) == "77_0"; }, 10s)) << ::testing::PrintToString(rec.events);
  {
    std::lock_guard l(rec.m);
    EXPECT_TRUE(rec.events.empty()) << "no failure, and pending is not started";
  }
  std::ifstream calls(dir_ / "bin" / "calls");
  int n = 0;
  calls >> n;
  EXPECT_EQ(n, 2);
  ex.stop();

  // sbatch's refusal (a wrong account, say) fails the job at once.
  command("sbatch", "echo 'sbatch: error: Batch job submission failed: Invalid account or account/partition combination specified' >&2; exit 1");
  SlurmExecutor refused(settings_);
  Recorder rec2;
  job.id = 2;
  refused.submit(job);
  refused.start(rec2);
  ASSERT_TRUE(wait_for([&] { return rec2.ended(2); }, 5s));
  EXPECT_NE(rec2.errors[2].find("Invalid account"), std::string::npos) << rec2.errors[2];
}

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
