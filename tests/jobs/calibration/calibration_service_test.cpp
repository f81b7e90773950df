// Calibrations end to end in the job service, on a model of the specimen's response (the
// fake solver's result files, with figures that are smooth functions of the free
// parameters and differ a little per seed), so that the answer is known: targets produced
// by a known parameter set are recovered within the tolerance; an unreachable target stops
// with its reason; a restart mid-run carries on; cancel stops the jobs; events follow it.
#include "jobs/calibration/calibration_service.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <vector>

#include <gtest/gtest.h>

#include "jobs/calibration/calibration.hpp"
#include "jobs/service_fixture.hpp"

namespace porodem {
namespace {

using nlohmann::json;
using testing::make_service;
using testing::wait_until;

// E = 0.6 E_c^1.05 (a little stiffer than linear), f_t = 0.12 T^0.9 (C / 120)^0.2, capped at
// `ft_cap` (a specimen whose bonds stop governing); strain at peak = f_t / E; permeability
// 0.02 h0^3; each x (1 + 0.02 (seed - 2)).
struct Model {
  double ft_cap = 1e9;
  double E(const Parameters& p) const { return 0.6 * std::pow(p.contact_modulus_gpa, 1.05) * scatter(p); }
  double ft(const Parameters& p) const {
    return std::min(ft_cap, 0.12 * std::pow(p.contact_tensile_strength_mpa, 0.9) *
                                std::pow(p.cohesion_mpa / 120.0, 0.2) * scatter(p));
  }
  static double scatter(const Parameters& p) { return 1.0 + 0.02 * static_cast<double>(p.seed - 2); }
};

JobRunner model_runner(Model model, int steps = 4, int step_ms = 1) {
  auto base = testing::fake_runner(steps, step_ms);
  return [=](const JobSpec& job, ResultSink& sink, const RunControl& control) {
    json s = base(job, sink, control);
    const Parameters& p = job.params;
    s["elastic_modulus_gpa"] = model.E(p);
    s["tensile_strength_mpa"] = model.ft(p);
    s["strain_at_peak_percent"] = 100.0 * model.ft(p) / (1000.0 * model.E(p));
    s["permeability_m2"] = 0.02 * std::pow(p.aperture_h0_m, 3.0) * Model::scatter(p);
    return s;
  };
}

const json kTiny = {{"width_mm", 8}, {"height_mm", 8}, {"strain_rate_per_s", 1.0}};

// A calibration of the contact modulus alone to E = `e_gpa` over `seeds`, from `base`.
json modulus_request(double e_gpa, const json& seeds, const json& base = kTiny) {
  return {{"base", base}, {"free", {"contact_modulus_gpa"}}, {"targets", {{"elastic_modulus_gpa", e_gpa}}},
          {"seeds", seeds}};
}

class Calibrations : public ::testing::Test {
 protected:
  void open(JobRunner runner, const std::string& dir = "") {
    calibrations_.reset();
    service_.reset();
    dir_ = dir.empty() ? testing::fresh_dir("calibration") : dir;
    service_ = make_service(dir_, 2, std::move(runner));
    calibrations_ = std::make_unique<CalibrationService>(*service_);
    calibrations_->observe_phases([this](std::int64_t id, CalibrationPhase from, CalibrationPhase to) {
      std::lock_guard lock(phases_mutex_);
      phases_.push_back({id, from, to});
    });
    service_->start();
    calibrations_->start();
  }
  // Stops as serve does: the calibrations' thread before the job service.
  void stop() {
    calibrations_->stop();
    service_->stop();
  }
  // Every change of phase the service made so far is in the table, and each calibration's
  // path is unbroken (each change leaves the phase the last one entered).
  void TearDown() override {
    if (calibrations_) calibrations_->stop();
    std::lock_guard lock(phases_mutex_);
    std::map<std::int64_t, CalibrationPhase> at;
    for (const auto& [id, from, to] : phases_) {
      EXPECT_TRUE(can_transition(from, to)) << "calibration " << id << ": " << to_string(from) << " -> " << to_string(to);
      if (auto it = at.find(id); it != at.end()) {
        EXPECT_EQ(to_string(it->second), to_string(from)) << "calibration " << id;
      }
      at[id] = to;
    }
  }
  std::vector<CalibrationPhase> path_of(std::int64_t id) {
    std::lock_guard lock(phases_mutex_);
    std::vector<CalibrationPhase> path;
    for (const auto& [c, from, to] : phases_) {
      if (c != id) continue;
      if (path.empty()) path.push_back(from);
      path.push_back(to);
    }
    return path;
  }
  json wait_stopped(std::int64_t id, double timeout_s = 60) {
    json c;
    EXPECT_TRUE(wait_until([&] {
      c = *calibrations_->get(id);
      return c["status"] != "running";
    }, timeout_s)) << c.dump(2);
    return c;
  }
  struct PhaseChange {
    std::int64_t id;
    CalibrationPhase from, to;
  };
  std::string dir_;
  std::unique_ptr<JobService> service_;
  std::unique_ptr<CalibrationService> calibrations_;  // a client of service_: goes first
  std::mutex phases_mutex_;
  std::vector<PhaseChange> phases_;
};

TEST_F(Calibrations, RecoversTheParametersBehindKnownTargets) {
  const Model model;
  open(model_runner(model));
  // The figures of a known set (E_c = 40 GPa, T = 30 MPa), averaged over the seeds.
  Parameters known = parse_parameters(kTiny);
  known.contact_modulus_gpa = 40;
  known.contact_tensile_strength_mpa = 30;
  double E = 0, ft = 0;
  for (int seed : {1, 2, 3}) {
    known.seed = seed;
    E += model.E(known) / 3;
    ft += model.ft(known) / 3;
  }
  const json body = {{"base", kTiny}, {"free", {"contact_modulus_gpa", "contact_tensile_strength_mpa"}},
                     {"targets", {{"elastic_modulus_gpa", E}, {"tensile_strength_mpa", ft}}},
                     {"seeds", {1, 2, 3}}, {"tolerance", 0.01}};
  const json created = calibrations_->submit(body);
  EXPECT_EQ(created["status"], "running");
  EXPECT_EQ(created["iterations"].size(), 1u);
  EXPECT_EQ(created["iterations"][0]["studies"].size(), 1u);
  const json c = wait_stopped(created["id"].get<std::int64_t>());
  ASSERT_EQ(c["status"], "succeeded") << c.dump(2);
  EXPECT_EQ(c["stop_reason"], "converged");
  EXPECT_LE(c["iterations"].size(), 6u) << "a near-linear response needs only a few iterations";
  const json& best = c["iterations"][c["best_iteration"].get<std::size_t>()];
  EXPECT_LE(std::abs(best["targets"]["elastic_modulus_gpa"]["mean"].get<double>() / E - 1), 0.01);
  EXPECT_LE(std::abs(best["targets"]["tensile_strength_mpa"]["mean"].get<double>() / ft - 1), 0.01);
  EXPECT_NEAR(c["parameters"]["contact_modulus_gpa"].get<double>(), 40.0, 40.0 * 0.02);
  EXPECT_NEAR(c["parameters"]["contact_tensile_strength_mpa"].get<double>(), 30.0, 30.0 * 0.02);
  // The set is ready as a study's base: the request's base plus the calibrated values.
  EXPECT_EQ(c["result_parameters"]["width_mm"], 8);
  EXPECT_EQ(c["result_parameters"]["contact_modulus_gpa"], c["parameters"]["contact_modulus_gpa"]);
  // Mean, spread and the seeds' own values per iteration; the scatter at the end.
  EXPECT_EQ(best["targets"]["elastic_modulus_gpa"]["n"], 3);
  EXPECT_GT(best["targets"]["elastic_modulus_gpa"]["std"].get<double>(), 0.0);
  EXPECT_EQ(best["targets"]["elastic_modulus_gpa"]["values"].size(), 3u);
  EXPECT_EQ(c["seed_scatter"]["tensile_strength_mpa"].size(), 3u);
  EXPECT_EQ(c["progress"]["fraction"], 1.0);
  // Born submitting; each iteration submitted, run, measured; the last one finishes it.
  const auto path = path_of(created["id"].get<std::int64_t>());
  using P = CalibrationPhase;
  std::vector<P> expected;
  for (std::size_t i = 0; i < c["iterations"].size(); ++i)
    for (P p : {P::submitting, P::running, P::measured}) expected.push_back(p);
  expected.push_back(P::finished);
  ASSERT_EQ(path.size(), expected.size());
  for (std::size_t i = 0; i < path.size(); ++i) EXPECT_EQ(to_string(path[i]), to_string(expected[i])) << i;
}

// The phase table itself: no phase goes to itself, nothing leaves finished, a calibration is
// measured only from its running jobs and goes on only after a measurement.
TEST(CalibrationPhases, TheTableRefusesWhatNoCodePathMay) {
  using P = CalibrationPhase;
  constexpr P all[] = {P::submitting, P::running, P::measured, P::finished};
  for (P p : all) EXPECT_FALSE(can_transition(p, p)) << to_string(p);
  for (P p : all) EXPECT_FALSE(can_transition(P::finished, p)) << to_string(p);
  for (P p : {P::submitting, P::running, P::measured}) EXPECT_TRUE(can_transition(p, P::finished)) << to_string(p);
  EXPECT_FALSE(can_transition(P::submitting, P::measured));
  EXPECT_FALSE(can_transition(P::running, P::submitting));
  EXPECT_FALSE(can_transition(P::measured, P::running));
  EXPECT_TRUE(can_transition(P::running, P::measured));
  EXPECT_TRUE(can_transition(P::measured, P::submitting));
}

TEST_F(Calibrations, PermeabilityRunsPermeabilityJobs) {
  open(model_runner(Model{}));
  const json body = {{"base", kTiny}, {"free", {"aperture_h0_m"}},
                     {"targets", {{"permeability_m2", 0.02 * std::pow(5e-6, 3.0)}}}, {"seeds", {2}}};
  const json c = wait_stopped(calibrations_->submit(body)["id"].get<std::int64_t>());
  ASSERT_EQ(c["status"], "succeeded") << c.dump(2);
  EXPECT_NEAR(c["parameters"]["aperture_h0_m"].get<double>(), 5e-6, 5e-6 * 0.01);
  const auto study = c["iterations"][0]["studies"]["permeability"].get<std::int64_t>();
  EXPECT_EQ(service_->store().study(study)->kind, JobKind::permeability);
}

TEST_F(Calibrations, AnUnreachableTargetStopsWithItsReason) {
  open(model_runner(Model{.ft_cap = 3.0}));
  const json body = {{"base", kTiny}, {"free", {"contact_tensile_strength_mpa"}},
                     {"targets", {{"tensile_strength_mpa", 5.0}}}, {"seeds", {2}}};
  const json c = wait_stopped(calibrations_->submit(body)["id"].get<std::int64_t>());
  EXPECT_EQ(c["status"], "failed");
  EXPECT_EQ(c["stop_reason"], "unreachable");
  const std::string message = c["message"];
  EXPECT_NE(message.find("tensile_strength_mpa"), std::string::npos) << message;
  EXPECT_NE(message.find("out of reach"), std::string::npos) << message;
  EXPECT_LT(c["iterations"].size(), 6u) << "stopped early, not at the iteration limit";
}

TEST_F(Calibrations, StopsAtTheIterationLimit) {
  open(model_runner(Model{}));
  json body = modulus_request(300.0, json::array({2}));
  body["max_iterations"] = 2;
  const json c = wait_stopped(calibrations_->submit(body)["id"].get<std::int64_t>());
  EXPECT_EQ(c["status"], "failed");
  EXPECT_EQ(c["stop_reason"], "iteration_limit");
  EXPECT_EQ(c["iterations"].size(), 2u);
  EXPECT_NE(c["message"].get<std::string>().find("max_iterations"), std::string::npos);
}

TEST_F(Calibrations, AFailedJobStopsItWithTheJobsError) {
  open(model_runner(Model{}));
  json base = kTiny;
  base["damping"] = 0.99;  // the fake solver "diverges"
  const json body = modulus_request(20.0, json::array({2}), base);
  const json c = wait_stopped(calibrations_->submit(body)["id"].get<std::int64_t>());
  EXPECT_EQ(c["status"], "failed");
  EXPECT_EQ(c["stop_reason"], "jobs_failed");
  EXPECT_NE(c["message"].get<std::string>().find("diverged"), std::string::npos) << c["message"];
}

TEST_F(Calibrations, SurvivesARestartMidRun) {
  // Slow jobs: the service stops while the second iteration runs.
  open(model_runner(Model{}, 200, 10));
  json body = modulus_request(30.0, json::array({1, 2}));
  body["tolerance"] = 0.005;
  const auto id = calibrations_->submit(body)["id"].get<std::int64_t>();
  ASSERT_TRUE(wait_until([&] {
    const json its = calibrations_->get(id)->at("iterations");
    return its.size() >= 2 && its[1]["studies"].contains("tension");
  }, 60));
  const auto second_study = calibrations_->get(id)->at("iterations")[1]["studies"]["tension"];
  const std::string dir = dir_;
  stop();
  open(model_runner(Model{}), dir);  // the same data folder, fast jobs
  const json c = wait_stopped(id);
  ASSERT_EQ(c["status"], "succeeded") << c.dump(2);
  // The interrupted iteration carried on with its own study, not a second copy.
  EXPECT_EQ(c["iterations"][1]["studies"]["tension"], second_study);
  EXPECT_EQ(service_->store().count_studies(), static_cast<std::int64_t>(c["iterations"].size()));
}

TEST_F(Calibrations, CancelStopsItsJobsAndEventsFollowIt) {
  open(model_runner(Model{}, 500, 10));
  const json body = modulus_request(30.0, json::array({1, 2}));
  const auto id = calibrations_->submit(body)["id"].get<std::int64_t>();
  auto events = service_->events().subscribe(std::nullopt, std::nullopt, id);
  ASSERT_TRUE(wait_until([&] {
    return service_->store().status_counts(std::nullopt).running > 0;
  }));
  EXPECT_EQ(calibrations_->cancel(id), CancelOutcome::cancelled);
  EXPECT_EQ(calibrations_->cancel(id), CancelOutcome::already_finished);
  EXPECT_EQ(calibrations_->cancel(id + 1), CancelOutcome::not_found);
  const json c = *calibrations_->get(id);
  EXPECT_EQ(c["status"], "cancelled");
  EXPECT_EQ(c["stop_reason"], "cancelled");
  ASSERT_TRUE(wait_until([&] {
    const auto counts = service_->store().status_counts(std::nullopt);
    return counts.queued + counts.running == 0;
  }));
  EXPECT_EQ(service_->store().status_counts(std::nullopt).cancelled, 2);
  ASSERT_TRUE(events->wait(std::chrono::milliseconds(2000)));
  const auto got = events->drain();
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.back().type, "calibration");
  EXPECT_EQ(got.back().data["status"], "cancelled");
  for (const auto& e : got) EXPECT_EQ(e.calibration_id, id);
}

TEST_F(Calibrations, AStoredRequestNoLongerValidStopsInsteadOfRetrying) {
  open(model_runner(Model{}));
  // As an older version might have stored it: a free parameter this one does not know.
  json iteration = {{"index", 0}, {"from", nullptr}, {"parameters", {{"bonding_stress_mpa", 1.0}}},
                    {"studies", json::object()}, {"status", "running"}, {"targets", json::object()},
                    {"max_error", nullptr}};
  const auto id = service_->store().insert_calibration(
      {{"base", kTiny}, {"free", {"bonding_stress_mpa"}}, {"targets", {{"elastic_modulus_gpa", 16.0}}},
       {"seeds", {1}}, {"tolerance", 0.02}, {"max_iterations", 12}},
      {{"iterations", json::array({iteration})}, {"jacobian", {{1.0}}}, {"best", nullptr}});
  const json c = wait_stopped(id);
  EXPECT_EQ(c["status"], "failed");
  EXPECT_EQ(c["stop_reason"], "invalid_request");
  EXPECT_NE(c["message"].get<std::string>().find("bonding_stress_mpa"), std::string::npos) << c["message"];
}

TEST_F(Calibrations, AtMostAFewRunAtOnce) {
  open(model_runner(Model{}, 500, 10));
  const json body = modulus_request(30.0, json::array({1}));
  for (std::size_t i = 0; i < kMaxRunningCalibrations; ++i) calibrations_->submit(body);
  try {
    calibrations_->submit(body);
    ADD_FAILURE() << "a fifth calibration was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), "too_many_calibrations");
  }
}

}  // namespace
}  // namespace porodem
