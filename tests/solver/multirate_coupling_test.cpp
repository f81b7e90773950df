// The multi-rate coupling in a run (flow_solve_steps > 1, flow/undrained_pressure.hpp): the
// same answer as a flow solve at every step, water conserved, stable where the undrained
// cells are stiffest (cell merging off), one and two threads bit-identical, the field's
// range, and no effect on the explicit scheme.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "parameters.hpp"
#include "simulation.hpp"
#include "solver/test_support.hpp"

namespace porodem {
namespace {

Parameters small_saturated() {
  Parameters p = test::reference_specimen(2);
  p.saturation = 1.0;
  return p;
}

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

TEST(MultiRateCoupling, GivesTheAnswerOfAFlowSolveAtEveryStep) {
  Parameters p = small_saturated();
  const test::MemorySink every = run(p);
  p.flow_solve_steps = 10;
  const test::MemorySink multi = run(p);
  const Summary& a = every.summary;
  const Summary& b = multi.summary;
  // Issue 20's guard tolerances: f_t within 1 %, E within 2 %.
  EXPECT_NEAR(b.tensile_strength / a.tensile_strength, 1.0, 0.01);
  EXPECT_NEAR(b.elastic_modulus / a.elastic_modulus, 1.0, 0.02);
  EXPECT_LT(std::fabs(b.water_mass_drift_rel), 1e-12);
  EXPECT_GT(b.vapour_mass_max_rel, 0.0);  // it cavitates, as the reference does
  // Fewer solves, and the steps between them followed undrained.
  EXPECT_LT(b.extra["fluid_steps"].get<std::int64_t>(), a.extra["fluid_steps"].get<std::int64_t>() / 2);
  EXPECT_GT(b.extra["fluid_undrained_steps"].get<std::int64_t>(), b.steps / 2);
  EXPECT_EQ(a.extra["fluid_undrained_steps"].get<std::int64_t>(), 0);
  // The mean pressure up to the peak within 2 % of its range, point for point.
  double lo = 1e300, hi = -1e300;
  for (const auto& c : every.curve) {
    lo = std::min(lo, c.mean_pressure);
    hi = std::max(hi, c.mean_pressure);
  }
  const auto pressure = [](const CurvePoint& c) { return c.mean_pressure; };
  for (const auto& c : multi.curve) {
    if (c.strain > a.strain_at_peak) continue;
    EXPECT_NEAR(c.mean_pressure, at_strain(every.curve, c.strain, pressure), 0.02 * (hi - lo))
        << "strain " << c.strain;
  }
}

TEST(MultiRateCoupling, StableWhereTheUndrainedCellsAreStiffest) {
  // Without cell merging the smallest pores are separate undrained springs, the stiffest the
  // network has; their forces act at every step, so the DEM step must still resolve them.
  Parameters p = small_saturated();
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

TEST(MultiRateCoupling, OneAndTwoThreadsAreBitIdentical) {
  Parameters p = small_saturated();
  p.flow_solve_steps = 10;
  const test::MemorySink a = run(p);
  p.threads = 2;
  const test::MemorySink b = run(p);
  expect_identical_curves(a, b);
  EXPECT_EQ(a.summary.tensile_strength, b.summary.tensile_strength);
  EXPECT_EQ(a.summary.steps, b.summary.steps);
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
}

}  // namespace
}  // namespace porodem
