// The fixture of the Slurm executor's tests against the one-node cluster
// (tests/jobs/slurm_cluster.sh): a stand-in for the porodem binary whose behaviour the job's
// seed picks, so that each case (quick success, failure with a log, a long run to cancel or
// kill) takes seconds:
//   seeds 1000-1999: progress, then success after (seed - 1000) / 10 s, summary {"f": seed}
//   seeds 2000-2999: three lines on stderr, exit status 3
//   seeds 3000-3999: runs for a minute (to be cancelled or killed)
//   seeds 4000-4999: no progress file, but porodem run's progress line on stderr; success after 2 s
//   seeds 5000-5999: a checkpointing run, as `porodem run --checkpoint FILE` behaves: on USR1 or
//                   TERM it writes FILE ("4096", the step) and exits 75; started again with FILE
//                   there, it continues (progress and summary say "resumed_from_step": 4096),
//                   succeeds after 1.5 s and deletes FILE. Its arguments go to fake-args.
// Recorder keeps everything the executor tells the service; SlurmExecutorTest skips (or fails
// under CI=true) where the cluster does not run (jobs/slurm_test_cluster.hpp).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "jobs/execution/process.hpp"
#include "jobs/execution/slurm_executor.hpp"
#include "jobs/slurm_test_cluster.hpp"
#include "jobs/temp_dir.hpp"

namespace porodem::testing {

inline constexpr const char* kFakePorodem = R"(#!/bin/bash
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
    dir_ = std::filesystem::path(PORODEM_TEST_OUTPUT) / "slurm-executor" / info->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    fake_ = dir_ / "fake-porodem";
    std::ofstream(fake_) << kFakePorodem;
    std::filesystem::permissions(fake_, std::filesystem::perms::owner_all);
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
    return file_contents(ex.cluster().job_dir(id) / name);
  }

  // Slurm holds a requeued job back for two minutes (Reason BeginTime); the tests let it
  // start again sooner, as it would after that hold. Not at once: slurmd refuses to launch a
  // job in the same second as it killed it ("already killed, do not launch batch job": the
  // revoked credential is compared by the second).
  static void end_requeue_hold(const std::string& slurm_id) {
    using namespace std::chrono_literals;
    ASSERT_TRUE(wait_for([&] { return slurm_state(slurm_id) == "PENDING"; }, 20s)) << slurm_state(slurm_id);
    std::this_thread::sleep_for(2s);
    const auto r = run_process({"scontrol", "update", "JobId=" + slurm_id, "StartTime=now"}, 30);
    ASSERT_EQ(r.exit_status, 0) << r.err;
  }

  static std::string show_job(const std::string& slurm_id) {
    return run_process({"scontrol", "show", "job", slurm_id}, 30).out;
  }

  // Submits `job` alone and starts `ex`; returns once the service has heard the job start, or
  // end (30 s at most).
  void start_alone(SlurmExecutor& ex, Recorder& rec, const JobSpec& job) const {
    using namespace std::chrono_literals;
    ex.submit(job);
    ex.start(rec);
    ASSERT_TRUE(wait_for([&] { return rec.count("start " + std::to_string(job.id)) == 1; }, 30s));
  }
  void run_alone_to_end(SlurmExecutor& ex, Recorder& rec, const JobSpec& job) const {
    using namespace std::chrono_literals;
    ex.submit(job);
    ex.start(rec);
    ASSERT_TRUE(wait_for([&] { return rec.ended(job.id); }, 30s));
  }

  // Submits `job`, the stand-in's checkpointing run (seeds 5000-5999), and waits until it runs.
  void start_checkpointing_run(SlurmExecutor& ex, Recorder& rec, const JobSpec& job) const {
    using namespace std::chrono_literals;
    ex.submit(job);
    ex.start(rec);
    ASSERT_TRUE(wait_for([&] { return job_file(ex, job.id, "task.log").find("checkpointing run") != std::string::npos; },
                         30s));
  }

  // Job 1 of the checkpointing run, interrupted on the cluster: the service has
  // heard so once, its checkpoint holds step 4096 and nothing says the task ended.
  void expect_interrupted_with_checkpoint(const SlurmExecutor& ex, Recorder& rec) const {
    using namespace std::chrono_literals;
    ASSERT_TRUE(wait_for([&] { return rec.count("interrupted 1") == 1; }, 20s)) << ::testing::PrintToString(rec.events);
    EXPECT_EQ(job_file(ex, 1, "result.h5.checkpoint"), "4096\n") << "the state, kept for the next run";
    EXPECT_FALSE(std::filesystem::exists(ex.cluster().job_dir(1) / "exit"))
        << "nothing says the task ended: " << job_file(ex, 1, "exit");
  }

  // Then, requeued: its next run continued the checkpoint and succeeded, the one result.
  void expect_resumed_to_success(const SlurmExecutor& ex, Recorder& rec) const {
    using namespace std::chrono_literals;
    ASSERT_TRUE(wait_for([&] { return rec.ended(1); }, 30s)) << ::testing::PrintToString(rec.events);
    {
      std::lock_guard l(rec.m);
      ASSERT_EQ(rec.events, (std::vector<std::string>{"start 1", "interrupted 1", "start 1", "success 1"}))
          << rec.errors[1];
      EXPECT_EQ(rec.summaries[1].value("resumed_from_step", -1), 4096);
    }
    EXPECT_TRUE(std::filesystem::exists(ex.cluster().result_path(1)));
  }

  std::filesystem::path dir_, fake_;
  SlurmSettings settings_;
};

}  // namespace porodem::testing
