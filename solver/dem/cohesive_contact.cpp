#include "dem/cohesive_contact.hpp"

#include <algorithm>
#include <cmath>

#include "result_sink.hpp"

namespace porodem {

void add_bonds(Interactions& c, const Specimen& s, const BondTable& bonds,
               const ContactParameters& prm) {
  const std::size_t nb = bonds.size();
  c.bonds = nb;
  c.a = bonds.a;
  c.b = bonds.b;
  c.u0 = bonds.u0;
  c.state.assign(nb, kBonded);
  if (!bonds.broken.empty())
    for (std::size_t k = 0; k < nb; ++k)
      if (bonds.broken[k]) c.state[k] = kBroken;
  c.kn.resize(nb);
  c.ks.resize(nb);
  c.tensile_limit.resize(nb);
  c.shear_limit.resize(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    const double ra = s.radius[bonds.a[k]], rb = s.radius[bonds.b[k]];
    c.kn[k] = normal_stiffness(prm.modulus, ra, rb);
    c.ks[k] = shear_stiffness(prm.poisson_ratio, c.kn[k]);
    const bool weak = s.weak[bonds.a[k]] || s.weak[bonds.b[k]];
    const double rs = std::min(ra, rb);
    c.tensile_limit[k] = weak ? 0.0 : prm.tensile_strength * rs * rs;
    c.shear_limit[k] = weak ? 0.0 : prm.cohesion * rs * rs;
  }
  if (bonds.has_state()) c.fs = bonds.shear_force;
  else c.fs.assign(nb, 0.0);
  c.fn.assign(nb, 0.0);
  c.fxa.assign(nb, 0.0);
  c.fya.assign(nb, 0.0);
  c.ta.assign(nb, 0.0);
  c.tb.assign(nb, 0.0);
  c.broke.assign(nb, 0);
}

std::int64_t compute_contact_forces(const ParticleState& p, Interactions& c, double dt,
                                    double tan_mu, int threads) {
  const auto n = static_cast<std::int64_t>(c.size());
  std::int64_t breaks = 0;

#pragma omp parallel num_threads(threads) if (threads > 1) reduction(+ : breaks)
  {
  // The arrays as restrict pointers local to the (outlined) parallel region: shared ones
  // would be reloaded after every store, since a store through a double* might change them.
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict r = p.radius.data();
  const double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  const double* __restrict w = p.spin.data();
  const std::int32_t* __restrict ia = c.a.data();
  const std::int32_t* __restrict ib = c.b.data();
  std::uint8_t* __restrict state = c.state.data();
  const double* __restrict u0 = c.u0.data();
  const double* __restrict kn = c.kn.data();
  const double* __restrict ks = c.ks.data();
  const double* __restrict tl = c.tensile_limit.data();
  const double* __restrict sl = c.shear_limit.data();
  double* __restrict fs = c.fs.data();
  double* __restrict fn = c.fn.data();
  double* __restrict fxa = c.fxa.data();
  double* __restrict fya = c.fya.data();
  double* __restrict ta = c.ta.data();
  double* __restrict tb = c.tb.data();
  std::uint8_t* __restrict broke = c.broke.data();
#pragma omp for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) {
    const std::int32_t i = ia[k], j = ib[k];
    const double dx = x[j] - x[i], dy = y[j] - y[i];
    const double d = std::sqrt(dx * dx + dy * dy);
    const double u = r[i] + r[j] - d;
    const double du = u - u0[k];
    std::uint8_t st = state[k];
    if (st != kBonded && du <= 0.0) {
      // Apart (or touching less than U0): no force, and no shear memory survives.
      fs[k] = 0.0;
      fn[k] = 0.0;
      fxa[k] = 0.0;
      fya[k] = 0.0;
      ta[k] = 0.0;
      tb[k] = 0.0;
      continue;
    }
    const double inv_d = 1.0 / d;
    const double nx = dx * inv_d, ny = dy * inv_d;
    const double tx = -ny, ty = nx;
    const double la = r[i] - 0.5 * u, lb = r[j] - 0.5 * u;
    const double vt = (vx[j] - vx[i]) * tx + (vy[j] - vy[i]) * ty - w[i] * la - w[j] * lb;
    double f_s = fs[k] + ks[k] * vt * dt;
    double f_n = kn[k] * du;
    if (st == kBonded) {
      std::uint8_t mode = 0;
      if (f_n < -tl[k]) {
        mode = static_cast<std::uint8_t>(BreakMode::tension);
      } else if (std::fabs(f_s) > sl[k] + f_n * tan_mu) {
        mode = static_cast<std::uint8_t>(BreakMode::shear);
      }
      if (mode) {
        st = kBroken;
        state[k] = kBroken;
        broke[k] = mode;
        ++breaks;
      }
    }
    if (st != kBonded) {
      f_n = std::max(0.0, f_n);
      const double limit = f_n * tan_mu;
      if (std::fabs(f_s) > limit) f_s = std::copysign(limit, f_s);
    }
    fs[k] = f_s;
    fn[k] = f_n;
    fxa[k] = -f_n * nx + f_s * tx;
    fya[k] = -f_n * ny + f_s * ty;
    ta[k] = la * f_s;
    tb[k] = lb * f_s;
  }
  }
  return breaks;
}

}  // namespace porodem
