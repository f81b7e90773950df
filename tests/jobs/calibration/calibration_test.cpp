// The calibration request (refusals name the field) and the Broyden step in log space.
#include "jobs/calibration/calibration.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "jobs/job_input.hpp"

namespace porodem {
namespace {

using nlohmann::json;

const json kValid = {{"base", {{"width_mm", 8}, {"height_mm", 8}}},
                     {"free", {"contact_modulus_gpa"}},
                     {"targets", {{"elastic_modulus_gpa", 16.0}}},
                     {"seeds", {1, 2, 3}},
                     {"tolerance", 0.02}};

std::string refusal(json body) {
  try {
    parse_calibration_request(body);
  } catch (const InputError& e) {
    return e.code() + ":" + e.field();
  }
  return "accepted";
}

json with(const std::string& key, json value) {
  json b = kValid;
  b[key] = std::move(value);
  return b;
}

TEST(Calibration, ParsesAValidRequestAndRoundTrips) {
  const auto r = parse_calibration_request(kValid);
  EXPECT_EQ(r.free, std::vector<std::string>{"contact_modulus_gpa"});
  ASSERT_EQ(r.targets.size(), 1u);
  EXPECT_EQ(r.targets[0].first, "elastic_modulus_gpa");
  EXPECT_EQ(r.seeds, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(r.max_iterations, kDefaultCalibrationIterations);
  EXPECT_EQ(r.kinds(), std::vector<JobKind>{JobKind::tension});
  EXPECT_EQ(parse_calibration_request(r.to_json()).to_json(), r.to_json());
}

TEST(Calibration, RefusalsNameTheField) {
  EXPECT_EQ(refusal(with("bogus", 1)), "unknown_field:bogus");
  EXPECT_EQ(refusal(with("base", {{"seed", 3}})), "invalid_value:base.seed");
  EXPECT_EQ(refusal(with("base", {{"saturation", {0, 1}}})), "wrong_type:base.saturation");
  EXPECT_EQ(refusal(with("base", {{"saturation", 2}})), "out_of_range:base.saturation");
  EXPECT_EQ(refusal(with("free", json::array())), "wrong_type:free");
  EXPECT_EQ(refusal(with("free", {"damping"})), "out_of_range:free[0]");
  EXPECT_EQ(refusal(with("free", {"contact_modulus_gpa", "contact_modulus_gpa"})), "invalid_value:free[1]");
  json zero_start = with("free", {"cohesion_mpa"});
  zero_start["targets"] = {{"tensile_strength_mpa", 2.7}};
  zero_start["base"] = {{"cohesion_mpa", 0}};
  EXPECT_EQ(refusal(zero_start), "invalid_value:base.cohesion_mpa");
  EXPECT_EQ(refusal(with("targets", json::object())), "wrong_type:targets");
  EXPECT_EQ(refusal(with("targets", {{"elastic_modulus_gpa", -1}})), "out_of_range:targets.elastic_modulus_gpa");
  EXPECT_EQ(refusal(with("targets", {{"bogus", 1}})), "unknown_field:targets.bogus");
  // No free parameter moves the permeability: refused before any job runs.
  EXPECT_EQ(refusal(with("targets", {{"permeability_m2", 1e-16}})), "invalid_value:targets.permeability_m2");
  EXPECT_EQ(refusal(with("seeds", json::array())), "wrong_type:seeds");
  EXPECT_EQ(refusal(with("seeds", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11})), "out_of_range:seeds");
  EXPECT_EQ(refusal(with("seeds", {1, 1})), "invalid_value:seeds[1]");
  EXPECT_EQ(refusal(with("seeds", {1.5})), "out_of_range:seeds[0]");
  EXPECT_EQ(refusal(with("tolerance", 0.0)), "out_of_range:tolerance");
  EXPECT_EQ(refusal(with("tolerance", 0.9)), "out_of_range:tolerance");
  EXPECT_EQ(refusal(with("max_iterations", 0)), "out_of_range:max_iterations");
  EXPECT_EQ(refusal(with("max_iterations", kMaxCalibrationIterations + 1)), "out_of_range:max_iterations");
}

TEST(Calibration, TheBondingStressIsAFreeParameterOfAResidualBase) {
  json body = kValid;
  body["free"] = {"bonding_stress_mpa"};
  body["targets"] = {{"tensile_strength_mpa", 2.7}, {"permeability_m2", 4e-16}};
  body["base"] = {{"width_mm", 8}, {"height_mm", 8}, {"initial_state", "residual"},
                  {"bonding_stress_mpa", 10}};
  EXPECT_EQ(refusal(body), "accepted");
  body["base"]["bonding_stress_mpa"] = 0;
  EXPECT_EQ(refusal(body), "invalid_value:base.bonding_stress_mpa") << "log space needs a start above 0";
  body["base"] = {{"width_mm", 8}, {"height_mm", 8}, {"bonding_stress_mpa", 10}};
  EXPECT_NE(refusal(body), "accepted") << "a bonding stress needs the residual state";
}

TEST(Calibration, TheCompressiveStrengthIsATargetOfACompressionBase) {
  json body = kValid;
  body["free"] = {"contact_tensile_strength_mpa"};
  body["targets"] = {{"compressive_strength_mpa", 20.0}};
  EXPECT_EQ(refusal(body), "invalid_value:targets.compressive_strength_mpa") << "a tension base has no f_c";
  body["base"]["test"] = "compression";
  EXPECT_EQ(refusal(body), "accepted");
  EXPECT_EQ(parse_calibration_request(body).kinds(), std::vector<JobKind>{JobKind::tension});
  body["targets"]["tensile_strength_mpa"] = 2.0;
  EXPECT_EQ(refusal(body), "invalid_value:targets.tensile_strength_mpa") << "a compression run has no f_t";
}

TEST(Calibration, EveryFreeParameterIsAFieldWithASlopePerTarget) {
  for (const auto& f : free_parameters()) {
    EXPECT_NE(find_field(f.name), nullptr) << f.name;
    EXPECT_EQ(f.prior_slope.size(), calibration_targets().size()) << f.name;
    if (!f.at_least.empty()) {
      EXPECT_NE(find_field(f.at_least), nullptr) << f.at_least;
    }
  }
}

TEST(Calibration, ALinearResponseIsHitInOneStep) {
  // E = 0.6 E_c: log-linear with slope 1, as the prior says.
  const auto r = parse_calibration_request(kValid);
  const double u0 = std::log(27.0), r0 = std::log(0.6 * 27.0 / 16.0);
  const auto step = next_calibration_step(r, prior_jacobian(r), nullptr, {{u0}, {r0}}, {{u0}, {r0}});
  ASSERT_FALSE(step.unreachable);
  EXPECT_NEAR(std::exp(step.u[0]), 16.0 / 0.6, 1e-9);
}

TEST(Calibration, BroydenLearnsTheSlopeAndTheStepIsBounded) {
  // Response E ~ E_c^0.5: the prior slope 1 undershoots; the update measures 0.5.
  const auto r = parse_calibration_request(with("targets", {{"elastic_modulus_gpa", 100.0}}));
  auto response = [](double u) { return std::log(std::sqrt(std::exp(u)) / 100.0); };
  const std::vector<double> u0{std::log(27.0)}, r0{response(u0[0])};
  const std::vector<double> u1{u0[0] + 0.3}, r1{response(u1[0])};
  const CalibrationPoint p0{u0, r0}, p1{u1, r1};
  const auto step = next_calibration_step(r, prior_jacobian(r), &p0, p1, p1);
  ASSERT_FALSE(step.unreachable);
  EXPECT_NEAR(step.jacobian[0][0], 0.5, 1e-9);
  // The exact answer is E_c = 10000: far beyond a factor of 3, so the step stops at 3x.
  EXPECT_NEAR(step.u[0] - u1[0], std::log(kMaxStepFactor), 1e-9);
}

TEST(Calibration, ATargetThatDoesNotRespondIsOutOfReach) {
  const auto r = parse_calibration_request(with("targets", {{"elastic_modulus_gpa", 100.0}}));
  const std::vector<double> u0{std::log(27.0)}, u1{std::log(81.0)}, res{std::log(10.0 / 100.0)};
  const CalibrationPoint p0{u0, res}, p1{u1, res};
  const auto step = next_calibration_step(r, prior_jacobian(r), &p0, p1, p1);
  ASSERT_TRUE(step.unreachable);
  EXPECT_NE(step.unreachable->find("elastic_modulus_gpa"), std::string::npos) << *step.unreachable;
  EXPECT_NE(step.unreachable->find("hardly responds"), std::string::npos) << *step.unreachable;
}

TEST(Calibration, ATargetPastTheFieldsRangeIsOutOfReach) {
  // At the maximum contact modulus and still too soft.
  const auto r = parse_calibration_request(with("targets", {{"elastic_modulus_gpa", 1e6}}));
  const std::vector<double> u{std::log(1000.0)}, res{std::log(600.0 / 1e6)};
  const auto step = next_calibration_step(r, prior_jacobian(r), nullptr, {u, res}, {u, res});
  ASSERT_TRUE(step.unreachable);
  EXPECT_NE(step.unreachable->find("above its maximum 1000 GPa"), std::string::npos) << *step.unreachable;
}

TEST(Calibration, TwoTargetsTwoFreeParameters) {
  json body = with("free", {"contact_modulus_gpa", "contact_tensile_strength_mpa"});
  body["targets"] = {{"tensile_strength_mpa", 2.7}, {"elastic_modulus_gpa", 16.0}};
  const auto r = parse_calibration_request(body);
  EXPECT_EQ(r.targets[0].first, "elastic_modulus_gpa");
  const std::vector<double> u{std::log(27.0), std::log(24.0)};
  const std::vector<double> res{std::log(20.0 / 16.0), std::log(3.0 / 2.7)};
  const auto step = next_calibration_step(r, prior_jacobian(r), nullptr, {u, res}, {u, res});
  ASSERT_FALSE(step.unreachable);
  EXPECT_NEAR(std::exp(step.u[0]), 27.0 * 16.0 / 20.0, 1e-6);
  EXPECT_NEAR(std::exp(step.u[1]), 24.0 * 2.7 / 3.0, 1e-6);
}

}  // namespace
}  // namespace porodem
