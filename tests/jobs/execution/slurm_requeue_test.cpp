// A Slurm task interrupted before it ends (warned of its time limit, preempted, scancelled)
// on the one-node cluster with the stand-in porodem's checkpointing run (seeds 5000-5999): it
// checkpoints and is requeued and resumes, or, where that is refused or a user cancelled it,
// it ends saying so.
#include <gtest/gtest.h>

#include <filesystem>

#include "jobs/slurm_executor_fixture.hpp"
#include "jobs/text_utilities.hpp"

namespace porodem {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::Recorder;
using testing::SlurmExecutorTest;
using testing::wait_for;

// What Slurm does `slurm-signal-grace` seconds before a task's time limit
// (sbatch --signal=B:USR1@grace): USR1 to the batch shell only, as `scancel --signal=USR1
// --batch` sends it. The task has porodem checkpoint, requeues itself, and its next run
// continues; the service sees the job queued, then running again, then succeeded once.
TEST_F(SlurmExecutorTest, TaskWarnedOfItsTimeLimitCheckpointsRequeuesItselfAndResumes) {
  SlurmExecutor ex(settings_);
  Recorder rec;
  JobSpec job = spec(1, 5000);
  job.checkpoint_interval_s = 42;
  ASSERT_NO_FATAL_FAILURE(start_checkpointing_run(ex, rec, job));
  const std::string task = ex.slurm_id(1);
  EXPECT_NE(job_file(ex, 1, "fake-args").find("--checkpoint result.h5.checkpoint --checkpoint-interval 42"),
            std::string::npos) << job_file(ex, 1, "fake-args");
  ASSERT_EQ(run_process({"scancel", "--signal=USR1", "--batch", task}, 30).exit_status, 0);

  ASSERT_NO_FATAL_FAILURE(expect_interrupted_with_checkpoint(ex, rec));
  EXPECT_NE(job_file(ex, 1, "task.log").find("requeueing Slurm job"), std::string::npos) << job_file(ex, 1, "task.log");
  end_requeue_hold(task);

  ASSERT_NO_FATAL_FAILURE(expect_resumed_to_success(ex, rec));
  {
    std::lock_guard l(rec.m);
    EXPECT_EQ(rec.resumed_from_step[1], 4096) << "the resume, reported to the service";
  }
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
  ASSERT_NO_FATAL_FAILURE(start_checkpointing_run(ex, rec, spec(1, 5000)));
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
  ASSERT_NO_FATAL_FAILURE(start_checkpointing_run(ex, rec, spec(1, 5000)));
  const std::string task = ex.slurm_id(1);
  const auto urgent = run_process({"sbatch", "--parsable", "--partition=urgent", "--cpus-per-task=4",
                                   "--output=/dev/null", "--wrap=sleep 1"}, 30);
  ASSERT_EQ(urgent.exit_status, 0) << urgent.err;

  ASSERT_NO_FATAL_FAILURE(expect_interrupted_with_checkpoint(ex, rec));
  EXPECT_EQ(job_file(ex, 1, "task.log").find("requeueing"), std::string::npos) << "Slurm requeued it, not the task";
  ASSERT_TRUE(wait_for([&] { return slurm_state(trim(urgent.out)) == "COMPLETED"; }, 20s));
  end_requeue_hold(task);

  ASSERT_NO_FATAL_FAILURE(expect_resumed_to_success(ex, rec));
}

// TERM to the whole task is also what scancel sends: the checkpoint porodem writes then must
// not bring the task back. It stays cancelled, and its checkpoint goes.
TEST_F(SlurmExecutorTest, ScancelIsNotUndoneByTheCheckpoint) {
  SlurmExecutor ex(settings_);
  Recorder rec;
  ASSERT_NO_FATAL_FAILURE(start_checkpointing_run(ex, rec, spec(1, 5000)));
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

}  // namespace
}  // namespace porodem
