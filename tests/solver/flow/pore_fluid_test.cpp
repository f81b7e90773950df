#include "flow/pore_fluid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "flow/darcy_permeability.hpp"
#include "flow/fluid_forces.hpp"
#include "flow/remesh.hpp"
#include "flow_test_support.hpp"

namespace porodem {
namespace {

const std::map<std::string, double>& ref() {
  static const auto r = test::read_values("pore_fluid_reference.txt");
  return r;
}

test::Packing packing(double size, std::uint64_t seed) {
  return test::lattice_packing(size, size, 1.2e-3, 0.62e-3, 0.85e-3, 0.15, seed);
}

struct Views {
  std::vector<double> vx, vy;
  ParticleView particles;
  explicit Views(const test::Packing& p) : vx(p.size(), 0.0), vy(p.size(), 0.0) {
    particles = {p.size(), p.x.data(), p.y.data(), p.radius.data(), vx.data(), vy.data()};
  }
};

TEST(FluidForces, UniformPressureGivesNoNetForceOnInteriorParticles) {
  const auto p = packing(8e-3, 4);
  const auto net = build_pore_network(p.x, p.y, p.radius);
  const ParticleCoordinates pc{p.x, p.y, p.radius};
  const double gauge = 1e4, t = 1.4e-3;
  std::vector<double> face(net.faces(), 0.0), edge(net.edges(), 0.0);
  for (std::size_t f = 0; f < net.faces(); ++f) face[f] = net.face_pore[f] >= 0 ? gauge : 0.0;
  for (std::size_t e = 0; e < net.edges(); ++e) {
    const bool l = face[net.edge_left[e]] != 0, r = net.edge_right[e] >= 0 && face[net.edge_right[e]] != 0;
    edge[e] = (l || r) ? gauge : 0.0;
  }
  std::vector<double> fx(p.size(), 0.0), fy(p.size(), 0.0), tz(p.size(), 0.0);
  add_pressure_forces(net, pc, face, edge, t, {fx, fy, tz});
  // Interior: every incident face is a pore and the particle is not on the hull.
  std::vector<std::uint8_t> interior(p.size(), 1);
  for (std::size_t e = 0; e < net.edges(); ++e)
    if (net.edge_right[e] < 0) interior[net.edge_a[e]] = interior[net.edge_b[e]] = 0;
  for (std::size_t f = 0; f < net.faces(); ++f)
    if (net.face_pore[f] < 0)
      for (auto v : {net.face_a[f], net.face_b[f], net.face_c[f]}) interior[v] = 0;
  int checked = 0;
  double boundary_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double scale = gauge * t * p.radius[i];
    if (!interior[i]) {
      boundary_max = std::max(boundary_max, std::hypot(fx[i], fy[i]) / scale);
      continue;
    }
    ++checked;
    EXPECT_NEAR(fx[i] / scale, 0.0, ref().at("uniform_force_tolerance")) << i;
    EXPECT_NEAR(fy[i] / scale, 0.0, ref().at("uniform_force_tolerance")) << i;
    EXPECT_NEAR(tz[i] / (scale * p.radius[i]), 0.0, ref().at("uniform_force_tolerance")) << i;
  }
  EXPECT_GT(checked, 10);
  // The boundary particles feel the pressure against the ambient P0: the check has teeth.
  EXPECT_GT(boundary_max, 0.1);
}

TEST(FluidForces, PressureForcesDoTheVirtualWorkOfThePores) {
  // Regression (saturated 50 mm run aborting at 0.0025 % strain): the pressure forces must be
  // the gradient of the fluid's energy, sum_k F_k . dx_k = t sum_p (P_p - P0) dV_p, or the
  // coupled DEM/fluid system has a growing mode. Checked against exact volumes at a small
  // random displacement (the difference is second order).
  auto p = packing(8e-3, 4);
  const auto net = build_pore_network(p.x, p.y, p.radius);
  PoreGeometry g0;
  compute_pore_geometry(net, {p.x, p.y, p.radius}, g0);
  test::Random rng(7);
  std::vector<double> gauge(net.pores());
  for (auto& v : gauge) v = rng.uniform(-1e6, 1e6);
  const double t = 1.4e-3;
  std::vector<double> fx(p.size(), 0.0), fy(p.size(), 0.0), tz(p.size(), 0.0);
  add_virtual_work_pressure_forces(g0, gauge, t, {fx, fy, tz});
  const double step = 1e-9;
  double work = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = step * rng.uniform(-1, 1), dy = step * rng.uniform(-1, 1);
    p.x[i] += dx;
    p.y[i] += dy;
    work += fx[i] * dx + fy[i] * dy;
  }
  PoreGeometry g1;
  compute_pore_geometry(net, {p.x, p.y, p.radius}, g1);
  double energy = 0, scale = 0;
  for (std::size_t q = 0; q < net.pores(); ++q) {
    energy += t * gauge[q] * (g1.volume[q] - g0.volume[q]);
    scale += t * std::fabs(gauge[q] * (g1.volume[q] - g0.volume[q]));
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_NEAR(work, energy, 1e-5 * scale);
}

TEST(FluidForces, SpecimenAtP0FeelsNothing) {
  const auto p = packing(6e-3, 5);
  Views v(p);
  FluidParameters fp;
  fp.saturation = 0.7;
  PoreFluid fluid(fp, p.width, p.height, 1.4e-3, v.particles, {});
  std::vector<double> fx(p.size(), 0.0), fy(p.size(), 0.0), tz(p.size(), 0.0);
  fluid.add_forces(v.particles, fx, fy, tz);
  // Round-off only: the equal-pressure solve leaves ~1e-5 Pa on a 1e5 Pa pore.
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double scale = fp.initial_pressure * 1.4e-3 * p.radius[i];
    EXPECT_NEAR(fx[i] / scale, 0.0, 1e-9);
    EXPECT_NEAR(fy[i] / scale, 0.0, 1e-9);
  }
}

// Sealed specimen on a square lattice (cocircular corners), particles jiggled about their
// lattice sites so that every advance re-triangulates and lattice squares flip diagonals
// back and forth: pores vanish and appear all the time while the pressures stay moderate.
void sealed_jiggle_run(double saturation, double jiggle, int advances, std::uint64_t seed) {
  auto p = test::square_packing(7, 7, 1.2e-3, 0.66e-3);
  const auto x0 = p.x, y0 = p.y;
  Views v(p);
  FluidParameters fp;
  fp.saturation = saturation;
  fp.remesh_distance = 0.5 * jiggle;
  test::Random rng(seed);
  auto jiggle_all = [&] {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] = x0[i] + jiggle * rng.uniform(-1, 1);
      p.y[i] = y0[i] + jiggle * rng.uniform(-1, 1);
    }
  };
  jiggle_all();
  PoreFluid fluid(fp, p.width, p.height, 1.4e-3, v.particles, {});
  const auto t0 = fluid.totals();
  const double tol = ref().at("mass_drift_tolerance");
  for (int k = 0; k < advances; ++k) {
    jiggle_all();
    fluid.advance(2e-7, v.particles, {});
    const auto t = fluid.totals();
    const auto st = fluid.statistics();
    if (saturation > 0) {
      ASSERT_NEAR(t.liquid_mass, t0.liquid_mass, tol * t0.liquid_mass) << "advance " << k;
    }
    if (saturation < 1) {
      ASSERT_NEAR(t.gas_mass, t0.gas_mass, tol * t0.gas_mass) << "advance " << k;
    }
    ASSERT_GE(st.min_phase_mass, 0.0) << "advance " << k;
    ASSERT_GE(st.min_liquid_fraction, 0.0) << "advance " << k;
    ASSERT_LE(st.max_liquid_fraction, 1.0) << "advance " << k;
    ASSERT_TRUE(std::isfinite(t.mean_pressure));
  }
  const auto st = fluid.statistics();
  EXPECT_GE(st.remeshes, ref().at("remeshes"));
  EXPECT_GT(st.remeshed_pores, st.remeshes);  // faces did change, many times over
  EXPECT_GE(st.fluid_steps, st.remeshes);
}

TEST(PoreFluid, SealedTwoPhaseMassIsConservedThroughRemeshes) {
  sealed_jiggle_run(0.5, 2e-7, static_cast<int>(ref().at("remeshes")), 1);
}

TEST(PoreFluid, SealedLiquidMassIsConservedThroughRemeshes) {
  sealed_jiggle_run(1.0, 2e-8, static_cast<int>(ref().at("remeshes")), 2);
}

TEST(Remesh, UnchangedFacesKeepTheirMasses) {
  // Square lattice: two different tiny perturbations triangulate many squares differently.
  auto p = test::square_packing(6, 6, 1.2e-3, 0.66e-3);
  const auto x0 = p.x, y0 = p.y;
  test::Random rng(9);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] = x0[i] + 1e-7 * rng.uniform(-1, 1);
    p.y[i] = y0[i] + 1e-7 * rng.uniform(-1, 1);
  }
  const auto a = build_pore_network(p.x, p.y, p.radius);
  std::vector<double> ml(a.pores()), mg(a.pores());
  for (std::size_t i = 0; i < a.pores(); ++i) {
    ml[i] = 1.0 + static_cast<double>(i);
    mg[i] = 0.5 * static_cast<double>(i);
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] = x0[i] + 1e-7 * rng.uniform(-1, 1);
    p.y[i] = y0[i] + 1e-7 * rng.uniform(-1, 1);
  }
  const auto b = build_pore_network(p.x, p.y, p.radius);
  const ParticleCoordinates pc{p.x, p.y, p.radius};
  PoreGeometry g;
  compute_pore_geometry(b, pc, g);
  std::vector<double> nl, ng;
  const auto rep = transfer_pore_masses(a, ml, mg, b, pc, g.volume, nl, ng);
  EXPECT_GT(rep.vanished, 0u);
  EXPECT_GT(rep.kept, a.pores() / 4);
  double sl = 0, sg = 0, tl = 0, tg = 0;
  for (double m : ml) sl += m;
  for (double m : mg) sg += m;
  for (double m : nl) tl += m;
  for (double m : ng) tg += m;
  EXPECT_NEAR(tl, sl, 1e-14 * sl);
  EXPECT_NEAR(tg, sg, 1e-14 * sg);
  std::map<std::uint64_t, double> old_mass;
  for (std::size_t i = 0; i < a.pores(); ++i) {
    const auto f = a.pore_face[i];
    old_mass[face_key(a.face_a[f], a.face_b[f], a.face_c[f])] = ml[i];
  }
  std::size_t same = 0;
  for (std::size_t i = 0; i < b.pores(); ++i) {
    const auto f = b.pore_face[i];
    auto it = old_mass.find(face_key(b.face_a[f], b.face_b[f], b.face_c[f]));
    if (it == old_mass.end()) continue;
    ++same;
    EXPECT_EQ(nl[i], it->second);
  }
  EXPECT_EQ(same, rep.kept);
}

double permeability(const test::Packing& p, double dp, double remesh_distance) {
  FluidParameters fp;
  fp.pressure_difference = dp;
  fp.remesh_distance = remesh_distance;
  const auto r = darcy_permeability(p.x, p.y, p.radius, p.width, p.height, 1.4e-3, fp);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.inlet_pores, 0);
  EXPECT_GT(r.outlet_pores, 0);
  return r.permeability;
}

TEST(Permeability, IndependentOfPressureDifferenceAndRemeshDistance) {
  const auto p = packing(8e-3, 6);
  const double tol = ref().at("permeability_relative_tolerance");
  const double k0 = permeability(p, 1e4, 5e-5);
  EXPECT_GT(k0, 1e-18);
  EXPECT_LT(k0, 1e-12);
  EXPECT_NEAR(permeability(p, 1e3, 5e-5), k0, tol * k0);
  EXPECT_NEAR(permeability(p, 1e5, 5e-5), k0, tol * k0);
  EXPECT_NEAR(permeability(p, 1e4, 1e-7), k0, tol * k0);
  EXPECT_NEAR(permeability(p, 1e4, 1e-2), k0, tol * k0);
}

}  // namespace
}  // namespace porodem
