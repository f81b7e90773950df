// SlurmCluster and the executor without a cluster: stand-in Slurm commands first in PATH, for
// what a real controller only shows after MinJobAge (the job forgotten by squeue) and only
// with slurmdbd, for what sbatch is given, and for an unreachable controller.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "jobs/execution/slurm_executor.hpp"
#include "jobs/slurm_executor_fixture.hpp"

namespace porodem {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::Recorder;
using testing::wait_for;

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

}  // namespace
}  // namespace porodem
