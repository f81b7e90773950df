// Cost of the pore fluid on the default specimen (50 x 50 mm, about 1600 particles):
// construction, a fluid sub-step, an advance() without and with an exact geometry
// evaluation, and a remesh. Usage:
//   fluid_step_bench [saturation=1] [min_cell_volume_fraction=0.1] [threads=1] [scheme=explicit]
// (scheme: explicit | implicit; the sub-step figure is the explicit one either way).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "flow/pore_fluid.hpp"
#include "specimen/specimen.hpp"

using namespace porodem;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

int main(int argc, char** argv) {
  FluidParameters fp;
  fp.enabled = true;
  fp.saturation = argc > 1 ? std::atof(argv[1]) : 1.0;
  fp.min_cell_volume_fraction = argc > 2 ? std::atof(argv[2]) : 0.1;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 1;
  const std::string scheme = argc > 4 ? argv[4] : "explicit";
  fp.scheme = scheme == "implicit" ? FluidScheme::implicit_euler : FluidScheme::explicit_euler;
  const SpecimenParameters sp;
  const Specimen s = generate_specimen(sp);
  const BondTable bonds = find_bonds(s);
  std::vector<std::uint8_t> state(bonds.size(), 1);
  std::vector<double> fn(bonds.size(), 0.0);
  const InteractionView iv{bonds.size(), bonds.a.data(), bonds.b.data(), fn.data(), state.data(), 1};
  std::vector<double> x = s.x, y = s.y, vx(s.size(), 0.0), vy(s.size(), 0.0);
  const ParticleView pv{s.size(), x.data(), y.data(), s.radius.data(), vx.data(), vy.data()};

  auto t0 = Clock::now();
  PoreFluid fluid(fp, sp.width, sp.height, sp.thickness, pv, iv);
  const double construct = since(t0);
  fluid.set_threads(threads);
  std::printf("threads %d  scheme %s\n", threads, scheme.c_str());
  const auto s0 = fluid.statistics();
  const double dt = fluid.stable_time_step();
  std::printf("particles %zu  pores %lld  cells %lld  channels %lld  construct %.1f ms\n", s.size(),
              static_cast<long long>(s0.pores), static_cast<long long>(s0.cells),
              static_cast<long long>(s0.channels), 1e3 * construct);
  std::printf("stable fluid step (safety %.2f): %.3e s\n", fp.time_step_safety, dt);

  int n = 500;
  t0 = Clock::now();
  for (int i = 0; i < n; ++i) fluid.advance(dt, pv, iv);
  std::printf("advance, one sub-step, first-order geometry: %.1f us\n", 1e6 * since(t0) / n);

  auto a = fluid.statistics();
  t0 = Clock::now();
  fluid.advance(2000 * dt, pv, iv);
  const double span = since(t0);
  auto b = fluid.statistics();
  std::printf("fluid sub-step: %.1f us\n", 1e6 * span / static_cast<double>(b.fluid_steps - a.fluid_steps));

  // Stretch by 2e-4 per call (0.2 um between neighbours 1 mm apart, above the 0.1 um of
  // geometry_update_distance): every advance re-evaluates the exact geometry.
  a = fluid.statistics();
  n = 50;
  t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < s.size(); ++k) y[k] = s.y[k] * (1 + 2e-4 * (i + 1));
    fluid.advance(dt, pv, iv);
  }
  b = fluid.statistics();
  std::printf("advance with exact geometry: %.2f ms (%lld exact evaluations)\n", 1e3 * since(t0) / n,
              static_cast<long long>(b.geometry_evaluations - a.geometry_evaluations));

  // Shift by more than the remesh distance: every advance re-triangulates.
  a = fluid.statistics();
  n = 20;
  t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < s.size(); ++k) x[k] = s.x[k] + ((i % 2) ? 1.2 * fp.remesh_distance : 0.0);
    fluid.advance(dt, pv, iv);
  }
  b = fluid.statistics();
  std::printf("advance with remesh: %.2f ms (%lld remeshes)\n", 1e3 * since(t0) / n,
              static_cast<long long>(b.remeshes - a.remeshes));
  return 0;
}
