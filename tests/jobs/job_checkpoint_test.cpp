// Checkpoints through the job service with the real solver (jobs/execution/solver_runner.cpp): a
// stopped service's running job resumes from its checkpoint on the next start (recorded as
// resumed_from_step and resumes); a cancelled job leaves no checkpoint; a finished job that
// kept its final state continues to a larger strain as one longer run; continuations that
// cannot be are refused naming why.
#include <filesystem>

#include <gtest/gtest.h>

#include "jobs/execution/checkpoint_file.hpp"
#include "jobs/job_input.hpp"
#include "jobs/results/result_file.hpp"
#include "jobs/service_fixture.hpp"
#include "jobs/execution/solver_runner.hpp"
#include "simulation.hpp"

namespace porodem {
namespace {

using testing::job_has_status;
using testing::wait_until;
namespace fs = std::filesystem;

// About 3 s of dry run: long enough to be stopped part-way.
const nlohmann::json kSlow = {{"width_mm", 20}, {"height_mm", 20}, {"strain_rate_per_s", 0.1}};

std::unique_ptr<JobService> real_service(const std::string& dir, double checkpoint_interval_s = 0.2) {
  ServiceOptions options;
  options.checkpoint_interval_s = checkpoint_interval_s;
  return testing::make_service(dir, 1, solver_runner(), options);
}

Summary direct_run(const nlohmann::json& fields) {
  NullResultSink sink;
  return run_tension_test(parse_parameters(fields), nullptr, sink, RunControl{});
}

TEST(JobCheckpoints, AStoppedServicesRunningJobResumesFromItsCheckpoint) {
  const auto dir = testing::fresh_dir("jobck");
  std::int64_t id = 0;
  {
    auto service = real_service(dir);
    service->start();
    id = service->submit(JobKind::tension, kSlow, false).id;
    ASSERT_TRUE(wait_until([&] {
      const auto j = service->job(id);
      return j && j->status == JobStatus::running && j->progress.fraction > 0.3;
    }, 60));
    service->stop();  // interrupts the run, which writes its state first
  }
  ASSERT_TRUE(fs::exists(checkpoint_path_of(fs::path(dir) / "results" / (std::to_string(id) + ".h5"))));
  auto service = real_service(dir);
  service->start();
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::succeeded); }, 60))
      << service->job(id)->error;
  const JobRecord job = service->job(id).value();
  EXPECT_EQ(job.attempts, 2);
  EXPECT_EQ(job.resumes, 1);
  ASSERT_TRUE(job.resumed_from_step);
  EXPECT_GT(*job.resumed_from_step, 0);
  EXPECT_FALSE(fs::exists(checkpoint_path_of(job.result_path)));
  const Summary whole = direct_run(kSlow);
  EXPECT_EQ(job.summary["steps"], whole.steps);
  EXPECT_EQ(job.summary["tensile_strength_mpa"], summary_to_json(whole)["tensile_strength_mpa"]);
  EXPECT_TRUE(ResultFile::open(job.result_path).complete());
}

TEST(JobCheckpoints, ACancelledJobLeavesNoCheckpoint) {
  const auto dir = testing::fresh_dir("jobck");
  auto service = real_service(dir, 0.05);
  service->start();
  const auto id = service->submit(JobKind::tension, kSlow, false).id;
  const auto checkpoint = checkpoint_path_of(service->result_path(id));
  ASSERT_TRUE(wait_until([&] { return fs::exists(checkpoint); }, 60));
  EXPECT_EQ(service->cancel_job(id), CancelOutcome::cancelled);
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::cancelled); }, 20));
  ASSERT_TRUE(wait_until([&] { return !fs::exists(checkpoint); }, 5));
}

TEST(JobCheckpoints, AFinishedJobContinuesToALargerStrainAsOneLongerRun) {
  const auto dir = testing::fresh_dir("jobck");
  auto service = real_service(dir);
  service->start();
  nlohmann::json shorter = {{"width_mm", 20}, {"height_mm", 20}, {"strain_rate_per_s", 1.0},
                            {"max_strain_percent", 0.012}, {"stop_stress_fraction", 0}};
  SubmitOptions keep;
  keep.keep_final_state = true;
  const auto first = service->submit(JobKind::tension, shorter, keep).id;
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, first, JobStatus::succeeded); }, 60));
  // Not back to where it ended, and not without a new end.
  ContinueRequest nothing;
  EXPECT_THROW(service->continue_job(first, nothing), InputError);
  ContinueRequest back;
  back.max_strain_percent = 0.01;
  try {
    service->continue_job(first, back);
    FAIL() << "a continuation to a smaller strain was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "max_strain_percent");
  }
  ContinueRequest further;
  further.max_strain_percent = 0.02;
  const JobRecord next = service->continue_job(first, further);
  EXPECT_EQ(next.continues_job, first);
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, next.id, JobStatus::succeeded); }, 60))
      << service->job(next.id)->error;
  // The same end computed in one run, as its own job: the same result file contents.
  nlohmann::json longer = shorter;
  longer["max_strain_percent"] = 0.02;
  const auto whole = service->submit(JobKind::tension, longer, true).id;
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, whole, JobStatus::succeeded); }, 60));
  const ResultFile continued = ResultFile::open(service->job(next.id)->result_path);
  const ResultFile at_once = ResultFile::open(service->job(whole)->result_path);
  EXPECT_EQ(continued.curve(), at_once.curve());
  EXPECT_EQ(continued.breaks(), at_once.breaks());
  EXPECT_EQ(continued.snapshot_list(), at_once.snapshot_list());
  EXPECT_EQ(service->job(next.id)->summary["steps"], service->job(whole)->summary["steps"]);
  EXPECT_FALSE(service->job(next.id)->resumed_from_step) << "a continuation counted as a resume";
  EXPECT_EQ(service->job(next.id)->resumes, 0);
  // A job that kept nothing cannot be continued.
  const auto plain = service->submit(JobKind::tension, shorter, true).id;
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, plain, JobStatus::succeeded); }, 60));
  try {
    service->continue_job(plain, further);
    FAIL() << "a job without a final state was continued";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), "not_continuable");
    EXPECT_NE(std::string(e.what()).find("keep_final_state"), std::string::npos) << e.what();
  }
  // Purge takes the final state with the result.
  EXPECT_EQ(service->purge_job(first).outcome, PurgeOutcome::purged);
  EXPECT_FALSE(fs::exists(final_state_path_of(service->result_path(first))));
}

}  // namespace
}  // namespace porodem
