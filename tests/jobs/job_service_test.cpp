// The job service with the fake solver: jobs run on the worker pool into HDF5 files,
// cancellation stops a run within a second, identical inputs reuse a result, a stopped
// service re-runs its interrupted jobs, limits refuse, events follow a job.
#include "jobs/job_service.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>

#include <unistd.h>

#include <gtest/gtest.h>

#include "jobs/results/hdf5_result_writer.hpp"
#include "jobs/results/result_file.hpp"
#include "jobs/store/sqlite_database.hpp"
#include "jobs/service_fixture.hpp"
#include "jobs/study.hpp"
#include "jobs/job_input.hpp"

namespace porodem {
namespace {

using testing::job_has_status;
using testing::make_service;
using testing::wait_until;
namespace fs = std::filesystem;

const nlohmann::json kTiny = {{"width_mm", 8}, {"height_mm", 8}, {"strain_rate_per_s", 1.0}};

nlohmann::json tiny(nlohmann::json extra = nlohmann::json::object()) {
  nlohmann::json j = kTiny;
  j.update(extra);
  return j;
}

TEST(JobService, RunsJobsIntoCompleteResultFiles) {
  auto service = make_service(testing::fresh_dir("svc"));
  service->start();
  std::vector<std::int64_t> ids;
  for (double s : {0.0, 0.5, 1.0}) ids.push_back(service->submit(JobKind::tension, tiny({{"saturation", s}}), false).id);
  for (auto id : ids) ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::succeeded); }));
  for (auto id : ids) {
    const auto j = service->job(id).value();
    EXPECT_EQ(j.attempts, 1);
    EXPECT_DOUBLE_EQ(j.progress.fraction, 1.0);
    EXPECT_EQ(j.result_path, service->result_path(id));
    const auto file = ResultFile::open(j.result_path);
    EXPECT_TRUE(file.complete());
    EXPECT_NEAR(file.summary()["tensile_strength_mpa"].get<double>(),
                testing::fake_tensile_strength_mpa(j.params["saturation"].get<double>(), 1), 1e-9);
    EXPECT_NEAR(j.summary["tensile_strength_mpa"].get<double>(),
                testing::fake_tensile_strength_mpa(j.params["saturation"].get<double>(), 1), 1e-9);
    EXPECT_FALSE(fs::exists(j.result_path + ".part"));
  }
}

TEST(JobService, CancelStopsARunningJobWithinASecond) {
  auto service = make_service(testing::fresh_dir("svc"), 1, testing::fake_runner(4000, 5));
  service->start();
  const auto id = service->submit(JobKind::tension, tiny(), false).id;
  ASSERT_TRUE(wait_until([&] { return service->job(id)->progress.fraction > 0; }));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(service->cancel_job(id), CancelOutcome::cancelled);
  ASSERT_TRUE(wait_until([&] { return service->executor().running() == 0; }, 5));
  const double stopped_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(stopped_s, 1.0);
  EXPECT_EQ(service->job(id)->status, JobStatus::cancelled);
  EXPECT_FALSE(fs::exists(service->result_path(id)));
  EXPECT_FALSE(fs::exists(service->result_path(id) + ".part"));
  EXPECT_EQ(service->cancel_job(id), CancelOutcome::already_finished);
  EXPECT_EQ(service->cancel_job(9999), CancelOutcome::not_found);
}

TEST(JobService, CancelledQueuedJobNeverRuns) {
  auto service = make_service(testing::fresh_dir("svc"), 1, testing::fake_runner(100, 5));
  service->start();
  const auto first = service->submit(JobKind::tension, tiny(), false).id;
  const auto second = service->submit(JobKind::tension, tiny({{"seed", 2}}), false).id;
  EXPECT_EQ(service->cancel_job(second), CancelOutcome::cancelled);
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, first, JobStatus::succeeded); }));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto j = service->job(second).value();
  EXPECT_EQ(j.status, JobStatus::cancelled);
  EXPECT_EQ(j.attempts, 0);
}

TEST(JobService, IdenticalInputsReuseTheResultUnlessRecompute) {
  auto service = make_service(testing::fresh_dir("svc"));
  service->start();
  const auto first = service->submit(JobKind::tension, tiny({{"seed", 4}}), false).id;
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, first, JobStatus::succeeded); }));
  // Same inputs written differently (an explicit default) are the same inputs.
  const auto again = service->submit(JobKind::tension, tiny({{"seed", 4}, {"porosity", 0.05}}), false);
  EXPECT_EQ(again.status, JobStatus::succeeded);
  EXPECT_EQ(again.reused_from, first);
  EXPECT_EQ(again.result_path, service->job(first)->result_path);
  EXPECT_EQ(again.summary, service->job(first)->summary);
  const auto fresh = service->submit(JobKind::tension, tiny({{"seed", 4}}), true);
  EXPECT_EQ(fresh.status, JobStatus::queued);
  EXPECT_FALSE(fresh.reused_from);
  const auto other_seed = service->submit(JobKind::tension, tiny({{"seed", 5}}), false);
  EXPECT_EQ(other_seed.status, JobStatus::queued);
}

TEST(JobService, StoppedServiceRunsItsInterruptedJobsOnTheNextStart) {
  const auto dir = testing::fresh_dir("svc");
  std::int64_t running, queued;
  {
    auto service = make_service(dir, 1, testing::fake_runner(4000, 5));
    service->start();
    running = service->submit(JobKind::tension, tiny(), false).id;
    queued = service->submit(JobKind::tension, tiny({{"seed", 2}}), false).id;
    ASSERT_TRUE(wait_until([&] { return job_has_status(*service, running, JobStatus::running); }));
    service->stop();
    EXPECT_EQ(service->job(running)->status, JobStatus::queued);
    EXPECT_EQ(service->job(queued)->status, JobStatus::queued);
  }
  auto service = make_service(dir, 2);
  service->start();
  for (auto id : {running, queued})
    ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::succeeded); }));
  EXPECT_EQ(service->job(running)->attempts, 2);
  EXPECT_EQ(service->job(queued)->attempts, 1);
  EXPECT_EQ(service->store().count_jobs(JobFilter{}), 2);
}

TEST(JobService, FailedRunKeepsItsError) {
  auto service = make_service(testing::fresh_dir("svc"));
  service->start();
  const auto id = service->submit(JobKind::tension, tiny({{"damping", 0.99}}), false).id;
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::failed); }));
  EXPECT_EQ(service->job(id)->error, "fake solver: diverged");
  EXPECT_FALSE(fs::exists(service->result_path(id)));
}

TEST(JobService, RefusesBeyondTheQueueLimitAndBadInput) {
  ServiceOptions options;
  options.max_queue = 2;
  auto service = make_service(testing::fresh_dir("svc"), 1, testing::fake_runner(), options);
  // Not started: everything stays queued.
  service->submit(JobKind::tension, tiny({{"seed", 1}}), false);
  service->submit(JobKind::tension, tiny({{"seed", 2}}), false);
  try {
    service->submit(JobKind::tension, tiny({{"seed", 3}}), false);
    FAIL() << "accepted beyond the queue limit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), "queue_full");
  }
  auto code_of = [&](const nlohmann::json& fields) {
    try {
      service->submit(JobKind::tension, fields, true);
    } catch (const InputError& e) {
      return e.code() + ":" + e.field();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(code_of({{"bogus", 1}}), "unknown_field:bogus");
  EXPECT_EQ(code_of({{"saturation", "wet"}}), "wrong_type:saturation");
  EXPECT_EQ(code_of({{"saturation", true}}), "wrong_type:saturation");
  EXPECT_EQ(code_of({{"saturation", 1.5}}), "out_of_range:saturation");
  EXPECT_EQ(code_of({{"boundary", "open"}}), "out_of_range:boundary");
  EXPECT_EQ(code_of({{"d_min_mm", 1.7}, {"d_max_mm", 1.2}}), "invalid_value:d_min_mm");
  EXPECT_EQ(code_of({{"width_mm", 1000}, {"height_mm", 1000}, {"d_min_mm", 0.05}, {"d_max_mm", 0.05}}),
            "too_many_particles:width_mm");
  EXPECT_EQ(service->store().count_jobs(JobFilter{}), 2);
}

TEST(JobService, StudyRunsItsProductAndSummarisesOverSeeds) {
  auto service = make_service(testing::fresh_dir("svc"));
  service->start();
  const auto created = service->submit_study(
      JobKind::tension, kTiny, {{"saturation", {0.0, 0.5, 1.0}}, {"seed", {1, 2}}}, false);
  ASSERT_EQ(created.job_ids.size(), 6u);
  for (auto id : created.job_ids)
    ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::succeeded); }));
  const auto jobs = service->jobs(JobFilter{std::nullopt, created.study.id, 100, 0});
  const auto summary = study_summary(service->store().study(created.study.id).value(), jobs);
  EXPECT_EQ(summary["axes"], nlohmann::json({"seed", "saturation"}));
  ASSERT_EQ(summary["jobs"].size(), 6u);
  ASSERT_EQ(summary["groups"].size(), 3u);
  for (const auto& g : summary["groups"]) {
    const double s = g["saturation"].get<double>();
    const auto& ft = g["tensile_strength_mpa"];
    EXPECT_EQ(ft["n"].get<int>(), 2);
    const double a = testing::fake_tensile_strength_mpa(s, 1), b = testing::fake_tensile_strength_mpa(s, 2);
    EXPECT_NEAR(ft["mean"].get<double>(), 0.5 * (a + b), 1e-9);
    EXPECT_NEAR(ft["std"].get<double>(), std::abs(a - b) / std::sqrt(2.0), 1e-9);
  }
  ASSERT_EQ(summary["series"].size(), 1u);
  const auto& points = summary["series"][0]["points"];
  ASSERT_EQ(points.size(), 3u);
  EXPECT_LT(points[0]["tensile_strength_mpa"].get<double>(), points[2]["tensile_strength_mpa"].get<double>());

  // The same study again shares every result.
  const auto again = service->submit_study(
      JobKind::tension, kTiny, {{"saturation", {0.0, 0.5, 1.0}}, {"seed", {1, 2}}}, false);
  EXPECT_EQ(again.reused, 6u);
  EXPECT_EQ(service->store().status_counts(again.study.id).succeeded, 6);
}

// A runner that keeps the parameters of every job it is given, in the order it gets them.
struct RunOrder {
  std::mutex m;
  std::vector<Parameters> ran;
  JobRunner runner() {
    return [this, inner = testing::fake_runner()](const JobSpec& job, ResultSink& sink, const RunControl& control) {
      {
        std::lock_guard lock(m);
        ran.push_back(job.params);
      }
      return inner(job, sink, control);
    };
  }
  // The drained saturated quasi-static run first, the dry dynamic ones last, none out of order.
  void expect_longest_first(std::size_t jobs) {
    std::lock_guard lock(m);
    ASSERT_EQ(ran.size(), jobs);
    EXPECT_EQ(ran.front().saturation, 1.0);
    EXPECT_EQ(ran.front().boundary, "drained");
    EXPECT_EQ(ran.front().strain_rate_per_s, 0.01);
    EXPECT_EQ(ran.back().saturation, 0.0);
    EXPECT_EQ(ran.back().strain_rate_per_s, 1.0);
    for (std::size_t i = 1; i < ran.size(); ++i)
      EXPECT_GE(relative_run_cost(JobKind::tension, ran[i - 1]), relative_run_cost(JobKind::tension, ran[i])) << i;
  }
};

const nlohmann::json kKindsSweep = {{"strain_rate_per_s", {1.0, 0.01}},
                                    {"saturation", {0.0, 0.5, 1.0}},
                                    {"boundary", {"sealed", "drained"}}};

TEST(JobService, StudyQueuesItsLongestJobsFirst) {
  // One worker runs the jobs in the order they were queued.
  RunOrder order;
  auto service = make_service(testing::fresh_dir("svc"), 1, order.runner());
  service->start();
  const auto created = service->submit_study(JobKind::tension, {{"width_mm", 8}, {"height_mm", 8}}, kKindsSweep, false);
  ASSERT_EQ(created.job_ids.size(), 12u);
  for (auto id : created.job_ids)
    ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::succeeded); }));
  order.expect_longest_first(12);
  // The study's job ids stay in the product's order (the first values first).
  const auto first = service->job(created.job_ids.front()).value();
  EXPECT_EQ(first.params["strain_rate_per_s"], 1.0);
  EXPECT_EQ(first.params["saturation"], 0.0);
}

TEST(JobService, AStudyQueuedAtAStopIsQueuedLongestFirstAgainOnTheNextStart) {
  const auto dir = testing::fresh_dir("svc");
  std::vector<std::int64_t> ids;
  {
    // Never started: every job stays queued in the store.
    auto service = make_service(dir, 1);
    ids = service->submit_study(JobKind::tension, {{"width_mm", 8}, {"height_mm", 8}}, kKindsSweep, false).job_ids;
  }
  RunOrder order;
  auto service = make_service(dir, 1, order.runner());
  service->start();
  for (auto id : ids) ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::succeeded); }));
  order.expect_longest_first(12);
}

TEST(JobService, CancelStudyCancelsEveryUnfinishedJob) {
  auto service = make_service(testing::fresh_dir("svc"), 1, testing::fake_runner(2000, 5));
  service->start();
  const auto created = service->submit_study(JobKind::tension, kTiny, {{"seed", {1, 2, 3, 4}}}, false);
  ASSERT_TRUE(wait_until([&] { return service->executor().running() == 1; }));
  EXPECT_EQ(service->cancel_study(created.study.id), 4u);
  ASSERT_TRUE(wait_until([&] { return service->executor().running() == 0; }, 2));
  EXPECT_EQ(service->store().status_counts(created.study.id).cancelled, 4);
  EXPECT_FALSE(service->cancel_study(424242));
}

TEST(JobService, EventsFollowAJob) {
  auto service = make_service(testing::fresh_dir("svc"));
  auto sub = service->events().subscribe(std::nullopt, std::nullopt);
  service->start();
  const auto id = service->submit(JobKind::tension, tiny(), false).id;
  // Until the last event itself has come (the store says succeeded a moment before it).
  std::vector<std::string> seen;
  std::vector<JobStatus> statuses;
  std::uint64_t last_seq = 0;
  ASSERT_TRUE(wait_until([&] {
    for (const auto& e : sub->drain()) {
      EXPECT_EQ(e.job_id, id);
      EXPECT_GT(e.seq, last_seq);
      last_seq = e.seq;
      const std::string status = e.data["status"].get<std::string>();
      seen.push_back(e.type + ":" + status);
      const auto st = parse_job_status(status);
      EXPECT_TRUE(st) << status;
      if (st && (statuses.empty() || statuses.back() != *st)) statuses.push_back(*st);
    }
    return !seen.empty() && seen.back() == "status:succeeded";
  }, 60)) << ::testing::PrintToString(seen);
  ASSERT_GE(seen.size(), 4u);
  EXPECT_EQ(seen.front(), "status:queued");
  EXPECT_EQ(seen[1], "status:running");
  EXPECT_NE(std::find(seen.begin(), seen.end(), "progress:running"), seen.end());
  // Every change of status the service made is one the table allows.
  for (std::size_t k = 1; k < statuses.size(); ++k)
    EXPECT_TRUE(can_transition(statuses[k - 1], statuses[k]))
        << to_string(statuses[k - 1]) << " -> " << to_string(statuses[k]);
}

// The bus's listeners, clients inside the process (the calibrations follow job ends so):
// every event, after the followers have it; not counted as followers; none once the
// handle is dropped.
TEST(JobService, EventListenersHearEveryEventAndAreNotFollowers) {
  EventBus bus;
  std::vector<std::string> heard;
  auto handle = bus.listen([&](const JobEvent& e) { heard.push_back(e.type); });
  auto follower = bus.subscribe(7, std::nullopt);
  JobEvent e;
  e.type = "status";
  e.job_id = 7;
  bus.publish(e);
  e.type = "calibration";
  e.job_id = 0;
  e.calibration_id = 3;
  bus.publish(e);
  EXPECT_EQ(heard, (std::vector<std::string>{"status", "calibration"}));
  EXPECT_EQ(bus.subscribers(), 1u);
  EXPECT_EQ(follower->drain().size(), 1u);
  handle.reset();
  bus.publish(e);
  EXPECT_EQ(heard.size(), 2u);
}

TEST(JobService, StalledRunIsShownThenFailsAtItsTimeLimitAndFreesTheWorker) {
  ServiceOptions options;
  options.stall_after_s = 0.3;
  options.watch_interval_s = 0.05;
  // The hanging run first; the normal one can only run on the same worker once it is gone.
  auto service = make_service(testing::fresh_dir("svc"), 1, [](const JobSpec& j, ResultSink& s,
                                                               const RunControl& c) {
    return j.params.seed == 1 ? testing::stalling_runner()(j, s, c) : testing::fake_runner()(j, s, c);
  }, options);
  service->start();
  SubmitOptions limited;
  limited.time_limit_s = 1.5;
  const auto stuck = service->submit(JobKind::tension, tiny({{"seed", 1}}), limited).id;
  const auto next = service->submit(JobKind::tension, tiny({{"seed", 2}}), false).id;
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, stuck, JobStatus::running); }));
  EXPECT_FALSE(service->job(stuck)->stalled) << "stalled before stall_after_s";
  ASSERT_TRUE(wait_until([&] { return service->job(stuck)->stalled; }, 5));
  EXPECT_GE(service->job(stuck)->stalled_for_s, 0.3);
  EXPECT_EQ(service->stalled_count(), 1u);
  EXPECT_EQ(service->job(stuck)->status, JobStatus::running) << "a stall alone fails nothing";

  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, stuck, JobStatus::failed); }, 10));
  const auto failed = service->job(stuck).value();
  EXPECT_EQ(failed.error_code, "time_limit");
  EXPECT_NE(failed.error.find("wall-time limit of 1.5 s"), std::string::npos) << failed.error;
  EXPECT_EQ(service->stalled_count(), 0u);
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, next, JobStatus::succeeded); }, 10))
      << "the worker was not freed";
  EXPECT_EQ(service->job(stuck)->status, JobStatus::failed) << "the cancelled run overwrote the failure";
}

TEST(JobService, ServerTimeLimitAppliesToJobsWithoutTheirOwn) {
  ServiceOptions options;
  options.time_limit_s = 0.5;
  options.watch_interval_s = 0.05;
  auto service = make_service(testing::fresh_dir("svc"), 1, testing::stalling_runner(), options);
  service->start();
  const auto id = service->submit(JobKind::tension, tiny(), false).id;
  EXPECT_DOUBLE_EQ(service->time_limit_of(service->job(id).value()), 0.5);
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::failed); }, 10));
  EXPECT_EQ(service->job(id)->error_code, "time_limit");
}

TEST(JobService, DefaultTimeLimitFollowsTheEstimatedWork) {
  Parameters dry, slow, wet, big;
  dry.strain_rate_per_s = 1.0;
  slow.strain_rate_per_s = 0.01;
  wet = slow;
  wet.saturation = 1.0;
  big = slow;
  big.width_mm = big.height_mm = 100;
  EXPECT_NEAR(estimated_step_count(slow) / estimated_step_count(dry), 100, 1e-6);
  EXPECT_GE(default_time_limit_s(JobKind::tension, dry), 600);
  EXPECT_GT(default_time_limit_s(JobKind::tension, slow), default_time_limit_s(JobKind::tension, dry));
  EXPECT_GT(default_time_limit_s(JobKind::tension, wet), default_time_limit_s(JobKind::tension, slow));
  EXPECT_GT(default_time_limit_s(JobKind::tension, big), default_time_limit_s(JobKind::tension, slow));
  EXPECT_LE(default_time_limit_s(JobKind::tension, big), 7 * 24 * 3600.0);
}

TEST(JobService, AnotherSolverBuildNeverReusesAResultUnlessAsked) {
  const auto dir = testing::fresh_dir("svc");
  std::int64_t first = 0;
  {
    ServiceOptions a;
    a.solver_id = "solver-a";
    auto service = make_service(dir, 1, testing::fake_runner(), a);
    service->start();
    first = service->submit(JobKind::tension, tiny(), false).id;
    ASSERT_TRUE(wait_until([&] { return job_has_status(*service, first, JobStatus::succeeded); }));
    EXPECT_EQ(service->submit(JobKind::tension, tiny(), false).reused_from, first) << "same solver";
  }
  ServiceOptions b;
  b.solver_id = "solver-b";  // the same version string, another solver: rebuilt after a change
  auto service = make_service(dir, 1, testing::fake_runner(), b);
  service->start();
  const auto rerun = service->submit(JobKind::tension, tiny(), false);
  EXPECT_FALSE(rerun.reused_from) << "a changed solver served the old solver's result";
  EXPECT_EQ(rerun.solver_id, "solver-b");
  SubmitOptions any;
  any.reuse_any_solver = true;
  EXPECT_EQ(service->submit(JobKind::tension, tiny(), any).reused_from, first);
}


// The results folder on a tmpfs of 1 MiB, filled up to 8 KiB: the HDF5 writer hits ENOSPC.
TEST(JobService, FullDiskFailsTheJobCleanlyAndTheServiceGoesOn) {
  if (geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const auto dir = testing::fresh_dir("svc");
  const auto results = fs::path(dir) / "results";
  fs::create_directories(results);
  if (std::system(("mount -t tmpfs -o size=1m porodem-test " + results.string()).c_str()) != 0)
    GTEST_SKIP() << "mount -t tmpfs is not permitted here";
  struct Unmount {
    std::string path;
    ~Unmount() { [[maybe_unused]] int rc = std::system(("umount " + path).c_str()); }
  } unmount{results.string()};
  {
    std::ofstream filler(results / "filler");
    const std::string block(4096, 'x');
    for (int i = 0; i < 254 && filler; ++i) filler << block;
  }
  ServiceOptions options;
  options.min_free_bytes = 0;  // let the job start: the write itself must fail
  auto service = make_service(dir, 1, testing::fake_runner(400, 1), options);
  service->start();
  const auto id = service->submit(JobKind::tension, tiny(), false).id;
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::failed); }, 20))
      << "status " << to_string(service->job(id)->status) << ", error " << service->job(id)->error;
  const auto failed = service->job(id).value();
  EXPECT_EQ(failed.error_code, "storage") << failed.error;
  EXPECT_NE(failed.error.find("could not be written"), std::string::npos) << failed.error;
  // Nothing that looks like a result: no file under the final name, no .part left.
  EXPECT_FALSE(fs::exists(service->result_path(id)));
  for (const auto& e : fs::directory_iterator(results)) EXPECT_EQ(e.path().filename(), "filler");
  // The service goes on: space freed, the next job succeeds.
  fs::remove(results / "filler");
  const auto next = service->submit(JobKind::tension, tiny({{"seed", 2}}), false).id;
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, next, JobStatus::succeeded); }, 20))
      << service->job(next)->error;
  EXPECT_TRUE(ResultFile::open(service->result_path(next)).complete());
}

// --- Purge and retention -------------------------------------------------------------

// Sets a job's finished_at as an older run of the service would have left it.
void set_finished_at(const std::string& dir, std::int64_t id, std::chrono::system_clock::time_point t) {
  Database db((fs::path(dir) / "porodem.db").string());
  db.prepare("UPDATE jobs SET finished_at = ?2 WHERE id = ?1").bind(1, id).bind(2, utc_iso(t)).run();
}

TEST(JobService, ACancelThatLandsAsTheRunFinishesLeavesNoResultFile) {
  // The cancel arrives after the solver's last step, before the result is recorded (found
  // by bench/soak.sh): the job stays cancelled and the file written meanwhile is removed.
  JobService* self = nullptr;
  JobRunner base = testing::fake_runner();
  JobRunner late_cancel = [&](const JobSpec& job, ResultSink& sink, const RunControl& control) {
    nlohmann::json summary = base(job, sink, control);
    EXPECT_EQ(self->cancel_job(job.id), CancelOutcome::cancelled);
    return summary;
  };
  auto service = make_service(testing::fresh_dir("svc"), 1, late_cancel);
  self = service.get();
  service->start();
  const auto id = service->submit(JobKind::tension, tiny({{"seed", 12}}), false).id;
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::cancelled); }));
  service->stop();
  const std::string h5 = service->result_path(id);
  EXPECT_FALSE(fs::exists(h5)) << h5;
  EXPECT_FALSE(fs::exists(xdmf_path_for(h5)));
  EXPECT_EQ(service->job(id)->status, JobStatus::cancelled);
}

TEST(JobService, PurgeDeletesTheResultFilesOfAFinishedJobAndKeepsItsRow) {
  auto service = make_service(testing::fresh_dir("svc"), 1, testing::fake_runner(3000, 5));
  service->start();
  const auto slow = service->submit(JobKind::tension, tiny({{"seed", 9}}), false).id;
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, slow, JobStatus::running); }));
  // Refused while it runs: a purge must not pull the file from under the writer.
  EXPECT_EQ(service->purge_job(slow).outcome, PurgeOutcome::not_finished);
  EXPECT_FALSE(service->job(slow)->purged());
  ASSERT_EQ(service->cancel_job(slow), CancelOutcome::cancelled);
  EXPECT_EQ(service->purge_job(424242).outcome, PurgeOutcome::not_found);

  service->stop();
  service = make_service(testing::fresh_dir("svc"));
  service->start();
  const auto id = service->submit(JobKind::tension, tiny({{"seed", 4}}), false).id;
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::succeeded); }));
  const auto h5 = service->job(id)->result_path;
  const auto xdmf = xdmf_path_for(h5);
  ASSERT_TRUE(fs::exists(h5));
  ASSERT_TRUE(fs::exists(xdmf));
  const auto summary = service->job(id)->summary;
  const auto sharer = service->submit(JobKind::tension, tiny({{"seed", 4}}), false);
  ASSERT_EQ(sharer.reused_from, id);

  const PurgeResult p = service->purge_job(sharer.id);
  ASSERT_EQ(p.outcome, PurgeOutcome::purged);
  EXPECT_EQ(p.files_deleted, 2u);
  EXPECT_GT(p.bytes_freed, 0u);
  // The file was shared: both jobs lose it, both say so.
  EXPECT_EQ(p.job_ids, (std::vector<std::int64_t>{id, sharer.id}));
  EXPECT_FALSE(fs::exists(h5));
  EXPECT_FALSE(fs::exists(xdmf));
  const auto after = service->job(id).value();
  EXPECT_TRUE(after.purged());
  EXPECT_EQ(after.status, JobStatus::succeeded);
  EXPECT_EQ(after.summary, summary);
  EXPECT_TRUE(service->job(sharer.id)->purged());
  // A purged result is never reused: the same inputs run again.
  EXPECT_EQ(service->submit(JobKind::tension, tiny({{"seed", 4}}), false).status, JobStatus::queued);
  // Again: nothing left to delete, still fine.
  const PurgeResult again = service->purge_job(id);
  EXPECT_EQ(again.outcome, PurgeOutcome::purged);
  EXPECT_EQ(again.files_deleted, 0u);
}

TEST(JobService, AFailedFileDeleteMarksNothingAndARetryFinishesThePurge) {
  const auto dir = testing::fresh_dir("svc");
  auto service = make_service(dir);
  service->start();
  const auto id = service->submit(JobKind::tension, tiny(), false).id;
  ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::succeeded); }));
  // A non-empty directory where the XDMF file was: remove() fails, as root too (a
  // read-only folder would not stop root).
  const auto xdmf = xdmf_path_for(service->job(id)->result_path);
  fs::remove(xdmf);
  fs::create_directories(fs::path(xdmf) / "in-the-way");
  const PurgeResult p = service->purge_job(id);
  EXPECT_EQ(p.outcome, PurgeOutcome::failed);
  EXPECT_NE(p.error.find(xdmf), std::string::npos) << p.error;
  EXPECT_TRUE(p.job_ids.empty());
  EXPECT_FALSE(service->job(id)->purged()) << "the store changes only after every file is gone";
  fs::remove_all(xdmf);
  EXPECT_EQ(service->purge_job(id).outcome, PurgeOutcome::purged);
  EXPECT_TRUE(service->job(id)->purged());
}

TEST(JobService, RetentionSweepPurgesOnlyJobsFinishedBeforeTheCutoff) {
  const auto dir = testing::fresh_dir("svc");
  ServiceOptions keep;
  keep.retention_days = 2;
  auto service = make_service(dir, 2, testing::fake_runner(), keep);
  service->start();
  const auto old_job = service->submit(JobKind::tension, tiny({{"seed", 1}}), false).id;
  const auto new_job = service->submit(JobKind::tension, tiny({{"seed", 2}}), false).id;
  for (auto id : {old_job, new_job})
    ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::succeeded); }));
  const auto now = std::chrono::system_clock::now();
  set_finished_at(dir, old_job, now - std::chrono::hours(24 * 3));
  EXPECT_EQ(service->sweep_retention(now), 1u);
  EXPECT_TRUE(service->job(old_job)->purged());
  EXPECT_FALSE(fs::exists(service->result_path(old_job)));
  EXPECT_FALSE(service->job(new_job)->purged());
  EXPECT_TRUE(fs::exists(service->result_path(new_job)));
  // Three days on (the clock moved, not the rows), the newer one is past the limit too.
  EXPECT_EQ(service->sweep_retention(now + std::chrono::hours(24 * 3)), 1u);
  EXPECT_TRUE(service->job(new_job)->purged());
  EXPECT_FALSE(fs::exists(service->result_path(new_job)));
}

TEST(JobService, RetentionRunsByItselfAtStartAndZeroKeepsForever) {
  const auto dir = testing::fresh_dir("svc");
  std::int64_t id = 0;
  {
    auto service = make_service(dir);
    service->start();
    id = service->submit(JobKind::tension, tiny(), false).id;
    ASSERT_TRUE(wait_until([&] { return job_has_status(*service, id, JobStatus::succeeded); }));
    // retention_days 0: not even a job finished a century ago is touched.
    EXPECT_EQ(service->sweep_retention(std::chrono::system_clock::now() + std::chrono::hours(24 * 36500)), 0u);
    EXPECT_FALSE(service->job(id)->purged());
  }
  set_finished_at(dir, id, std::chrono::system_clock::now() - std::chrono::hours(24 * 10));
  ServiceOptions keep;
  keep.retention_days = 7;
  keep.watch_interval_s = 0.05;
  auto service = make_service(dir, 1, testing::fake_runner(), keep);
  service->start();
  EXPECT_TRUE(wait_until([&] { return service->job(id)->purged(); }, 5))
      << "the watchdog's first round sweeps";
  EXPECT_FALSE(fs::exists(service->result_path(id)));
}

}  // namespace
}  // namespace porodem
