#include "flow/pore_fluid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "flow/darcy_permeability.hpp"
#include "flow/fluid_forces.hpp"
#include "flow/liquid_eos.hpp"
#include "flow/remesh.hpp"
#include "flow/two_layer_channel.hpp"
#include "flow_test_support.hpp"

namespace porodem {
namespace {

// Moves every particle of `p` to its lattice position (x0, y0) plus up to 1e-7 m in x and y:
// on a square lattice each call triangulates many squares across the other diagonal.
void jiggle(test::Packing& p, const std::vector<double>& x0, const std::vector<double>& y0,
            test::Random& rng) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] = x0[i] + 1e-7 * rng.uniform(-1, 1);
    p.y[i] = y0[i] + 1e-7 * rng.uniform(-1, 1);
  }
}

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

TEST(FluidForces, PressureAtP0EverywhereGivesExactlyZeroForce) {
  // Gauge pressure: P = P0 in every pore loads nothing, not even by round-off (the ambient P0
  // also acts on the outside), and equal pressures drive no channel shear.
  const auto p = packing(8e-3, 4);
  const auto net = build_pore_network(p.x, p.y, p.radius);
  const ParticleCoordinates pc{p.x, p.y, p.radius};
  PoreGeometry g;
  compute_pore_geometry(net, pc, g);
  const double p0 = FluidParameters{}.initial_pressure, t = 1.4e-3, h = 1e-6;
  std::vector<double> gauge(net.pores()), shear(net.channel_edge.size());
  for (auto& v : gauge) v = p0 - p0;
  for (std::size_t k = 0; k < shear.size(); ++k) shear[k] = wall_shear_stress(h, p0 - p0, g.length[k]);
  std::vector<double> fx(p.size(), 0.0), fy(p.size(), 0.0), tz(p.size(), 0.0);
  add_virtual_work_pressure_forces(g, gauge, t, {fx, fy, tz});
  add_shear_forces(net, pc, g, shear, t, {fx, fy, tz});
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(fx[i], 0.0) << i;
    EXPECT_EQ(fy[i], 0.0) << i;
    EXPECT_EQ(tz[i], 0.0) << i;
  }
}

TEST(FluidForces, UniformGaugeGivesNoNetForceOrMomentOnTheSpecimen) {
  // A rigid translation or rotation of the whole specimen changes no pore's void, so the
  // virtual-work forces of a uniform gauge pressure sum to zero force and zero moment (about
  // any point), while each boundary particle alone feels the pressure against the ambient.
  const auto p = packing(8e-3, 4);
  const auto net = build_pore_network(p.x, p.y, p.radius);
  PoreGeometry g;
  compute_pore_geometry(net, {p.x, p.y, p.radius}, g);
  const double gauge = 1e4, t = 1.4e-3;
  const std::vector<double> pore_gauge(net.pores(), gauge);
  std::vector<double> fx(p.size(), 0.0), fy(p.size(), 0.0), tz(p.size(), 0.0);
  add_virtual_work_pressure_forces(g, pore_gauge, t, {fx, fy, tz});
  double sx = 0, sy = 0, moment = 0, force_scale = 0, moment_scale = 0, largest = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double f = std::hypot(fx[i], fy[i]);
    sx += fx[i];
    sy += fy[i];
    moment += p.x[i] * fy[i] - p.y[i] * fx[i] + tz[i];
    force_scale += f;
    moment_scale += std::hypot(p.x[i], p.y[i]) * f;
    largest = std::max(largest, f / (gauge * t * p.radius[i]));
  }
  // The check has teeth: individual particles carry forces of order P t r.
  EXPECT_GT(largest, 0.1);
  EXPECT_NEAR(sx / force_scale, 0.0, ref().at("uniform_force_tolerance"));
  EXPECT_NEAR(sy / force_scale, 0.0, ref().at("uniform_force_tolerance"));
  EXPECT_NEAR(moment / moment_scale, 0.0, ref().at("uniform_force_tolerance"));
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
void sealed_jiggle_run(double saturation, double jiggle, int advances, std::uint64_t seed,
                       FluidScheme scheme = FluidScheme::implicit_euler) {
  auto p = test::square_packing(7, 7, 1.2e-3, 0.66e-3);
  const auto x0 = p.x, y0 = p.y;
  Views v(p);
  FluidParameters fp;
  fp.saturation = saturation;
  fp.scheme = scheme;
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
      ASSERT_NEAR(t.water_mass, t0.water_mass, tol * t0.water_mass) << "advance " << k;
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
  // A vanished pore's masses stay in its neighbourhood: within one lattice spacing (the
  // fallback of remesh.hpp is not reached on this lattice; the bound holds where it is).
  EXPECT_LE(st.remesh_max_fallback_distance, 1.2e-3) << st.remesh_fallbacks << " fallbacks";
}

TEST(PoreFluid, SealedTwoPhaseMassIsConservedThroughRemeshes) {
  sealed_jiggle_run(0.5, 2e-7, static_cast<int>(ref().at("remeshes")), 1);
}

TEST(PoreFluid, SealedLiquidMassIsConservedThroughRemeshes) {
  sealed_jiggle_run(1.0, 2e-8, static_cast<int>(ref().at("remeshes")), 2);
}

TEST(PoreFluid, SealedMassIsConservedThroughRemeshesWithTheExplicitScheme) {
  sealed_jiggle_run(0.5, 2e-7, static_cast<int>(ref().at("remeshes")), 3, FluidScheme::explicit_euler);
  sealed_jiggle_run(1.0, 2e-8, static_cast<int>(ref().at("remeshes")), 4, FluidScheme::explicit_euler);
}

// The pore networks of `p` (a square lattice) before and after a remesh: `p` jiggled off its
// lattice, then once more.
std::pair<PoreNetwork, PoreNetwork> remeshed_networks(test::Packing& p) {
  const auto x0 = p.x, y0 = p.y;
  test::Random rng(9);
  jiggle(p, x0, y0, rng);
  PoreNetwork before = build_pore_network(p.x, p.y, p.radius);
  jiggle(p, x0, y0, rng);
  return {std::move(before), build_pore_network(p.x, p.y, p.radius)};
}

// The volumes of a network's pores on the particles `pc`.
std::vector<double> pore_volumes(const PoreNetwork& n, const ParticleCoordinates& pc) {
  PoreGeometry g;
  compute_pore_geometry(n, pc, g);
  return g.volume;
}

// The faces (face_key) of a network's pores.
std::set<std::uint64_t> pore_faces(const PoreNetwork& n) {
  std::set<std::uint64_t> faces;
  for (std::size_t i = 0; i < n.pores(); ++i) {
    const auto f = n.pore_face[i];
    faces.insert(face_key(n.face_a[f], n.face_b[f], n.face_c[f]));
  }
  return faces;
}

// The transfer kept every phase's total mass: the new masses (nl, ng) sum to the old (ml, mg).
void expect_masses_kept(const std::vector<double>& ml, const std::vector<double>& mg,
                        const std::vector<double>& nl, const std::vector<double>& ng, double rel_tol) {
  double sl = 0, sg = 0, tl = 0, tg = 0;
  for (double m : ml) sl += m;
  for (double m : mg) sg += m;
  for (double m : nl) tl += m;
  for (double m : ng) tg += m;
  EXPECT_NEAR(tl, sl, rel_tol * sl);
  EXPECT_NEAR(tg, sg, rel_tol * sg);
}

TEST(Remesh, UnchangedFacesKeepTheirMasses) {
  // Square lattice: two different tiny perturbations triangulate many squares differently.
  auto p = test::square_packing(6, 6, 1.2e-3, 0.66e-3);
  const auto [a, b] = remeshed_networks(p);
  std::vector<double> ml(a.pores()), mg(a.pores());
  for (std::size_t i = 0; i < a.pores(); ++i) {
    ml[i] = 1.0 + static_cast<double>(i);
    mg[i] = 0.5 * static_cast<double>(i);
  }
  const ParticleCoordinates pc{p.x, p.y, p.radius};
  const std::vector<double> old_volume = pore_volumes(a, pc), new_volume = pore_volumes(b, pc);
  std::vector<double> nl, ng;
  const auto rep = transfer_pore_masses(a, ml, mg, old_volume, b, pc, new_volume, nl, ng);
  EXPECT_GT(rep.vanished, 0u);
  EXPECT_GT(rep.kept, a.pores() / 4);
  expect_masses_kept(ml, mg, nl, ng, 1e-14);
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

TEST(Remesh, CavityWhoseVanishedPoresHeldNoMassIsRefilled) {
  // Regression (saturation 0.7 quasi-static runs, "fluid time step is not positive"): a
  // vanished old pore without void holds no mass; when it was the only one mapped to a new
  // cavity, the cavity counted as filled and kept zero masses of both phases (P = 0, zero
  // compliance, zero stable step). It must be refilled from its neighbours instead.
  auto p = test::square_packing(6, 6, 1.2e-3, 0.66e-3);
  const auto [a, b] = remeshed_networks(p);
  const auto new_faces = pore_faces(b);
  // Kept pores hold water and air; every vanished one is void-less (no mass).
  std::vector<double> ml(a.pores(), 0.0), mg(a.pores(), 0.0);
  std::size_t empty_vanished = 0;
  for (std::size_t i = 0; i < a.pores(); ++i) {
    const auto f = a.pore_face[i];
    if (new_faces.count(face_key(a.face_a[f], a.face_b[f], a.face_c[f]))) {
      ml[i] = 1e-4 * (1.0 + 0.01 * static_cast<double>(i));
      mg[i] = 1e-7 * (1.0 + 0.02 * static_cast<double>(i));
    } else {
      ++empty_vanished;
    }
  }
  ASSERT_GT(empty_vanished, 0u);
  const ParticleCoordinates pc{p.x, p.y, p.radius};
  const std::vector<double> old_volume = pore_volumes(a, pc), new_volume = pore_volumes(b, pc);
  std::vector<double> nl, ng;
  const auto rep = transfer_pore_masses(a, ml, mg, old_volume, b, pc, new_volume, nl, ng);
  ASSERT_GT(rep.created, 0u);
  EXPECT_GT(rep.refilled, 0u);
  expect_masses_kept(ml, mg, nl, ng, 1e-14);
  for (std::size_t i = 0; i < b.pores(); ++i) {
    if (!(new_volume[i] > 0)) continue;
    EXPECT_GT(nl[i], 0.0) << "new pore " << i << " left without liquid";
    EXPECT_GT(ng[i], 0.0) << "new pore " << i << " left without gas";
  }
}

TEST(Remesh, CavityThatLostVoidPoolsUntilItHoldsWhatItReceivedAtTheOldDensity) {
  // Regression (saturation 0.7 quasi-static runs, seeds 1 and 2, "fluid time step is not
  // positive"): void that the trimmed boundary layer gave and took back vanished with its
  // mass into a cavity of one void-less pore; pooled with two small neighbours only, the
  // water reached ~2000 kg/m3, past the EOS dense limit (P = inf, zero stable step). The
  // receiving pool must grow until the mass fits at (about) the density it had.
  auto p = test::square_packing(14, 14, 1.2e-3, 0.66e-3);
  const auto [a, b] = remeshed_networks(p);
  const ParticleCoordinates pc{p.x, p.y, p.radius};
  const std::vector<double> before_volume = pore_volumes(a, pc), new_volume = pore_volumes(b, pc);
  const auto new_faces = pore_faces(b);
  double mean = 0;
  for (double v : before_volume) mean += v;
  mean /= static_cast<double>(before_volume.size());
  // Every pore at rho_l = 1000, rho_g = 1.2 kg/m3 (saturation 0.7); one vanished pore had
  // three mean pores more void than the new network has room for.
  std::vector<double> old_volume(before_volume), ml(a.pores()), mg(a.pores());
  bool enlarged = false;
  for (std::size_t i = 0; i < a.pores(); ++i) {
    const auto f = a.pore_face[i];
    if (!enlarged && !new_faces.count(face_key(a.face_a[f], a.face_b[f], a.face_c[f])) &&
        old_volume[i] > 0) {
      old_volume[i] += 3 * mean;
      enlarged = true;
    }
    ml[i] = 0.7 * 1000.0 * old_volume[i];
    mg[i] = 0.3 * 1.2 * old_volume[i];
  }
  ASSERT_TRUE(enlarged);
  std::vector<double> nl, ng;
  const auto rep = transfer_pore_masses(a, ml, mg, old_volume, b, pc, new_volume, nl, ng);
  EXPECT_GT(rep.refilled, 0u);
  expect_masses_kept(ml, mg, nl, ng, 1e-12);
  for (std::size_t i = 0; i < b.pores(); ++i) {
    EXPECT_GE(nl[i], 0.0);
    EXPECT_GE(ng[i], 0.0);
    if (!(new_volume[i] > 0)) continue;
    EXPECT_LE(nl[i] / new_volume[i], 1.02 * 700.0) << "new pore " << i << " overfilled";
  }
}

TEST(Remesh, KeptPoreWhoseVoidShrankPoolsWhatItHeldAtTheOldDensity) {
  // Regression (compression, saturation 0.5, quasi-static, seed 3: "the fluid cannot advance
  // ... at inf Pa"): at a remesh that changed no face, one kept pore's void, re-evaluated
  // exactly, was a third smaller than the volume its masses had filled; keeping its masses
  // put its water at 1510 kg/m3, past the EOS dense limit (P = inf, zero stable step). Like a
  // cavity that lost void, it must pool with its neighbours until the masses fit.
  auto p = test::square_packing(14, 14, 1.2e-3, 0.66e-3);
  const auto [a, b] = remeshed_networks(p);
  const ParticleCoordinates pc{p.x, p.y, p.radius};
  const std::vector<double> new_volume = pore_volumes(b, pc);
  // The new network's own pores as the old ones (every face kept), each full of water at
  // 1000 kg/m3 with a trace of air, one of them in 1.5 times the void it has now.
  std::vector<double> old_volume(new_volume), ml(b.pores()), mg(b.pores());
  std::size_t shrunk = b.pores();
  for (std::size_t i = 0; i < b.pores() && shrunk == b.pores(); ++i)
    if (new_volume[i] > 0) shrunk = i;
  ASSERT_LT(shrunk, b.pores());
  old_volume[shrunk] *= 1.5;
  for (std::size_t i = 0; i < b.pores(); ++i) {
    ml[i] = 1000.0 * old_volume[i];
    mg[i] = 1e-3 * old_volume[i];
  }
  // Without a density bound (as before the fix) the pore keeps 1500 kg/m3 of water.
  std::vector<double> nl, ng;
  transfer_pore_masses(b, ml, mg, old_volume, b, pc, new_volume, nl, ng);
  EXPECT_DOUBLE_EQ(nl[shrunk] / new_volume[shrunk], 1500.0);
  // The water at 1 GPa (Peng-Robinson, 293.15 K) bounds it.
  const double max_density = LiquidEos(LiquidEosKind::peng_robinson, 293.15).density(kKeptPoreMaxPressure);
  EXPECT_GT(max_density, 1000.0);
  EXPECT_LT(max_density, 1500.0);
  const auto rep = transfer_pore_masses(b, ml, mg, old_volume, b, pc, new_volume, nl, ng, max_density);
  EXPECT_EQ(rep.squeezed, 1u);
  EXPECT_EQ(rep.kept, b.pores());
  EXPECT_EQ(rep.vanished, 0u);
  EXPECT_GT(rep.refilled, 0u);
  expect_masses_kept(ml, mg, nl, ng, 1e-12);
  for (std::size_t i = 0; i < b.pores(); ++i) {
    EXPECT_GE(nl[i], 0.0);
    if (!(new_volume[i] > 0)) continue;
    EXPECT_LE(nl[i] / new_volume[i], 1.02 * 1000.0) << "new pore " << i << " overfilled";
  }
}

double permeability(const test::Packing& p, double dp, double remesh_distance,
                    FluidScheme scheme = FluidScheme::implicit_euler) {
  FluidParameters fp;
  fp.scheme = scheme;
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

TEST(Permeability, ImplicitSchemeGivesTheExplicitOne) {
  // Steady Darcy flow: both schemes reach the same steady state (the implicit one in steps
  // of implicit_step_ratio explicit limits).
  const auto p = packing(8e-3, 6);
  const double explicit_k = permeability(p, 1e4, 5e-5, FluidScheme::explicit_euler);
  EXPECT_NEAR(permeability(p, 1e4, 5e-5, FluidScheme::implicit_euler), explicit_k,
              ref().at("permeability_relative_tolerance") * explicit_k);
}

}  // namespace
}  // namespace porodem
