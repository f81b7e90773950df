// The tension test end to end on small specimens: what it reports, determinism (same seed,
// any thread count: the same bits), dt convergence, cancellation and CSV-given specimens.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <set>
#include <sstream>
#include <utility>

#include "model_parameters.hpp"
#include "parameters.hpp"
#include "simulation.hpp"
#include "solver/test_support.hpp"
#include "specimen/specimen_csv.hpp"

namespace porodem {
namespace {

Parameters small_dynamic() { return test::reference_specimen(2); }

test::MemorySink run(const Parameters& p, const Specimen* given = nullptr) {
  test::MemorySink sink;
  run_tension_test(p, given, sink, RunControl{});
  return sink;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expect_identical(const test::MemorySink& a, const test::MemorySink& b) {
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (std::size_t k = 0; k < a.curve.size(); ++k) {
    ASSERT_EQ(std::memcmp(&a.curve[k].stress, &b.curve[k].stress, sizeof(double)), 0) << k;
    ASSERT_EQ(a.curve[k].kinetic_energy, b.curve[k].kinetic_energy) << k;
    ASSERT_EQ(std::memcmp(&a.curve[k].mean_pressure, &b.curve[k].mean_pressure, sizeof(double)), 0) << k;
  }
  ASSERT_EQ(a.breaks.size(), b.breaks.size());
  for (std::size_t k = 0; k < a.breaks.size(); ++k) {
    EXPECT_EQ(a.breaks[k].bond, b.breaks[k].bond);
    EXPECT_EQ(a.breaks[k].time, b.breaks[k].time);
  }
  const Snapshot* fa = a.find("final");
  const Snapshot* fb = b.find("final");
  ASSERT_TRUE(fa && fb);
  EXPECT_TRUE(same_bits(fa->x, fb->x));
  EXPECT_TRUE(same_bits(fa->y, fb->y));
  EXPECT_TRUE(same_bits(fa->rotation, fb->rotation));
  EXPECT_EQ(a.summary.tensile_strength, b.summary.tensile_strength);
  EXPECT_EQ(a.summary.steps, b.summary.steps);
}

TEST(TensionTest, ReportsEverything) {
  const Parameters p = small_dynamic();
  const test::MemorySink s = run(p);
  ASSERT_TRUE(s.begun);
  ASSERT_TRUE(s.finished);
  const RunHeader& h = s.header;
  EXPECT_EQ(h.kind, "tension");
  EXPECT_EQ(h.parameters, to_json(p));
  EXPECT_EQ(h.code_version, code_version());
  EXPECT_EQ(h.x.size(), static_cast<std::size_t>(s.summary.particles));
  EXPECT_EQ(h.bond_a.size(), static_cast<std::size_t>(s.summary.bonds));
  EXPECT_EQ(h.bond_u0.size(), h.bond_a.size());
  EXPECT_EQ(h.bond_tensile_limit.size(), h.bond_a.size());
  EXPECT_EQ(h.bond_shear_limit.size(), h.bond_a.size());
  for (std::size_t k = 0; k < h.bond_a.size(); ++k) {
    EXPECT_LT(h.bond_a[k], h.bond_b[k]);
    EXPECT_GT(h.bond_u0[k], 0.0);
  }
  EXPECT_NEAR(h.width, 0.02, 1e-15);
  EXPECT_NEAR(h.thickness, 1.4e-3, 1e-15);
  EXPECT_GT(h.dt, 0.0);
  EXPECT_EQ(h.dt, s.summary.dt);

  // Curve: strictly increasing time, starts at 0, strain = rate t, counts match the breaks.
  ASSERT_GT(s.curve.size(), 10u);
  EXPECT_EQ(s.curve.front().time, 0.0);
  for (std::size_t k = 1; k < s.curve.size(); ++k) EXPECT_GT(s.curve[k].time, s.curve[k - 1].time);
  for (const auto& c : s.curve) EXPECT_NEAR(c.strain, p.strain_rate_per_s * c.time, 1e-15);
  const auto& last = s.curve.back();
  EXPECT_EQ(static_cast<std::size_t>(last.broken_tension + last.broken_shear), s.breaks.size());
  for (const auto& b : s.breaks) {
    EXPECT_EQ(h.bond_a[b.bond], b.particle_a);
    EXPECT_EQ(h.bond_b[b.bond], b.particle_b);
    EXPECT_TRUE(b.mode == BreakMode::tension || b.mode == BreakMode::shear);
  }
  // The curve holds the peak itself.
  double curve_max = 0;
  for (const auto& c : s.curve) curve_max = std::max(curve_max, c.stress);
  EXPECT_EQ(curve_max, s.summary.tensile_strength);

  // Snapshots.
  std::set<std::string> labels;
  for (const auto& snap : s.snapshots) labels.insert(snap.label);
  for (const char* want : {"initial", "strain_0.0050pct", "pre_peak", "peak", "post_peak", "final"})
    EXPECT_TRUE(labels.count(want)) << want;
  const Snapshot* peak = s.find("peak");
  ASSERT_NE(peak, nullptr);
  const double tol = test::reference()["tension"]["peak_snapshot_rel_tolerance"].get<double>();
  EXPECT_NEAR(peak->stress, s.summary.tensile_strength, tol * s.summary.tensile_strength);
  EXPECT_LT(s.find("pre_peak")->time, peak->time);
  EXPECT_GT(s.find("post_peak")->time, peak->time);
  EXPECT_EQ(peak->bond_intact.size(), h.bond_a.size());
  const Snapshot* initial = s.find("initial");
  for (std::size_t i = 0; i < initial->ux.size(); ++i) EXPECT_EQ(initial->ux[i], 0.0);
  ASSERT_EQ(s.networks.size(), 1u);
  EXPECT_EQ(s.networks[0].time, peak->time);
  EXPECT_GT(s.networks[0].particle_a.size(), h.bond_a.size() / 2);

  // Summary.
  const Summary& m = s.summary;
  EXPECT_GT(m.tensile_strength, 0.5e6);
  EXPECT_GT(m.strain_at_peak, 0.0);
  EXPECT_GT(m.elastic_modulus, 1e9);
  EXPECT_GT(m.broken_fraction_at_peak, 0.0);
  EXPECT_LT(m.broken_fraction_at_peak, 0.1);
  EXPECT_NEAR(m.achieved_porosity, 0.05, 0.005);
  EXPECT_NEAR(m.coordination_number, 2.0 * static_cast<double>(m.bonds) / static_cast<double>(m.particles), 1e-12);
  EXPECT_EQ(m.stop_reason, "softened");
  EXPECT_GT(m.steps, 1000);
  EXPECT_GT(m.wall_time, 0.0);
  const auto j = summary_to_json(m);
  for (const char* key : {"tensile_strength_mpa", "strain_at_peak_percent", "elastic_modulus_gpa",
                          "broken_fraction_at_peak", "particles", "bonds", "steps", "dt_s", "wall_s",
                          "elastic_modulus_boundary_gpa", "single_macro_crack", "macro_crack_tortuosity",
                          "macro_crack_height_range_mm"})
    EXPECT_TRUE(j.contains(key)) << key;

  // The gauge and the bottom row: both read the same elastic specimen as the boundary does,
  // within what the notched middle and the stress wave allow.
  EXPECT_GT(m.elastic_modulus_boundary, 1e9);
  EXPECT_NEAR(m.elastic_modulus / m.elastic_modulus_boundary, 1.0, 0.35);
  const CurvePoint& mid = s.curve[s.curve.size() / 4];
  EXPECT_GT(mid.gauge_strain, 0.0);
  EXPECT_GT(mid.stress_bottom, 0.0);
  // The crack: its bonds are broken bonds of the header, listed once, ascending.
  std::set<std::int32_t> broken;
  for (const auto& e : s.breaks) broken.insert(e.bond);
  EXPECT_EQ(j["macro_crack_bonds"].get<std::size_t>(), m.macro_crack_bonds.size());
  EXPECT_TRUE(std::is_sorted(m.macro_crack_bonds.begin(), m.macro_crack_bonds.end()));
  for (std::int32_t b : m.macro_crack_bonds) EXPECT_TRUE(broken.count(b)) << b;
  EXPECT_LE(m.macro_crack_bonds.size(), s.breaks.size());
}

TEST(TensionTest, SameSeedSameBits) {
  const Parameters p = small_dynamic();
  expect_identical(run(p), run(p));
}

TEST(TensionTest, ThreadCountDoesNotChangeTheBits) {
  Parameters p = small_dynamic();
  const test::MemorySink one = run(p);
  p.threads = 2;
  const test::MemorySink two = run(p);
  expect_identical(one, two);
}

// The summaries of `p` at time_step_safety 0.2 and at 0.1, which halves the DEM step.
std::pair<Summary, Summary> at_dt_and_half_dt(Parameters p) {
  p.time_step_safety = 0.2;
  const Summary a = run(p).summary;
  p.time_step_safety = 0.1;
  const Summary b = run(p).summary;
  EXPECT_NEAR(b.dt, 0.5 * a.dt, 1e-12 * a.dt);
  return {a, b};
}

TEST(TensionTest, HalvedTimeStepGivesTheSameStrength) {
  const double tol = test::reference()["tension"]["dt_halving_rel_tolerance"].get<double>();
  Parameters p = small_dynamic();
  for (std::int64_t seed : {1, 3}) {
    p.seed = seed;
    const auto [a, b] = at_dt_and_half_dt(p);
    EXPECT_NEAR(b.tensile_strength / a.tensile_strength, 1.0, tol) << "seed " << seed;
  }
}

TEST(TensionTest, HalvedTimeStepGivesTheSameWetStrength) {
  // The coupled run converges in dt too: the fluid sub-cycles on its own stable step, so
  // halving the DEM step changes how often the fluid is advanced and its forces applied.
  const double tol = test::reference()["tension"]["dt_halving_rel_tolerance"].get<double>();
  Parameters p = test::square_specimen(10, 2, small_dynamic());
  for (double saturation : {0.5, 1.0}) {
    p.saturation = saturation;
    const auto [a, b] = at_dt_and_half_dt(p);
    EXPECT_GT(a.dt_fluid, 0.0);
    EXPECT_NEAR(b.tensile_strength / a.tensile_strength, 1.0, tol) << "saturation " << saturation;
    // The saturated case cavitates (the convergence covers the phase change).
    if (saturation == 1.0) {
      EXPECT_GT(a.vapour_mass_max_rel, 0.0);
      EXPECT_GT(b.vapour_mass_max_rel, 0.0);
    }
  }
}

TEST(TensionTest, StopsAtMaxStrainWhenNotSoftening) {
  Parameters p = small_dynamic();
  p.max_strain_percent = 0.005;
  const test::MemorySink s = run(p);
  EXPECT_EQ(s.summary.stop_reason, "max_strain");
  EXPECT_GE(s.curve.back().strain, 0.005e-2);
  EXPECT_LT(s.curve.back().strain, 0.005e-2 + 2 * p.strain_rate_per_s * s.summary.dt);
}

TEST(TensionTest, CancelThrowsAndNeverFinishes) {
  const Parameters p = small_dynamic();
  std::atomic<bool> cancel{true};
  RunControl control;
  control.cancel = &cancel;
  test::MemorySink sink;
  EXPECT_THROW(run_tension_test(p, nullptr, sink, control), RunCancelled);
  EXPECT_FALSE(sink.finished);
}

TEST(TensionTest, ReportsProgress) {
  Parameters p = small_dynamic();
  int reports = 0;
  RunControl control;
  control.report_interval_s = 0.0;
  control.report = [&](const Progress& pr) {
    ++reports;
    EXPECT_GE(pr.fraction, 0.0);
    EXPECT_LE(pr.fraction, 1.0);
  };
  test::MemorySink sink;
  run_tension_test(p, nullptr, sink, control);
  EXPECT_GT(reports, 5);
}

TEST(TensionTest, GivenSpecimenOverridesGeneration) {
  Parameters p = small_dynamic();
  Parameters other = p;
  other.seed = 9;
  const Specimen given = generate_specimen(to_model(other).specimen);
  const test::MemorySink s = run(p, &given);
  EXPECT_EQ(s.header.x, given.x);
  EXPECT_EQ(s.header.radius, given.radius);
  EXPECT_DOUBLE_EQ(s.summary.achieved_porosity, void_fraction(given));
}

TEST(TensionTest, CsvExportedSpecimenRunsBitIdentically) {
  // `porodem specimen` then `porodem run --specimen` must reproduce `porodem run` exactly.
  const Parameters p = small_dynamic();
  const ModelParameters m = to_model(p);
  std::stringstream csv;
  write_specimen_csv(csv, generate_specimen(m.specimen));
  const Specimen back = read_specimen_csv(csv, m.specimen.width, m.specimen.height);
  expect_identical(run(p), run(p, &back));
}

TEST(TensionTest, WetRunCouplesThePoreFluid) {
  // Fully saturated small specimen, a short dynamic run: the fluid plugs in (totals in the
  // curve, pores in the snapshots), the sealed specimen keeps its liquid mass.
  Parameters p = test::square_specimen(10, 2, small_dynamic());
  p.saturation = 1.0;
  p.max_strain_percent = 0.004;
  const test::MemorySink s = run(p);
  ASSERT_TRUE(s.finished);
  EXPECT_GT(s.header.dt_fluid, 0.0);
  ASSERT_FALSE(s.curve.empty());
  const double p0 = p.initial_pressure_mpa * 1e6;
  // Starts at P0 everywhere; afterwards the pressure follows the pores (the fluid's own tests
  // check its physics), here only that the coupled values are carried through.
  EXPECT_NEAR(s.curve.front().mean_pressure, p0, 1e-9 * p0);
  for (const auto& c : s.curve) {
    EXPECT_TRUE(std::isfinite(c.mean_pressure));
    // Water in either phase is conserved; what is not liquid is vapour (no air here).
    const double water0 = s.curve.front().liquid_mass + s.curve.front().vapour_mass;
    EXPECT_NEAR(c.liquid_mass + c.vapour_mass, water0, 1e-9 * water0);
    EXPECT_NEAR(c.mean_liquid_fraction + c.vapour_fraction, 1.0, 1e-6);
  }
  EXPECT_NE(s.curve.back().mean_pressure, p0);
  const Snapshot* initial = s.find("initial");
  ASSERT_NE(initial, nullptr);
  EXPECT_FALSE(initial->fluid.pressure.empty());
  EXPECT_EQ(initial->fluid.pressure.size(), initial->fluid.pore_x.size());
  EXPECT_LT(std::fabs(s.summary.water_mass_drift_rel), 1e-9);
  EXPECT_GT(s.summary.mean_pressure_max, 0.0);
  EXPECT_GT(s.summary.time_fluid, 0.0);
}

TEST(TensionTest, CavitationOffReproducesTheModelWithoutPhaseChange) {
  // Curves recorded with the coupled model as it was before cavitation (the data file names
  // the commit), with the explicit fluid scheme it had then; cavitation off must give every
  // value bit for bit, through 45 remeshes.
  const auto ref = test::data_file("solver/cavitation_off_reference.json");
  for (const auto& r : ref["runs"]) {
    nlohmann::json j = ref["params"];
    j["saturation"] = r["saturation"];
    j["cavitation"] = "off";
    j["fluid_scheme"] = "explicit";
    const test::MemorySink s = run(parameters_from_json(j));
    ASSERT_EQ(s.curve.size(), r["stress"].size()) << "saturation " << r["saturation"];
    EXPECT_EQ(s.summary.remeshes, r["remeshes"].get<std::int64_t>());
    for (std::size_t k = 0; k < s.curve.size(); ++k) {
      ASSERT_EQ(s.curve[k].stress, r["stress"][k].get<double>()) << k;
      ASSERT_EQ(s.curve[k].mean_pressure, r["mean_pressure"][k].get<double>()) << k;
      ASSERT_EQ(s.curve[k].liquid_mass, r["liquid_mass"][k].get<double>()) << k;
    }
  }
}

TEST(TensionTest, ImplicitFluidAgreesWithTheExplicitReferenceAndIgnoresTheThreadCount) {
  // The saturated specimen of the cavitation reference: the implicit scheme (one step per
  // DEM step) against the explicit one (sub-steps of 2e-8 s); bench/fluid_scheme_guard.sh
  // does this on the default specimen.
  const double tol = test::reference()["tension"]["implicit_fluid_rel_tolerance"].get<double>();
  nlohmann::json j = test::data_file("solver/cavitation_off_reference.json")["params"];
  j["saturation"] = 1.0;
  j["fluid_scheme"] = "explicit";
  const test::MemorySink reference = run(parameters_from_json(j));
  j["fluid_scheme"] = "implicit";
  const test::MemorySink one = run(parameters_from_json(j));
  j["threads"] = 2;
  const test::MemorySink two = run(parameters_from_json(j));
  expect_identical(one, two);
  EXPECT_LT(one.summary.extra.at("fluid_steps").get<double>(),
            0.5 * reference.summary.extra.at("fluid_steps").get<double>());
  EXPECT_NEAR(one.summary.tensile_strength / reference.summary.tensile_strength, 1.0, tol);
  EXPECT_LT(std::fabs(one.summary.water_mass_drift_rel), 1e-12);
  EXPECT_GT(one.summary.vapour_mass_max_rel, 0.0);
}

TEST(TensionTest, SaturatedRunCavitatesAndHoldsAtTheVapourPressure) {
  // The same saturated specimen with cavitation on (the default): vapour forms, no pore goes
  // below p_cav, the water is conserved, and the suction no longer doubles the strength.
  const auto ref = test::data_file("solver/cavitation_off_reference.json");
  nlohmann::json j = ref["params"];
  j["saturation"] = 1.0;
  const test::MemorySink on = run(parameters_from_json(j));
  j["saturation"] = 0.0;
  const test::MemorySink dry = run(parameters_from_json(j));
  EXPECT_GT(on.summary.vapour_mass_max_rel, 0.0);
  EXPECT_GT(on.summary.cavitated_fraction_max, 0.0);
  EXPECT_LT(std::fabs(on.summary.water_mass_drift_rel), 1e-12);
  const double p_cav = 2339.19;
  EXPECT_GE(on.summary.extra["min_pore_pressure_mpa"].get<double>(), p_cav * 1e-6 * (1 - 1e-6));
  for (const auto& c : on.curve) EXPECT_GE(c.mean_pressure, p_cav * (1 - 1e-9));
  EXPECT_LT(on.summary.tensile_strength / dry.summary.tensile_strength, 1.3);
}

}  // namespace
}  // namespace porodem
