// Elastic wave speed through a bonded chain against the lattice value. A chain of equal
// spheres bonded to their neighbours (spacing d = 2R - U0, stiffness Kn = Ec R) carries long
// longitudinal waves at c = d sqrt(Kn / m). The end particle is given a velocity step v0;
// far from it the front is an Airy function centred on x = c t, where the velocity is
// exactly v0 / 3, so the time between the v0 / 3 crossings of two probes gives c.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/cohesive_contact.hpp"
#include "dem/dem_model.hpp"
#include "dem/time_step.hpp"
#include "solver/test_support.hpp"

namespace porodem {
namespace {

TEST(WaveSpeed, BondedChainMatchesLatticeValue) {
  const auto& ref = test::reference()["wave_speed"];
  const int n = ref["particles"].get<int>();
  const int probe_a = ref["probe_a"].get<int>(), probe_b = ref["probe_b"].get<int>();
  const double r = 0.7e-3, u0 = 0.1e-3, d = 2 * r - u0;
  Specimen s;
  s.width = n * d + 2 * r;
  s.height = 4 * r;
  for (int i = 0; i < n; ++i) {
    s.x.push_back(r + i * d);
    s.y.push_back(2 * r);
    s.radius.push_back(r);
    s.weak.push_back(0);
    s.role.push_back(0);
  }
  ContactParameters cp;
  cp.damping = 0.0;
  const BondTable bonds = find_bonds(s);
  ASSERT_EQ(bonds.size(), static_cast<std::size_t>(n - 1));
  DemModel dem(s, bonds, cp, 1);
  auto& p = dem.particles();
  for (int i = 0; i < n; ++i) p.fix_y[i] = 1;
  const double v0 = 1e-3;
  p.fix_x[0] = 1;
  p.vx[0] = -v0;  // pulls: tension wave, well below the bond strength
  const double dt = dem_time_step(p, cp.modulus, 0.2, 0.0);
  const double c = d * std::sqrt(normal_stiffness(cp.modulus, r, r) / p.mass[0]);
  double t_a = -1, t_b = -1;
  double prev_a = 0, prev_b = 0;
  const double level = -v0 / 3;
  for (long step = 0; step < 10000000 && t_b < 0; ++step) {
    dem.step(dt);
    // vx is the half-step velocity at t + dt/2; interpolate the crossing linearly.
    const double t = (static_cast<double>(step) + 0.5) * dt;
    const double va = p.vx[probe_a], vb = p.vx[probe_b];
    if (t_a < 0 && va <= level) t_a = t - dt * (va - level) / (va - prev_a);
    if (t_b < 0 && vb <= level) t_b = t - dt * (vb - level) / (vb - prev_b);
    prev_a = va;
    prev_b = vb;
  }
  ASSERT_GT(t_a, 0);
  ASSERT_GT(t_b, t_a);
  EXPECT_EQ(dem.broken_bonds(), 0);
  const double measured = (probe_b - probe_a) * d / (t_b - t_a);
  EXPECT_NEAR(measured / c, 1.0, ref["rel_tolerance"].get<double>())
      << "measured " << measured << " m/s, lattice " << c << " m/s";
}

}  // namespace
}  // namespace porodem
