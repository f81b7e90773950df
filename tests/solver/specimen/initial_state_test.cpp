// The initial state (specimen/initial_state.hpp, docs/MODEL.md "Initial state"): the
// bonding stress is the one asked for, the relaxed residual field is self-equilibrated,
// the stored state round-trips through the CSV and reproduces the run, the relaxation is
// bounded, and the state reaches the permeability through B1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dem/cohesive_contact.hpp"
#include "dem/dem_model.hpp"
#include "dem/time_step.hpp"
#include "model_parameters.hpp"
#include "parameters.hpp"
#include "simulation.hpp"
#include "specimen/initial_state.hpp"
#include "specimen/specimen_csv.hpp"
#include "../test_support.hpp"

namespace porodem {
namespace {

Parameters small(double bonding_stress_mpa) {
  Parameters p;
  p.width_mm = 15;
  p.height_mm = 15;
  p.seed = 7;
  p.strain_rate_per_s = 1.0;
  p.curve_interval_strain_percent = 0.001;
  p.snapshot_interval_strain_percent = 1;
  if (bonding_stress_mpa > 0) {
    p.initial_state = "residual";
    p.bonding_stress_mpa = bonding_stress_mpa;
  }
  return p;
}

struct Bonded {
  Specimen specimen;
  InitialStateReport report;
  double dt = 0;
};

Bonded bonded(const Parameters& p) {
  const ModelParameters m = to_model(p);
  Bonded b;
  b.specimen = generate_specimen(m.specimen);
  b.dt = dem_time_step(make_particle_state(b.specimen, m.contact.density), m.contact.modulus,
                       m.loading.time_step_safety, 0);
  b.report = bond_specimen(b.specimen, m.initial_state, m.contact, b.dt, 1);
  return b;
}

TEST(InitialState, StressFreeBondsAtTheOverlap) {
  Bonded b = bonded(small(0));
  const BondTable overlap = find_bonds(b.specimen);
  EXPECT_EQ(b.specimen.bonds.u0, overlap.u0);
  EXPECT_FALSE(b.specimen.bonds.has_state());
  EXPECT_EQ(b.report.relaxation_steps, 0);
}

TEST(InitialState, BondsCarryTheBondingStressBeforeRelaxing) {
  const Parameters p = small(6);
  const ModelParameters m = to_model(p);
  const Specimen packed = generate_specimen(m.specimen);
  const BondTable at_bonding = find_bonds(packed);
  Bonded b = bonded(p);
  ASSERT_EQ(b.specimen.bonds.size(), at_bonding.size());
  // Fn = Kn (U - U0) at the bonding positions, as a mean of Fn / Rs^2 over all bonds.
  double mean = 0;
  for (std::size_t k = 0; k < at_bonding.size(); ++k) {
    const double ra = packed.radius[at_bonding.a[k]], rb = packed.radius[at_bonding.b[k]];
    const double rs = std::min(ra, rb);
    mean += normal_stiffness(m.contact.modulus, ra, rb) * (at_bonding.u0[k] - b.specimen.bonds.u0[k]) /
            (rs * rs);
  }
  mean /= static_cast<double>(at_bonding.size());
  EXPECT_NEAR(mean, 6e6, 1e-9 * 6e6);
  EXPECT_GT(b.report.bonding_scale, 0);
  EXPECT_LT(b.report.bonding_scale, 0.01);
}

TEST(InitialState, RelaxedFieldIsSelfEquilibrated) {
  Bonded b = bonded(small(6));
  const InitialStateReport& r = b.report;
  EXPECT_GT(r.relaxation_steps, 0);
  EXPECT_LT(r.kinetic_ratio, 1e-4);
  // A free body: the mean stress vanishes against the bonding stress, about half of the
  // bonds pull and half push, and the compressive ones carry a fraction of sigma_b.
  const ModelParameters m = to_model(small(6));
  DemModel dem(b.specimen, b.specimen.bonds, m.contact, 1);
  dem.compute_forces(b.dt);
  InitialStateReport at_rest;
  describe_initial_state(dem, b.specimen, m.specimen.thickness, at_rest);
  EXPECT_LT(std::fabs(at_rest.mean_stress), 0.02 * 6e6);
  EXPECT_GT(at_rest.tension_fraction, 0.25);
  EXPECT_LT(at_rest.tension_fraction, 0.75);
  EXPECT_GT(at_rest.mean_compressive_stress, 0.1 * 6e6);
  EXPECT_LT(at_rest.mean_compressive_stress, 6e6);
  // At rest: the unbalanced force on any bonded particle is small against its bond forces.
  const ParticleState& p = dem.particles();
  const Interactions& it = dem.interactions();
  double f_bond = 0;
  for (std::size_t k = 0; k < it.bonds; ++k) f_bond = std::max(f_bond, std::fabs(it.fn[k]));
  double f_net = 0;
  for (std::size_t i = 0; i < p.size(); ++i) f_net = std::max(f_net, std::hypot(p.fx[i], p.fy[i]));
  EXPECT_LT(f_net, 0.05 * f_bond);
}

TEST(InitialState, ZeroStrengthNotchBondsInTensionBreakWhileRelaxing) {
  Bonded b = bonded(small(6));
  EXPECT_GT(b.report.broken_bonds, 0);
  EXPECT_EQ(b.report.broken_strong_bonds, 0);
  for (std::size_t k = 0; k < b.specimen.bonds.size(); ++k) {
    if (b.specimen.bonds.broken[k]) {
      EXPECT_TRUE(b.specimen.weak[b.specimen.bonds.a[k]] || b.specimen.weak[b.specimen.bonds.b[k]]);
    }
  }
}

TEST(InitialState, CsvCarriesTheStateAndReproducesTheRun) {
  const Parameters p = small(6);
  test::MemorySink direct;
  const Summary s1 = run_tension_test(p, nullptr, direct, {});
  Bonded b = bonded(p);
  std::stringstream io;
  write_specimen_csv(io, b.specimen);
  EXPECT_NE(io.str().find("\na,b,u0,fs,broken\n"), std::string::npos);
  const Specimen read = read_specimen_csv(io, b.specimen.width, b.specimen.height);
  EXPECT_EQ(read.x, b.specimen.x);
  EXPECT_EQ(read.bonds.u0, b.specimen.bonds.u0);
  EXPECT_EQ(read.bonds.shear_force, b.specimen.bonds.shear_force);
  EXPECT_EQ(read.bonds.broken, b.specimen.bonds.broken);
  test::MemorySink from_csv;
  const Summary s2 = run_tension_test(p, &read, from_csv, {});
  EXPECT_EQ(s2.tensile_strength, s1.tensile_strength);
  EXPECT_EQ(s2.steps, s1.steps);
  ASSERT_EQ(from_csv.curve.size(), direct.curve.size());
  for (std::size_t k = 0; k < direct.curve.size(); ++k)
    EXPECT_EQ(from_csv.curve[k].stress, direct.curve[k].stress);
}

TEST(InitialState, CsvBondSectionErrorsNameTheLine) {
  const std::string particles =
      "x,y,r,weak,role\n0.001,0.001,0.0006,0,1\n0.002,0.001,0.0006,0,2\n0.003,0.001,0.0006,0,0\n";
  auto error_of = [&](const std::string& bonds) {
    std::istringstream in(particles + "a,b,u0,fs,broken\n" + bonds);
    try {
      read_specimen_csv(in, 0.01, 0.01);
    } catch (const SpecimenFormatError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of("0,1,1e-5,0,0\n1,2,1e-5,0,1\n"), "");
  EXPECT_NE(error_of("0,3,1e-5,0,0\n").find("line 6: bond particles"), std::string::npos);
  EXPECT_NE(error_of("1,0,1e-5,0,0\n").find("bond particles"), std::string::npos);
  EXPECT_NE(error_of("1,2,1e-5,0,0\n0,1,1e-5,0,0\n").find("line 7: bonds must be sorted"),
            std::string::npos);
  EXPECT_NE(error_of("0,1,1e-5,0,2\n").find("broken must be 0 or 1"), std::string::npos);
  EXPECT_NE(error_of("0,1,abc,0,0\n").find("u0 is not a number"), std::string::npos);
}

TEST(InitialState, RelaxationIsBoundedAndSaysSo) {
  Parameters p = small(6);
  p.relaxation_max_steps = 100;
  test::MemorySink sink;
  try {
    run_tension_test(p, nullptr, sink, {});
    FAIL() << "a relaxation cut at 100 steps must fail";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("relaxation_max_steps"), std::string::npos);
  }
}

TEST(InitialState, RelaxationCriterionConverges) {
  // Ten times stricter rest: f_t moves by far less than the seed scatter (about 5 %).
  Parameters p = small(6);
  test::MemorySink a, b;
  const double ft = run_tension_test(p, nullptr, a, {}).tensile_strength;
  p.relaxation_kinetic_fraction = 1e-5;
  const double ft_strict = run_tension_test(p, nullptr, b, {}).tensile_strength;
  EXPECT_NEAR(ft_strict, ft, 0.01 * ft);
}

TEST(InitialState, ResidualRunIsDeterministicAndThreadIndependent) {
  Parameters p = small(6);
  test::MemorySink a, b, c;
  const Summary s1 = run_tension_test(p, nullptr, a, {});
  const Summary s2 = run_tension_test(p, nullptr, b, {});
  p.threads = 2;
  const Summary s3 = run_tension_test(p, nullptr, c, {});
  EXPECT_EQ(s1.tensile_strength, s2.tensile_strength);
  EXPECT_EQ(s1.tensile_strength, s3.tensile_strength);
  EXPECT_EQ(a.header.x, c.header.x);
  EXPECT_EQ(a.header.bond_u0, c.header.bond_u0);
}

TEST(InitialState, BondingStressNarrowsTheS2SChannels) {
  // B1: a loaded S2S channel is narrower than h0, so the permeability falls with sigma_b.
  auto kappa = [](double sigma_b) {
    return run_permeability_test(test::square_specimen(8, 0, small(sigma_b)), {});
  };
  const auto free = kappa(0), loaded = kappa(20);
  EXPECT_TRUE(free.at("converged").get<bool>());
  EXPECT_TRUE(loaded.at("converged").get<bool>());
  EXPECT_EQ(free.at("initial_bonds_in_tension_fraction").get<double>(), 0.0);
  EXPECT_GT(loaded.at("initial_mean_compressive_contact_stress_mpa").get<double>(), 1.0);
  EXPECT_LT(loaded.at("permeability_m2").get<double>(), 0.8 * free.at("permeability_m2").get<double>());
}

TEST(InitialState, BondingStressNeedsTheResidualState) {
  Parameters p = small(0);
  p.bonding_stress_mpa = 5;  // on the stress-free state
  test::expect_parameter_error([&] { to_model(p); }, "bonding_stress_mpa");
}

TEST(InitialState, SaturatedRunOnAResidualSpecimenEndsAndConservesWater) {
  // The pore network is built on the relaxed positions, its S2S channels narrowed by the
  // residual contact forces (B1): the coupled run must go through as on a stress-free one.
  Parameters p = small(15.7);
  p.saturation = 1.0;
  test::MemorySink sink;
  const Summary s = run_tension_test(p, nullptr, sink, {});
  EXPECT_GT(s.tensile_strength, 0.5e6);
  EXPECT_LT(std::fabs(s.water_mass_drift_rel), 1e-12);
  EXPECT_GT(s.extra.at("initial_relaxation_steps").get<std::int64_t>(), 0);
}

TEST(Notch, SizeInParticles) {
  for (int n : {1, 3, 6}) {
    Parameters p = small(0);
    p.notch_particles = n;
    const Specimen s = generate_specimen(to_model(p).specimen);
    const NotchCount c = count_notch_particles(s);
    EXPECT_EQ(c.left, static_cast<std::size_t>(n));
    EXPECT_EQ(c.right, static_cast<std::size_t>(n));
  }
}

}  // namespace
}  // namespace porodem
