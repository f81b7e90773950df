// Energy balance of the integrator and the contact law: a free bonded specimen with random
// initial velocities and spins. Without damping the total energy (translational and
// rotational kinetic, normal and shear elastic) stays constant; with Cundall damping (A7)
// it decays. Kinetic energy at full steps: v(t) = v(t - dt/2) + F(t) dt / (2 m).
#include <gtest/gtest.h>

#include <cmath>

#include "dem/dem_model.hpp"
#include "dem/time_step.hpp"
#include "model_parameters.hpp"
#include "parameters.hpp"
#include "solver/test_support.hpp"
#include "specimen/portable_random.hpp"

namespace porodem {
namespace {

double total_energy(const DemModel& dem, double dt) {
  const ParticleState& p = dem.particles();
  double e = dem.elastic_energy();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double vx = p.vx[i] + 0.5 * dt * p.fx[i] * p.inv_mass[i];
    const double vy = p.vy[i] + 0.5 * dt * p.fy[i] * p.inv_mass[i];
    const double w = p.spin[i] + 0.5 * dt * p.torque[i] * p.inv_inertia[i];
    e += 0.5 * p.mass[i] * (vx * vx + vy * vy) + 0.5 * p.inertia[i] * w * w;
  }
  return e;
}

struct EnergyRun {
  double e0 = 0, first = 0, last = 0, max_dev = 0;
  std::int64_t breaks = 0;
};

EnergyRun run(double damping, int steps) {
  Parameters prm = test::square_specimen(12, 0);
  prm.seed = 5;
  const ModelParameters m = to_model(prm);
  const Specimen s = generate_specimen(m.specimen);
  ContactParameters cp = m.contact;
  cp.damping = damping;
  DemModel dem(s, find_bonds(s), cp, 1);
  auto& p = dem.particles();
  PortableRandom rng(3);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = rng.uniform(-1e-3, 1e-3);
    p.vy[i] = rng.uniform(-1e-3, 1e-3);
    p.spin[i] = rng.uniform(-1.0, 1.0);
  }
  const double dt = dem_time_step(p, cp.modulus, m.loading.time_step_safety, 0.0);
  EnergyRun r;
  const int window = 500;
  for (int k = 0; k < steps; ++k) {
    dem.compute_forces(dt);
    const double e = total_energy(dem, dt);
    if (k == 0) r.e0 = e;
    if (k < window) r.first += e / window;
    if (k >= steps - window) r.last += e / window;
    r.max_dev = std::max(r.max_dev, std::fabs(e - r.e0));
    dem.advance(dt);
  }
  r.breaks = dem.broken_bonds();
  return r;
}

TEST(Energy, ConservedWithoutDamping) {
  const auto& ref = test::reference()["energy"];
  const int steps = ref["steps"].get<int>();
  const EnergyRun r = run(0.0, steps);
  ASSERT_GT(r.e0, 0);
  EXPECT_EQ(r.breaks, 0);
  EXPECT_LT(std::fabs(r.last - r.first) / r.e0, ref["drift_tolerance"].get<double>());
  // The leap-frog energy oscillates by O((omega dt)^2) around a constant without drifting.
  EXPECT_LT(r.max_dev / r.e0, 20 * ref["drift_tolerance"].get<double>());
}

TEST(Energy, DecaysWithCundallDamping) {
  const auto& ref = test::reference()["energy"];
  const EnergyRun r = run(0.08, ref["steps"].get<int>());
  EXPECT_LT(r.last, ref["damped_remaining_max"].get<double>() * r.e0);
  EXPECT_LT(r.last, r.first);
}

}  // namespace
}  // namespace porodem
