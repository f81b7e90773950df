#include "dem/leapfrog.hpp"

#include <algorithm>
#include <cstdint>

#include "dem/cundall_damping.hpp"

namespace porodem {

void gather_forces(const Interactions& c, ParticleState& p, int threads) {
  const auto n = static_cast<std::int64_t>(p.size());
  const std::int32_t* start = c.adj_start.data();
  const std::int32_t* adj = c.adj.data();
  const double* fxa = c.fxa.data();
  const double* fya = c.fya.data();
  const double* ta = c.ta.data();
  const double* tb = c.tb.data();
  double* fx = p.fx.data();
  double* fy = p.fy.data();
  double* tq = p.torque.data();
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::int64_t i = 0; i < n; ++i) {
    double sx = 0.0, sy = 0.0, st = 0.0;
    for (std::int32_t e = start[i]; e < start[i + 1]; ++e) {
      const std::int32_t entry = adj[e];
      const std::int32_t k = entry >> 1;
      if (entry & 1) {
        sx -= fxa[k];
        sy -= fya[k];
        st += tb[k];
      } else {
        sx += fxa[k];
        sy += fya[k];
        st += ta[k];
      }
    }
    fx[i] = sx;
    fy[i] = sy;
    tq[i] = st;
  }
}

double leapfrog_step(ParticleState& p, double dt, double alpha, int threads) {
  const auto n = static_cast<std::int64_t>(p.size());
  double* x = p.x.data();
  double* y = p.y.data();
  double* rot = p.rotation.data();
  double* vx = p.vx.data();
  double* vy = p.vy.data();
  double* w = p.spin.data();
  const double* fx = p.fx.data();
  const double* fy = p.fy.data();
  const double* tq = p.torque.data();
  const double* im = p.inv_mass.data();
  const double* ii = p.inv_inertia.data();
  const std::uint8_t* fix_x = p.fix_x.data();
  const std::uint8_t* fix_y = p.fix_y.data();
  const double* xb = p.x_built.data();
  const double* yb = p.y_built.data();
  double max_d2 = 0.0;
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1) reduction(max : max_d2)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!fix_x[i]) vx[i] += cundall_damped(fx[i], vx[i], alpha) * im[i] * dt;
    if (!fix_y[i]) vy[i] += cundall_damped(fy[i], vy[i], alpha) * im[i] * dt;
    w[i] += cundall_damped(tq[i], w[i], alpha) * ii[i] * dt;
    x[i] += vx[i] * dt;
    y[i] += vy[i] * dt;
    rot[i] += w[i] * dt;
    const double ddx = x[i] - xb[i], ddy = y[i] - yb[i];
    max_d2 = std::max(max_d2, ddx * ddx + ddy * ddy);
  }
  return max_d2;
}

}  // namespace porodem
