// Density scaling: the auto factor from the loading's wave transits, its field ("auto" or a
// number), and what it does to a run (a longer DEM step, the same physical time).
#include <gtest/gtest.h>

#include <cmath>

#include "dem/density_scaling.hpp"
#include "parameters.hpp"
#include "simulation.hpp"
#include "solver/test_support.hpp"

namespace porodem {
namespace {

TEST(DensityScaling, AutoFactorKeepsNineHundredTransits) {
  // Default specimen, 0.01 1/s: N_1 = (2e-4 / 0.01) / (0.05 / sqrt(27e9 / 2600)) = 1289.0.
  EXPECT_NEAR(loading_wave_transits(0.01, 0.05, 27e9, 2600), 1289.0068, 1e-3);
  EXPECT_EQ(auto_density_scaling(0.01, 0.05, 27e9, 2600), 2.0);  // floor(1.432^2)
  // With that factor the loading still spans at least 900 transits, with one more it would not.
  const double n1 = loading_wave_transits(0.01, 0.05, 27e9, 2600);
  EXPECT_GE(n1 / std::sqrt(2.0), 900.0);
  EXPECT_LT(n1 / std::sqrt(3.0), 900.0);
  EXPECT_EQ(auto_density_scaling(0.001, 0.05, 27e9, 2600), 205.0);  // floor(14.32^2)
  // Dynamic (1.0 1/s: 13 transits) and large specimens are never scaled.
  EXPECT_EQ(auto_density_scaling(1.0, 0.05, 27e9, 2600), 1.0);
  EXPECT_EQ(auto_density_scaling(0.01, 0.5, 27e9, 2600), 1.0);
  // Very slow loading is bounded.
  EXPECT_EQ(auto_density_scaling(1e-9, 0.05, 27e9, 2600), kMaxDensityScaling);
}

TEST(DensityScaling, FieldTakesAutoOrAFactor) {
  Parameters p = parameters_from_json({{"density_scaling", "auto"}});
  EXPECT_TRUE(std::isnan(p.density_scaling));
  EXPECT_EQ(to_json(p)["density_scaling"], "auto");
  EXPECT_DOUBLE_EQ(to_model(p).contact.density_scaling, 2.0);
  EXPECT_DOUBLE_EQ(to_model(p).contact.density, 2.0 * 2600);
  set_field_from_string(p, "density_scaling", "4");
  EXPECT_DOUBLE_EQ(to_model(p).contact.density, 4 * 2600.0);
  set_field_from_string(p, "density_scaling", "auto");
  EXPECT_TRUE(std::isnan(p.density_scaling));
  EXPECT_TRUE(std::isnan(parameters_from_json(to_json(p)).density_scaling));  // stored jobs round-trip
  for (const auto& bad : {nlohmann::json(0.5), nlohmann::json("fast"), nlohmann::json(nullptr)}) {
    SCOPED_TRACE(bad.dump());
    test::expect_parameter_error([&] { parameters_from_json({{"density_scaling", bad}}); }, "density_scaling",
                                 "\"auto\"");
  }
  // The schema offers both.
  const auto s = parameters_schema()["properties"]["density_scaling"];
  ASSERT_TRUE(s.contains("anyOf"));
  EXPECT_EQ(s["anyOf"][0]["minimum"], 1.0);
  EXPECT_EQ(s["anyOf"][1]["enum"][0], "auto");
}

TEST(DensityScaling, FourTimesTheMassDoublesTheStepAndKeepsPhysicalTime) {
  Parameters p = test::reference_specimen(2);
  p.stop_stress_fraction = 0;
  p.max_strain_percent = 0.004;  // elastic: before any full-strength bond breaks
  test::MemorySink a, b;
  run_tension_test(p, nullptr, a, RunControl{});
  p.density_scaling = 4;
  run_tension_test(p, nullptr, b, RunControl{});
  EXPECT_NEAR(b.summary.dt, 2 * a.summary.dt, 1e-12 * a.summary.dt);
  EXPECT_NEAR(static_cast<double>(b.summary.steps), 0.5 * static_cast<double>(a.summary.steps), 2.0);
  EXPECT_EQ(b.summary.extra["density_scaling"].get<double>(), 4.0);
  EXPECT_EQ(a.summary.extra["density_scaling"].get<double>(), 1.0);
  // The same end strain, reached in the same physical time.
  EXPECT_NEAR(b.curve.back().strain, a.curve.back().strain, 1e-3 * a.curve.back().strain);
  EXPECT_NEAR(b.curve.back().time, a.curve.back().time, 1e-3 * a.curve.back().time);
}

}  // namespace
}  // namespace porodem
