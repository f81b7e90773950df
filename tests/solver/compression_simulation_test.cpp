// The compression test (issue 22) end to end on small specimens, and the tension test's
// bits before and after it: compressive E against tensile E, the sealed saturated
// specimen's pore pressure against the fluid's bulk modulus (a Skempton-type check on the
// network) with the water conserved through remeshes, and the platens (frictionless: the
// ends expand with the middle; rough: a barrel).
#include <gtest/gtest.h>

#include <cmath>

#include "flow/liquid_eos.hpp"
#include "parameters.hpp"
#include "simulation.hpp"
#include "solver/test_support.hpp"

namespace porodem {
namespace {

test::MemorySink run(const Parameters& p) {
  test::MemorySink sink;
  run_tension_test(p, nullptr, sink, RunControl{});
  return sink;
}

// 20 x 20 mm, no notch, the dynamic rate: 264 particles.
Parameters small(const std::string& test) {
  Parameters p = test::square_specimen(20, 0);
  p.strain_rate_per_s = 1.0;
  p.seed = 3;
  p.test = test;
  return p;
}

TEST(TensionRegression, DryCurvesAndSummariesAreBitIdenticalToBeforeTheCompressionTest) {
  const auto ref = test::data_file("solver/tension_regression_reference.json");
  for (const auto& r : ref["runs"]) {
    nlohmann::json j = ref["params"];
    j["seed"] = r["seed"];
    if (r.contains("notch_depth_mm")) j["notch_depth_mm"] = r["notch_depth_mm"];
    j["test"] = "tension";
    const test::MemorySink s = run(parameters_from_json(j));
    ASSERT_EQ(s.curve.size(), r["stress"].size()) << r["seed"];
    for (std::size_t k = 0; k < s.curve.size(); ++k) {
      ASSERT_EQ(s.curve[k].stress, r["stress"][k].get<double>()) << k;
      ASSERT_EQ(s.curve[k].stress_bottom, r["stress_bottom"][k].get<double>()) << k;
      ASSERT_EQ(s.curve[k].gauge_strain, r["gauge_strain"][k].get<double>()) << k;
      ASSERT_EQ(s.curve[k].kinetic_energy, r["kinetic_energy"][k].get<double>()) << k;
    }
    ASSERT_EQ(s.breaks.size(), r["break_bonds"].size());
    for (std::size_t k = 0; k < s.breaks.size(); ++k) EXPECT_EQ(s.breaks[k].bond, r["break_bonds"][k].get<int>());
    const nlohmann::json now = summary_to_json(s.summary);
    for (const auto& [key, value] : r["summary"].items()) EXPECT_EQ(now.at(key), value) << key;
    EXPECT_FALSE(now.contains("compressive_strength_mpa"));
    EXPECT_FALSE(now.contains("test"));
  }
}

TEST(CompressionTest, ElasticModulusEqualsTheTensileOneInTheLinearRange) {
  // Both runs stop in the linear range (no bond breaks), on the same specimen.
  Parameters t = small("tension");
  t.max_strain_percent = 0.008;
  Parameters c = small("compression");
  c.max_strain_percent = 0.008;
  const test::MemorySink ts = run(t), cs = run(c);
  EXPECT_EQ(ts.breaks.size(), 0u);
  EXPECT_EQ(cs.breaks.size(), 0u);
  const double et = ts.summary.elastic_modulus, ec = cs.summary.elastic_modulus;
  ASSERT_GT(et, 1e9);
  EXPECT_NEAR(ec / et, 1.0, 0.05) << "E_t " << et << " E_c " << ec;
  // Compression is positive in the compression run's curve and summary.
  EXPECT_GT(cs.curve.back().stress, 0.0);
  EXPECT_GT(cs.curve.back().gauge_strain, 0.0);
  EXPECT_GT(cs.curve.back().lateral_strain, 0.0);   // the sides move out
  EXPECT_LT(ts.curve.back().lateral_strain, 0.0);   // and in, in tension
  const nlohmann::json j = summary_to_json(cs.summary);
  EXPECT_EQ(j.at("test"), "compression");
  EXPECT_GT(j.at("compressive_strength_mpa").get<double>(), 0.0);
  EXPECT_FALSE(j.contains("tensile_strength_mpa"));
  const double nu = j.at("poisson_ratio").get<double>();
  EXPECT_GT(nu, 0.0);
  EXPECT_LT(nu, 0.5);
}

TEST(CompressionTest, SealedSaturatedPorePressureRisesAsTheBulkModulusPredicts) {
  Parameters p = small("compression");
  p.saturation = 1.0;
  p.boundary = "sealed";
  p.max_strain_percent = 0.005;
  p.remesh_distance_mm = 0.0002;  // remeshes within the short run
  const test::MemorySink s = run(p);
  const Snapshot* first = s.find("initial");
  const Snapshot* last = s.find("final");
  ASSERT_TRUE(first && last);
  auto volume_and_mean = [](const FluidSnapshot& f, double& v, double& mean) {
    v = 0, mean = 0;
    for (std::size_t k = 0; k < f.volume.size(); ++k) v += f.volume[k], mean += f.volume[k] * f.pressure[k];
    mean /= v;
  };
  double v0 = 0, p0 = 0, v1 = 0, p1 = 0;
  volume_and_mean(first->fluid, v0, p0);
  volume_and_mean(last->fluid, v1, p1);
  ASSERT_LT(v1, v0);  // the pores compact
  // The pore water's mass is fixed (sealed): uniform pressure would be P(rho0 V0 / V).
  const LiquidEos eos(LiquidEosKind::peng_robinson, p.temperature_k);
  const double predicted = eos.pressure(eos.density(p0) * v0 / v1);
  const double k = eos.bulk_modulus(eos.density(p0));
  EXPECT_GT(p1 - p0, 0.1e6);
  EXPECT_NEAR((p1 - p0) / (predicted - p0), 1.0, 0.05)
      << "dp " << p1 - p0 << " predicted " << predicted - p0 << " K dV/V " << k * (v0 - v1) / v1;
  EXPECT_GT(s.summary.remeshes, 0);
  EXPECT_LT(std::fabs(s.summary.water_mass_drift_rel), 1e-12);
  const nlohmann::json j = summary_to_json(s.summary);
  EXPECT_GE(j.at("max_pore_pressure_max_mpa").get<double>(), j.at("mean_pressure_max_mpa").get<double>());
}

TEST(CompressionTest, FrictionlessPlatensLeaveTheEndsFreeAndRoughOnesMakeABarrel) {
  Parameters p = small("compression");
  p.max_strain_percent = 0.008;
  const test::MemorySink smooth = run(p);
  p.platen_friction = 1.0;
  const test::MemorySink rough = run(p);
  const double b0 = summary_to_json(smooth.summary).at("barrel_ratio").get<double>();
  const double b1 = summary_to_json(rough.summary).at("barrel_ratio").get<double>();
  EXPECT_LT(std::fabs(b0), 0.25) << "frictionless";
  EXPECT_GT(b1, 0.6) << "rough";
  EXPECT_GT(rough.curve.back().lateral_strain, 0.0);
  // The rough platens hold the end rows: their width change is a fraction of the middle's.
  EXPECT_LT(rough.curve.back().lateral_strain_ends, 0.4 * rough.curve.back().lateral_strain);
}

TEST(CompressionTest, RunsToFailureAndReportsTheCompressionFigures) {
  Parameters p = small("compression");
  p.max_strain_percent = 1.0;
  const test::MemorySink s = run(p);
  const nlohmann::json j = summary_to_json(s.summary);
  EXPECT_EQ(j.at("stop_reason"), "softened");
  Parameters t = small("tension");
  const double ft = run(t).summary.tensile_strength;
  const double fc = s.summary.compressive_strength;
  EXPECT_GT(fc, 2.0 * ft) << "f_c " << fc << " f_t " << ft;
  EXPECT_GT(j.at("strain_at_peak_percent").get<double>(), 0.0);
  EXPECT_GT(j.at("broken_fraction_at_peak").get<double>(), 0.0);
  const std::string pattern = j.at("crack_pattern");
  EXPECT_TRUE(pattern == "axial_splitting" || pattern == "inclined_band" || pattern == "horizontal") << pattern;
  EXPECT_TRUE(j.at("zero_dilatancy_reached").get<bool>());
  EXPECT_GT(j.at("zero_dilatancy_stress_ratio").get<double>(), 0.3);
}

TEST(CompressionTest, PlatenFrictionOnlyWithCompression) {
  Parameters p;
  p.platen_friction = 0.5;
  test::expect_parameter_error([&] { validate(p); }, "platen_friction");  // with tension
  EXPECT_THROW(set_field(p, "test", nlohmann::json("shear")), ParameterError);
  set_field(p, "test", nlohmann::json("compression"));
  EXPECT_NO_THROW(validate(p));
}

}  // namespace
}  // namespace porodem
