// Specimen generator (model-notes 1): void fraction, stress-free start, determinism, roles
// and notches.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "dem/dem_model.hpp"
#include "model_parameters.hpp"
#include "parameters.hpp"
#include "solver/test_support.hpp"
#include "specimen/specimen.hpp"

namespace porodem {
namespace {

SpecimenParameters small(double size_mm, std::uint64_t seed) {
  Parameters p = test::square_specimen(size_mm, std::min(2.5, 0.2 * size_mm));
  p.seed = static_cast<std::int64_t>(seed);
  return to_model(p).specimen;
}

TEST(SpecimenGenerator, VoidFractionWithinTolerance) {
  const auto& ref = test::reference()["void_fraction"];
  const double tol = ref["tolerance"].get<double>();
  for (double size : ref["sizes_mm"]) {
    for (std::uint64_t seed : ref["seeds"]) {
      const SpecimenParameters sp = small(size, seed);
      SpecimenReport rep;
      const Specimen s = generate_specimen(sp, &rep);
      EXPECT_NEAR(rep.void_fraction, sp.porosity, tol) << size << " mm, seed " << seed;
      EXPECT_DOUBLE_EQ(void_fraction(s), rep.void_fraction);
      EXPECT_NEAR(rep.radius_scale, 1.0, ref["radius_scale_tolerance"].get<double>());
      EXPECT_EQ(rep.particles, s.size());
      EXPECT_EQ(rep.bonds, find_bonds(s).size());
      EXPECT_GT(rep.coordination_number, 3.0);
      for (double r : s.radius) {
        EXPECT_GE(2 * r, sp.d_min * rep.radius_scale * (1 - 1e-12));
        EXPECT_LE(2 * r, sp.d_max * rep.radius_scale * (1 + 1e-12));
      }
    }
  }
}

TEST(SpecimenGenerator, ParticleCountNearTheDefaultSpecimen) {
  // The default 50 x 50 mm specimen has "about 1600" particles (paper section 3).
  SpecimenReport rep;
  generate_specimen(to_model(Parameters{}).specimen, &rep);
  EXPECT_GT(rep.particles, 1400u);
  EXPECT_LT(rep.particles, 1800u);
  EXPECT_NEAR(rep.void_fraction, 0.05, 0.005);
}

TEST(SpecimenGenerator, StartsStressFree) {
  const Specimen s = generate_specimen(small(15, 4));
  const BondTable bonds = find_bonds(s);
  ASSERT_GT(bonds.size(), 0u);
  ContactParameters cp;
  cp.damping = 0.0;
  DemModel dem(s, bonds, cp, 1);
  const double dt = 1e-8;
  for (int step = 0; step < 50; ++step) {
    dem.compute_forces(dt);
    for (std::size_t k = 0; k < dem.interactions().size(); ++k) {
      ASSERT_EQ(dem.interactions().fn[k], 0.0) << "interaction " << k << " step " << step;
      ASSERT_EQ(dem.interactions().fs[k], 0.0);
    }
    dem.advance(dt);
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(dem.particles().x[i], s.x[i]);
    EXPECT_EQ(dem.particles().y[i], s.y[i]);
  }
}

TEST(SpecimenGenerator, SameSeedSameBitsOtherSeedOtherPacking) {
  const Specimen a = generate_specimen(small(12, 7)), b = generate_specimen(small(12, 7));
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.y.data(), b.y.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.radius.data(), b.radius.data(), a.size() * sizeof(double)), 0);
  EXPECT_EQ(a.role, b.role);
  EXPECT_EQ(a.weak, b.weak);
  const Specimen c = generate_specimen(small(12, 8));
  EXPECT_TRUE(c.size() != a.size() || c.x != a.x);
}

TEST(SpecimenGenerator, RolesAndNotches) {
  const SpecimenParameters sp = to_model(Parameters{}).specimen;
  const Specimen s = generate_specimen(sp);
  std::size_t fixed = 0, bottom = 0, top = 0, weak = 0;
  std::size_t fixed_index = 0;
  double best = 1e9;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto role = static_cast<ParticleRole>(s.role[i]);
    if (role == ParticleRole::fixed) {
      ++fixed;
      fixed_index = i;
    }
    if (role == ParticleRole::bottom || role == ParticleRole::fixed) {
      ++bottom;
      EXPECT_LT(s.y[i], sp.d_max);
      best = std::min(best, std::fabs(s.x[i] - 0.5 * sp.width));
    }
    if (role == ParticleRole::top) {
      ++top;
      EXPECT_GT(s.y[i], sp.height - sp.d_max);
    }
    if (s.weak[i]) {
      ++weak;
      EXPECT_LE(std::fabs(s.y[i] - 0.5 * sp.height), 0.5 * sp.notch_height);
    }
  }
  // The default notch: 5 particles of the mid-height band each side, the ones nearest the edge.
  ASSERT_EQ(sp.notch_particles, 5);
  const NotchCount notch = count_notch_particles(s);
  EXPECT_EQ(notch.left, 5u);
  EXPECT_EQ(notch.right, 5u);
  double weak_reach[2] = {0, 0}, strong_reach[2] = {1e9, 1e9};  // distance from the own edge
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (std::fabs(s.y[i] - 0.5 * sp.height) > 0.5 * sp.notch_height) continue;
    const int side = s.x[i] < 0.5 * sp.width ? 0 : 1;
    const double d = side == 0 ? s.x[i] : sp.width - s.x[i];
    if (s.weak[i]) weak_reach[side] = std::max(weak_reach[side], d);
    else strong_reach[side] = std::min(strong_reach[side], d);
  }
  EXPECT_LE(weak_reach[0], strong_reach[0]);
  EXPECT_LE(weak_reach[1], strong_reach[1]);
  EXPECT_EQ(fixed, 1u);
  EXPECT_DOUBLE_EQ(std::fabs(s.x[fixed_index] - 0.5 * sp.width), best);
  // One row along a 50 mm edge of 1.0-1.8 mm spheres.
  EXPECT_GT(bottom, 25u);
  EXPECT_LT(bottom, 55u);
  EXPECT_GT(top, 25u);
  EXPECT_LT(top, 55u);
  EXPECT_EQ(weak, 10u);
}

}  // namespace
}  // namespace porodem
