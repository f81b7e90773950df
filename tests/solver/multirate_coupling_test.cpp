// The multi-rate coupling in a run (flow_solve_steps > 1, flow/undrained_pressure.hpp and,
// with flow_between_solves = linear, flow/flow_between_solves.hpp): the same answer as a
// flow solve at every step, water conserved, stable where the followed cells are stiffest
// (cell merging off), one and two threads bit-identical, the fields' ranges and defaults,
// and no effect on the explicit scheme.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "parameters.hpp"
#include "simulation.hpp"
#include "solver/test_support.hpp"

namespace porodem {
namespace {

// The reference specimen is loaded at the dynamic rate, where flow_between_solves' auto is
// `linear`: `between` names the law between solves explicitly.
Parameters small_saturated(const char* between = "none") {
  Parameters p = test::reference_specimen(2);
  p.saturation = 1.0;
  p.flow_between_solves = between;
  return p;
}

// Largest |mean pressure - the every-step run's| up to the peak over the latter's range.
double pressure_curve_difference(const test::MemorySink& every, const test::MemorySink& multi);

// The reference's curve at `strain`, linear between its points (the two runs' peak points,
// which sit between the recording strains, are not at the same strains).
template <class F>
double at_strain(const std::vector<CurvePoint>& curve, double strain, F value) {
  for (std::size_t k = 1; k < curve.size(); ++k)
    if (curve[k].strain >= strain) {
      const auto& a = curve[k - 1];
      const auto& b = curve[k];
      const double w = b.strain > a.strain ? (strain - a.strain) / (b.strain - a.strain) : 1.0;
      return value(a) + w * (value(b) - value(a));
    }
  return value(curve.back());
}

// The two runs' curves to the bit: the stress and the mean pore pressure at every point.
void expect_identical_curves(const test::MemorySink& a, const test::MemorySink& b) {
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t k = 0; k < a.curve.size(); ++k) {
    ASSERT_EQ(std::memcmp(&a.curve[k].stress, &b.curve[k].stress, sizeof(double)), 0) << k;
    ASSERT_EQ(std::memcmp(&a.curve[k].mean_pressure, &b.curve[k].mean_pressure, sizeof(double)), 0) << k;
  }
}

test::MemorySink run(const Parameters& p) {
  test::MemorySink sink;
  run_tension_test(p, nullptr, sink, RunControl{});
  return sink;
}

// Where no cell follows undrained, `flow_solve_steps` must change nothing: the curves of `p`
// as it is to the bit, and no undrained step.
void expect_untouched_by_multirate(Parameters p, std::int64_t flow_solve_steps) {
  const test::MemorySink as_is = run(p);
  p.flow_solve_steps = flow_solve_steps;
  const test::MemorySink multi = run(p);
  expect_identical_curves(as_is, multi);
  EXPECT_EQ(multi.summary.extra["fluid_undrained_steps"].get<std::int64_t>(), 0);
}

double pressure_curve_difference(const test::MemorySink& every, const test::MemorySink& multi) {
  double lo = 1e300, hi = -1e300;
  for (const auto& c : every.curve) {
    lo = std::min(lo, c.mean_pressure);
    hi = std::max(hi, c.mean_pressure);
  }
  const auto pressure = [](const CurvePoint& c) { return c.mean_pressure; };
  double worst = 0;
  for (const auto& c : multi.curve) {
    if (c.strain > every.summary.strain_at_peak) continue;
    worst = std::max(worst, std::fabs(c.mean_pressure - at_strain(every.curve, c.strain, pressure)));
  }
  return worst / (hi - lo);
}

// flow_solve_steps 10 (`multi`) against 1 (`every`).
void expect_the_answer_of_a_flow_solve_at_every_step(const test::MemorySink& every, const test::MemorySink& multi) {
  const Summary& a = every.summary;
  const Summary& b = multi.summary;
  // Issue 20's guard tolerances: f_t within 1 %, E within 2 %.
  EXPECT_NEAR(b.tensile_strength / a.tensile_strength, 1.0, 0.01);
  EXPECT_NEAR(b.elastic_modulus / a.elastic_modulus, 1.0, 0.02);
  EXPECT_LT(std::fabs(b.water_mass_drift_rel), 1e-12);
  EXPECT_GT(b.vapour_mass_max_rel, 0.0);  // it cavitates, as the reference does
  // Fewer solves, and the steps between them followed.
  EXPECT_LT(b.extra["fluid_steps"].get<std::int64_t>(), a.extra["fluid_steps"].get<std::int64_t>() / 2);
  EXPECT_GT(b.extra["fluid_undrained_steps"].get<std::int64_t>(), b.steps / 2);
  EXPECT_EQ(a.extra["fluid_undrained_steps"].get<std::int64_t>(), 0);
  // The mean pressure up to the peak within 2 % of its range, point for point.
  EXPECT_LT(pressure_curve_difference(every, multi), 0.02);
}

test::MemorySink run_with_flow_solve_steps(Parameters p, std::int64_t m) {
  p.flow_solve_steps = m;
  return run(p);
}

TEST(MultiRateCoupling, GivesTheAnswerOfAFlowSolveAtEveryStep) {
  const Parameters p = small_saturated("none");
  expect_the_answer_of_a_flow_solve_at_every_step(run(p), run_with_flow_solve_steps(p, 10));
}

TEST(MultiRateCoupling, WithFlowBetweenSolvesTheAnswerIsCloser) {
  const Parameters p = small_saturated("linear");
  const test::MemorySink every = run(p);
  const test::MemorySink linear = run_with_flow_solve_steps(p, 10);
  expect_the_answer_of_a_flow_solve_at_every_step(every, linear);
  // The water shared between neighbours within the 10 steps brings the pressure curve
  // closer to the every-step run's than each cell undrained does.
  const test::MemorySink undrained = run_with_flow_solve_steps(small_saturated("none"), 10);
  EXPECT_LT(pressure_curve_difference(every, linear), pressure_curve_difference(every, undrained));
}

TEST(MultiRateCoupling, StableWhereTheUndrainedCellsAreStiffest) {
  // Without cell merging the smallest pores are separate undrained springs, the stiffest the
  // network has; their forces act at every step, so the DEM step must still resolve them.
  // With the flow between solves they are the same springs, drained by their channels.
  for (const char* between : {"none", "linear"}) {
    SCOPED_TRACE(between);
    Parameters p = small_saturated(between);
    p.min_cell_volume_fraction = 0;
    p.max_strain_percent = 0.01;  // the elastic range
    p.stop_stress_fraction = 0;
    const test::MemorySink every = run(p);
    p.flow_solve_steps = 20;
    const test::MemorySink multi = run(p);
    const double ratio = multi.summary.extra["fluid_undrained_stiffness_ratio"].get<double>();
    EXPECT_GT(ratio, 1.0);  // stiffer than the stiffest bond: the case worth testing
    // An instability grows without bound; here the stress and the kinetic energy stay those
    // of the reference (the early wave, undrained pore by pore for 20 steps, within 5 % of the
    // largest stress).
    double largest = 0;
    for (const auto& a : every.curve) largest = std::max(largest, std::fabs(a.stress));
    const auto stress = [](const CurvePoint& c) { return c.stress; };
    const auto kinetic = [](const CurvePoint& c) { return c.kinetic_energy; };
    for (const auto& b : multi.curve) {
      ASSERT_TRUE(std::isfinite(b.stress) && std::isfinite(b.kinetic_energy)) << "strain " << b.strain;
      EXPECT_NEAR(b.stress, at_strain(every.curve, b.strain, stress), 0.05 * largest) << "strain " << b.strain;
      EXPECT_LT(b.kinetic_energy, 2 * at_strain(every.curve, b.strain, kinetic) + 1e-12) << "strain " << b.strain;
    }
    EXPECT_GT(multi.curve.size(), 20u);
  }
}

TEST(MultiRateCoupling, OneAndTwoThreadsAreBitIdentical) {
  for (const char* between : {"none", "linear"}) {
    SCOPED_TRACE(between);
    Parameters p = small_saturated(between);
    p.flow_solve_steps = 10;
    const test::MemorySink a = run(p);
    p.threads = 2;
    const test::MemorySink b = run(p);
    expect_identical_curves(a, b);
    EXPECT_EQ(a.summary.tensile_strength, b.summary.tensile_strength);
    EXPECT_EQ(a.summary.steps, b.summary.steps);
  }
}

TEST(MultiRateCoupling, PartlySaturatedRunsAreUntouched) {
  // Every cell holds air, so none follows undrained and the advances stay where they were.
  Parameters p = small_saturated();
  p.saturation = 0.5;
  p.max_strain_percent = 0.01;
  expect_untouched_by_multirate(p, 20);
}

TEST(MultiRateCoupling, FieldRangeAndTheExplicitScheme) {
  // The explicit scheme solves at every advance whatever the field says: bit-identical.
  Parameters p = small_saturated();
  p.fluid_scheme = "explicit";
  p.max_strain_percent = 0.004;
  expect_untouched_by_multirate(p, 10);
  for (const auto& bad : {nlohmann::json(-1), nlohmann::json(1001), nlohmann::json(2.5)}) {
    SCOPED_TRACE(bad.dump());
    test::expect_parameter_error([&] { parameters_from_json({{"flow_solve_steps", bad}}); }, "flow_solve_steps");
  }
  EXPECT_EQ(to_model(parameters_from_json({{"flow_solve_steps", 10}})).fluid.flow_solve_steps, 10);
  // auto (0, the default): 20 where the loading is quasi-static by the density scaling's
  // criterion (the default specimen at 0.01 1/s: 1289 transits), 1 at 1.0 1/s (13).
  EXPECT_EQ(Parameters{}.flow_solve_steps, 0);
  EXPECT_EQ(to_model(parameters_from_json({{"strain_rate_per_s", 0.01}})).fluid.flow_solve_steps, 20);
  EXPECT_EQ(to_model(parameters_from_json({{"strain_rate_per_s", 1.0}})).fluid.flow_solve_steps, 1);
  EXPECT_EQ(to_model(parameters_from_json({{"strain_rate_per_s", 0.05}})).fluid.flow_solve_steps, 1);  // 258
  // flow_between_solves: auto (the default) is none where the loading is quasi-static by
  // the same criterion, else linear; both can be named.
  test::expect_parameter_error([&] { parameters_from_json({{"flow_between_solves", "drained"}}); }, "flow_between_solves");
  EXPECT_EQ(Parameters{}.flow_between_solves, "auto");
  const auto between = [](nlohmann::json j) { return to_model(parameters_from_json(j)).fluid.between_solves; };
  EXPECT_EQ(between({{"strain_rate_per_s", 0.01}}), BetweenSolves::undrained);
  EXPECT_EQ(between({{"strain_rate_per_s", 1.0}}), BetweenSolves::linear_flow);
  EXPECT_EQ(between({{"strain_rate_per_s", 0.01}, {"flow_between_solves", "linear"}}), BetweenSolves::linear_flow);
  EXPECT_EQ(between({{"strain_rate_per_s", 1.0}, {"flow_between_solves", "none"}}), BetweenSolves::undrained);
}

}  // namespace
}  // namespace porodem
