#include "flow/pore_mass_balance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <stdexcept>
#include <string>

#include "loop_threads.hpp"
#include "flow/monotone_root.hpp"
#include "flow/water_vapour.hpp"
#include "flow/two_layer_channel.hpp"

namespace porodem {

PhaseEos::PhaseEos(const PhaseModel& m)
    : liquid(m.liquid_eos, m.temperature), gas(kAir, m.temperature, EosBranch::vapour),
      vapour(kWater, m.temperature, EosBranch::vapour) {
  if (!m.cavitation) return;
  auto& c = cavitation;
  c.enabled = true;
  const double p_sat = saturation_pressure(m.temperature);
  c.pressure = cavitation_pressure(m.temperature, m.cavitation_pressure);
  if (!(c.pressure > liquid.min_pressure()))
    throw std::invalid_argument("cavitation pressure is below the liquid's tensile end (" +
                                std::to_string(liquid.min_pressure()) + " Pa)");
  c.gas_pressure = std::max(c.pressure, p_sat);
  c.liquid_density = liquid.density(c.pressure);
  c.vapour_density = vapour.density(c.gas_pressure);
  c.air_density = gas.density(c.gas_pressure);
  c.liquid_compliance = 1.0 / liquid.bulk_modulus(c.liquid_density);
}

void FluidCells::resize(std::size_t n) {
  volume.resize(n);
  water_mass.resize(n);
  air_mass.resize(n);
  water_mass_carry.resize(n, 0.0);
  air_mass_carry.resize(n, 0.0);
  liquid_fraction.resize(n);
  pressure.resize(n);
  liquid_density.resize(n);
  gas_density.resize(n);
  vapour_mass.resize(n, 0.0);
  compliance.resize(n, 0.0);
  held.resize(n, 0);
  held_pressure.resize(n, 0.0);
  held_liquid_fraction.resize(n, 1.0);
}

void FluidChannels::resize(std::size_t n) {
  cell_a.resize(n);
  cell_b.resize(n);
  length.resize(n);
  aperture.resize(n);
  liquid_flow.resize(n);
  gas_flow.resize(n);
  water_mass_flow.resize(n);
  air_mass_flow.resize(n);
  conductance.resize(n);
  liquid_conductance.resize(n);
  gas_conductance.resize(n);
  conductance_aperture.resize(n, std::numeric_limits<double>::quiet_NaN());
  conductance_alpha.resize(n, std::numeric_limits<double>::quiet_NaN());
}

void FluidChannels::index_cells(std::size_t cells) {
  cell_channel_start.assign(cells + 1, 0);
  for (std::size_t k = 0; k < size(); ++k) {
    ++cell_channel_start[static_cast<std::size_t>(cell_a[k]) + 1];
    ++cell_channel_start[static_cast<std::size_t>(cell_b[k]) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_channel_start[c + 1] += cell_channel_start[c];
  cell_channel.assign(static_cast<std::size_t>(cell_channel_start[cells]), 0);
  std::vector<std::int32_t> next(cell_channel_start.begin(), cell_channel_start.end() - 1);
  for (std::size_t k = 0; k < size(); ++k) {
    cell_channel[static_cast<std::size_t>(next[static_cast<std::size_t>(cell_a[k])]++)] = static_cast<std::int32_t>(k);
    cell_channel[static_cast<std::size_t>(next[static_cast<std::size_t>(cell_b[k])]++)] = static_cast<std::int32_t>(k);
  }
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// P on the branch, guarded at its ends: +inf at (or past) the dense end, the branch
// minimum below its light end.
template <class Branch>
void branch_pressure(const Branch& eos, double rho, double& p, double& dp) {
  if (rho >= eos.max_density()) {
    p = kInf;
    dp = kInf;
    return;
  }
  if (rho <= eos.min_density()) {
    p = eos.min_pressure();
    dp = 0;
    return;
  }
  eos.pressure_and_slope(rho, p, dp);
}

// 1 / K = 1 / (rho dP/drho). At the dense end (dP/drho = inf) the phase is rigid (0); at
// or below the light end the pressure is held at the branch minimum (dP/drho = 0): the phase
// is infinitely compliant there, so it sets no explicit step limit (not a zero one).
double branch_compliance(double rho, double dp) {
  if (!(rho > 0)) return 0.0;
  if (dp == kInf) return 0.0;
  return dp > 0 ? 1.0 / (rho * dp) : kInf;
}

// B23's bracket in alpha for masses mq (first) and mp (second) in v: the first phase below
// its densest, the second below its densest, the first above its lightest.
template <class First, class Second>
void b23_bracket(const First& first, const Second& second, double mq, double mp, double v,
                 double& lo, double& hi) {
  lo = mq / (first.max_density() * v);
  hi = 1.0 - mp / (second.max_density() * v);
  if (first.min_density() > 0) hi = std::min(hi, mq / (first.min_density() * v));
}

// B23's residual f(alpha) = P_first - P_second and its slope; +inf (-inf) where the first
// (second) phase is past its dense end.
template <class First, class Second>
void b23_residual(const First& first, const Second& second, double mq, double mp, double v,
                  double a, double& fv, double& dv) {
  double pq = 0, dq = 0, pp = 0, dpp = 0;
  const double rq = mq / (a * v), rp = mp / ((1.0 - a) * v);
  branch_pressure(first, rq, pq, dq);
  branch_pressure(second, rp, pp, dpp);
  if (pq == kInf) {
    fv = kInf;
    dv = -kInf;
    return;
  }
  if (pp == kInf) {
    fv = -kInf;
    dv = -kInf;
    return;
  }
  fv = pq - pp;
  dv = -dq * rq / a - dpp * rp / (1.0 - a);
}

// B23 + B10 for two phases on the branches `first` (the volume fraction alpha) and
// `second`: the liquid and air, or (all water evaporated) the vapour and air.
template <class First, class Second>
CellEquilibrium two_phase_state(const First& first, const Second& second, double mq, double mp,
                                double v, double alpha_guess) {
  CellEquilibrium s;
  if (!(v > 0)) {
    s.liquid_fraction = std::clamp(alpha_guess, 0.0, 1.0);
    return s;
  }
  double p = 0, dp = 0;
  if (mp <= 0 && mq <= 0) {
    s.liquid_fraction = std::clamp(alpha_guess, 0.0, 1.0);
    s.pressure = 0;
    s.liquid_density = 0;
    s.gas_density = 0;
    return s;
  }
  if (mp <= 0) {
    s.liquid_fraction = 1;
    s.liquid_density = mq / v;
    branch_pressure(first, std::min(s.liquid_density, first.max_density() * (1 - 1e-15)), p, dp);
    s.pressure = p;
    s.compliance = branch_compliance(s.liquid_density, dp);
    s.gas_density = 0;  // absent: the caller keeps its last value (never sent, see limiter)
    return s;
  }
  if (mq <= 0) {
    s.liquid_fraction = 0;
    s.gas_density = mp / v;
    branch_pressure(second, std::min(s.gas_density, second.max_density() * (1 - 1e-15)), p, dp);
    s.pressure = p;
    s.compliance = branch_compliance(s.gas_density, dp);
    s.liquid_density = 0;
    return s;
  }
  double lo = 0, hi = 0;
  b23_bracket(first, second, mq, mp, v, lo, hi);
  auto f = [&](double a, double& fv, double& dv) { b23_residual(first, second, mq, mp, v, a, fv, dv); };
  if (!(hi > lo)) {
    // Both phases compressed to their dense limits: no state fits the volume. Split the
    // volume in proportion to the phases' densest volumes and report the divergent pressure.
    const double vq = mq / first.max_density(), vp = mp / second.max_density();
    s.liquid_fraction = vq / (vq + vp);
    s.pressure = kInf;
    s.liquid_density = first.max_density();
    s.gas_density = second.max_density();
    return s;
  }
  // Relative resolution in alpha: P_q moves by K_q / alpha per unit alpha.
  const double tol = 2e-16 * lo;
  // Warm start: from the previous alpha a few plain Newton steps usually converge; any step
  // that leaves the bracket or fails to converge hands over to the safeguarded solver.
  double x = alpha_guess;
  bool done = false;
  int iterations = 0;
  if (x > lo && x < hi) {
    for (; iterations < 4 && !done; ++iterations) {
      double fv = 0, dv = 0;
      f(x, fv, dv);
      if (!std::isfinite(fv) || !(dv < 0)) break;
      const double next = x - fv / dv;
      if (!(next > lo && next < hi)) break;
      done = std::fabs(next - x) <= tol;
      x = next;
    }
  }
  if (!done) {
    const auto r = solve_monotone(f, lo, hi, alpha_guess, tol);
    x = r.x;
    iterations += r.iterations;
  }
  s.liquid_fraction = std::clamp(x, 0.0, 1.0);
  s.iterations = iterations;
  if (s.liquid_fraction == 1.0) {
    // A trace of gas (e.g. 1e-39 kg left by round-off) occupies no volume that alpha can
    // resolve: the liquid sets the pressure and the trace has the gas's density there (its
    // mass over zero volume would be infinite, and 0 * inf in a flow is NaN).
    s.liquid_density = mq / v;
    branch_pressure(first, std::min(s.liquid_density, first.max_density() * (1 - 1e-15)), p, dp);
    s.pressure = p;
    s.compliance = branch_compliance(s.liquid_density, dp);
    s.gas_density = p > second.min_pressure() && std::isfinite(p) ? second.density(p) : 0.0;
    return s;
  }
  s.liquid_density = mq / (s.liquid_fraction * v);
  s.gas_density = mp / ((1.0 - s.liquid_fraction) * v);
  branch_pressure(first, s.liquid_density, p, dp);
  s.pressure = p;
  double pg = 0, dg = 0;
  branch_pressure(second, s.gas_density, pg, dg);
  // Wood's mixture: the phases' compliances add by volume.
  const double aq = s.liquid_fraction, ap = 1.0 - s.liquid_fraction;
  s.compliance = (aq > 0 ? aq * branch_compliance(s.liquid_density, dp) : 0.0) +
                 (ap > 0 ? ap * branch_compliance(s.gas_density, dg) : 0.0);
  return s;
}

}  // namespace

// A sufficient test (pore_mass_balance.hpp): f clearly positive just above alpha_c.
bool equal_pressure_below_cavitation(const PhaseEos& eos, double mq, double mp, double v) {
  const double a = mq / (eos.cavitation.liquid_density * v) * (1.0 + 1e-11);
  double lo = 0, hi = 0;
  b23_bracket(eos.liquid, eos.gas, mq, mp, v, lo, hi);
  if (!(a > lo && a < hi && 1.0 - a >= 1e-6)) return false;
  double fv = 0, dv = 0;
  b23_residual(eos.liquid, eos.gas, mq, mp, v, a, fv, dv);
  return fv < kInf && fv > 1.0;
}

CellEquilibrium equal_pressure_state(const PhaseEos& eos, double mq, double mp, double v,
                                     double alpha_guess) {
  return two_phase_state(eos.liquid, eos.gas, mq, mp, v, alpha_guess);
}

CellEquilibrium cell_state(const PhaseEos& eos, double water, double air, double v,
                           double alpha_guess) {
  const Cavitation& cav = eos.cavitation;
  // A cavity with air: its equal-pressure state, a root solve, would only be compared with
  // p_cav, so the comparison is made without it where it is certain (bit-identical).
  const bool cavity = cav.enabled && v > 0 && water > 0 && air > 0 &&
                      equal_pressure_below_cavitation(eos, water, air, v);
  CellEquilibrium s;
  if (!cavity) {
    s = equal_pressure_state(eos, water, air, v, alpha_guess);
    if (!cav.enabled || !(v > 0) || !(water > 0) || s.pressure >= cav.pressure) return s;
  }
  const double rq = cav.liquid_density, rv = cav.vapour_density, ra = cav.air_density;
  const double vapour =
      std::max(0.0, (v - water / rq - air / ra) / (1.0 / rv - 1.0 / rq));
  if (vapour < water) {
    // Liquid and vapour at p_cav, air beside the vapour at the cavity's gas pressure.
    CellEquilibrium c;
    c.pressure = cav.pressure;
    c.vapour_mass = vapour;
    c.liquid_density = rq;
    c.liquid_fraction = std::clamp((water - vapour) / (rq * v), 0.0, 1.0);
    const double gas_volume = (1.0 - c.liquid_fraction) * v;
    c.gas_density = gas_volume > 0 ? (air + vapour) / gas_volume : rv;
    const double air_volume = std::min(air / ra, gas_volume);
    // The vapour volume counts as liquid (see the header).
    c.compliance = (v - air_volume) / v * cav.liquid_compliance +
                   (air_volume > 0 ? air_volume / v / eos.gas.bulk_modulus(ra) : 0.0);
    return c;
  }
  // All the water is vapour: a gas of vapour (the "first" phase) and air, below p_cav.
  CellEquilibrium g = two_phase_state(eos.vapour, eos.gas, water, air, v,
                                      air > 0 ? std::clamp(alpha_guess, 0.01, 0.99) : 1.0);
  g.vapour_mass = water;
  g.gas_density = (water + air) / v;
  g.liquid_density = rq;
  g.liquid_fraction = 0;
  g.compliance = cav.liquid_compliance;
  return g;
}

namespace {
// The two-layer conductances of channel k, recomputed only when its aperture or alpha_f
// has changed since they were last computed.
inline void refresh_conductance(const Viscosities& mu, const FluidCells& cells, FluidChannels& ch,
                                std::size_t k) {
  const std::int32_t a = ch.cell_a[k], b = ch.cell_b[k];
  const double alpha_f = 0.5 * (cells.liquid_fraction[a] + cells.liquid_fraction[b]);
  if (!(ch.conductance_aperture[k] == ch.aperture[k] && ch.conductance_alpha[k] == alpha_f)) {
    const auto c = two_layer_conductance(ch.aperture[k], alpha_f, mu.liquid, mu.gas);
    ch.liquid_conductance[k] = c.liquid;
    ch.gas_conductance[k] = c.gas;
    ch.conductance_aperture[k] = ch.aperture[k];
    ch.conductance_alpha[k] = alpha_f;
  }
  ch.conductance[k] = (ch.liquid_conductance[k] + ch.gas_conductance[k]) / ch.length[k];
}
}  // namespace

void channel_conductances(const Viscosities& mu, const FluidCells& cells, FluidChannels& ch, int threads) {
  const auto n = static_cast<std::int64_t>(ch.size());
  threads = loop_threads(threads, ch.size());
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::int64_t k = 0; k < n; ++k) refresh_conductance(mu, cells, ch, static_cast<std::size_t>(k));
}

void channel_flows(const Viscosities& mu, const FluidCells& cells, FluidChannels& ch, int threads,
                   Conductances conductances) {
  const auto n = static_cast<std::int64_t>(ch.size());
  threads = loop_threads(threads, ch.size());
  const bool refresh = conductances == Conductances::refresh;
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::int64_t k = 0; k < n; ++k) {
    if (refresh) refresh_conductance(mu, cells, ch, static_cast<std::size_t>(k));
    const std::int32_t a = ch.cell_a[k], b = ch.cell_b[k];
    const double cq = ch.liquid_conductance[k], cp = ch.gas_conductance[k];
    const double grad = (cells.pressure[a] - cells.pressure[b]) / ch.length[k];
    const double qq = cq * grad, qp = cp * grad;  // unit depth
    const std::int32_t up = grad >= 0 ? a : b;
    ch.liquid_flow[k] = qq;
    ch.gas_flow[k] = qp;
    const double liquid = cells.liquid_density[up] * qq, gas = cells.gas_density[up] * qp;
    const double vapour = cells.vapour_mass[up];
    if (vapour > 0) {
      // The gas layer carries the upstream cell's vapour and air in their proportion.
      const double share = vapour / (vapour + cells.air_mass[up]);
      ch.water_mass_flow[k] = liquid + gas * share;
      ch.air_mass_flow[k] = gas * (1.0 - share);
    } else {
      ch.water_mass_flow[k] = liquid;
      ch.air_mass_flow[k] = gas;
    }
  }
}

namespace {
inline void fold_carry(double& m, double& c, std::uint8_t held) {
  const double sum = m + c;
  c -= sum - m;
  m = sum;
  // A last-ulp negative cannot arise with the shaved factors; held cells are reset.
  if (!held && m + c < 0) {
    m = 0;
    c = 0;
  }
}
}  // namespace

namespace {
// Scale factor of step 2 for a cell holding `held` that would send out `out`: 1, or
// held / out shaved by a few ulps so that the sender cannot dip below zero through round-off.
inline double outflow_factor(double held, double out) {
  if (out <= held) return 1.0;
  return held > 0 ? (held / out) * (1.0 - 8 * std::numeric_limits<double>::epsilon()) : 0.0;
}
// Two-sum: hi + x = s + err exactly; err goes to the carry.
inline void add_compensated(double& hi, double& carry, double x) {
  const double sum = hi + x;
  const double bp = sum - hi;
  carry += (hi - (sum - bp)) + (x - bp);
  hi = sum;
}
}  // namespace

void update_masses(double dt, FluidCells& cells, const FluidChannels& ch, MassBalanceScratch& s,
                   int threads) {
  const std::size_t nc = cells.size(), n = ch.size();
  s.water_outflow_scale.resize(nc);
  s.air_outflow_scale.resize(nc);
  threads = loop_threads(threads, n);
  // One thread: the sweep over the channels (faster alone; the same result).
  const bool gather = threads > 1 && ch.cell_channel_start.size() == nc + 1;
  if (!gather) {
    s.water_outflow.assign(nc, 0.0);
    s.air_outflow.assign(nc, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      const double mq = ch.water_mass_flow[k] * dt, mp = ch.air_mass_flow[k] * dt;
      s.water_outflow[mq >= 0 ? ch.cell_a[k] : ch.cell_b[k]] += std::fabs(mq);
      s.air_outflow[mp >= 0 ? ch.cell_a[k] : ch.cell_b[k]] += std::fabs(mp);
    }
    // Held cells are reservoirs (reset right after): not limited.
    for (std::size_t i = 0; i < nc; ++i) {
      s.water_outflow_scale[i] = cells.held[i] ? 1.0 : outflow_factor(cells.water_mass[i], s.water_outflow[i]);
      s.air_outflow_scale[i] = cells.held[i] ? 1.0 : outflow_factor(cells.air_mass[i], s.air_outflow[i]);
    }
    for (std::size_t k = 0; k < n; ++k) {
      const std::int32_t a = ch.cell_a[k], b = ch.cell_b[k];
      double mq = ch.water_mass_flow[k] * dt, mp = ch.air_mass_flow[k] * dt;
      mq *= s.water_outflow_scale[mq >= 0 ? a : b];
      mp *= s.air_outflow_scale[mp >= 0 ? a : b];
      add_compensated(cells.water_mass[a], cells.water_mass_carry[a], -mq);
      add_compensated(cells.water_mass[b], cells.water_mass_carry[b], mq);
      add_compensated(cells.air_mass[a], cells.air_mass_carry[a], -mp);
      add_compensated(cells.air_mass[b], cells.air_mass_carry[b], mp);
    }
    for (std::size_t i = 0; i < nc; ++i) {
      // Fold the carry back in (fast two-sum keeps what does not fit).
      fold_carry(cells.water_mass[i], cells.water_mass_carry[i], cells.held[i]);
      fold_carry(cells.air_mass[i], cells.air_mass_carry[i], cells.held[i]);
    }
    return;
  }
  // The same sums gathered per cell over its channels in ascending order: every cell sees
  // the additions of the serial sweep above in the same order, so the result is identical.
  const auto cells_n = static_cast<std::int64_t>(nc);
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
#pragma omp for schedule(static)
    for (std::int64_t ci = 0; ci < cells_n; ++ci) {
      const auto i = static_cast<std::size_t>(ci);
      double out_q = 0, out_p = 0;
      for (auto j = ch.cell_channel_start[i]; j < ch.cell_channel_start[i + 1]; ++j) {
        const auto k = static_cast<std::size_t>(ch.cell_channel[static_cast<std::size_t>(j)]);
        const double mq = ch.water_mass_flow[k] * dt, mp = ch.air_mass_flow[k] * dt;
        if (static_cast<std::size_t>(mq >= 0 ? ch.cell_a[k] : ch.cell_b[k]) == i) out_q += std::fabs(mq);
        if (static_cast<std::size_t>(mp >= 0 ? ch.cell_a[k] : ch.cell_b[k]) == i) out_p += std::fabs(mp);
      }
      s.water_outflow_scale[i] = cells.held[i] ? 1.0 : outflow_factor(cells.water_mass[i], out_q);
      s.air_outflow_scale[i] = cells.held[i] ? 1.0 : outflow_factor(cells.air_mass[i], out_p);
    }
#pragma omp for schedule(static)
    for (std::int64_t ci = 0; ci < cells_n; ++ci) {
      const auto i = static_cast<std::size_t>(ci);
      for (auto j = ch.cell_channel_start[i]; j < ch.cell_channel_start[i + 1]; ++j) {
        const auto k = static_cast<std::size_t>(ch.cell_channel[static_cast<std::size_t>(j)]);
        const std::int32_t a = ch.cell_a[k], b = ch.cell_b[k];
        double mq = ch.water_mass_flow[k] * dt, mp = ch.air_mass_flow[k] * dt;
        mq *= s.water_outflow_scale[mq >= 0 ? a : b];
        mp *= s.air_outflow_scale[mp >= 0 ? a : b];
        const double sign = static_cast<std::size_t>(a) == i ? -1.0 : 1.0;
        add_compensated(cells.water_mass[i], cells.water_mass_carry[i], sign * mq);
        add_compensated(cells.air_mass[i], cells.air_mass_carry[i], sign * mp);
      }
      fold_carry(cells.water_mass[i], cells.water_mass_carry[i], cells.held[i]);
      fold_carry(cells.air_mass[i], cells.air_mass_carry[i], cells.held[i]);
    }
  }
}

void update_states(const PhaseEos& eos, FluidCells& cells, int threads) {
  const auto n = static_cast<std::int64_t>(cells.size());
  threads = loop_threads(threads, cells.size());
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::int64_t i = 0; i < n; ++i) {
    // A held cell's whole state is set by hold_pressures, which follows.
    if (cells.held[i]) continue;
    const double w = cells.water_mass[i], a = cells.air_mass[i], v = cells.volume[i];
    const auto s = cell_state(eos, w, a, v, cells.liquid_fraction[i]);
    cells.liquid_fraction[i] = s.liquid_fraction;
    cells.pressure[i] = s.pressure;
    cells.compliance[i] = s.compliance;
    cells.vapour_mass[i] = s.vapour_mass;
    if (s.liquid_density > 0) cells.liquid_density[i] = s.liquid_density;
    if (s.gas_density > 0) cells.gas_density[i] = s.gas_density;
  }
}

void hold_pressures(const PhaseEos& eos, FluidCells& cells, double& liquid_added, double& gas_added) {
  // The reservoirs share a few pressures (one per drained side, mostly P0): their phases'
  // densities and moduli, root solves, are computed once per pressure met in a row.
  double p_last = std::numeric_limits<double>::quiet_NaN(), rq = 0, rp = 0, kq = 0, kp = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (!cells.held[i]) continue;
    const double p = cells.held_pressure[i];
    if (!(p == p_last)) {
      p_last = p;
      rq = eos.liquid.density(p);
      rp = eos.gas.density(p);
      kq = eos.liquid.bulk_modulus(rq);
      kp = eos.gas.bulk_modulus(rp);
    }
    const double a = cells.held_liquid_fraction[i];
    cells.liquid_fraction[i] = a;
    const double mq = a * rq * cells.volume[i], mp = (1.0 - a) * rp * cells.volume[i];
    liquid_added += (mq - cells.water_mass[i]) - cells.water_mass_carry[i];
    gas_added += (mp - cells.air_mass[i]) - cells.air_mass_carry[i];
    cells.water_mass[i] = mq;
    cells.air_mass[i] = mp;
    cells.water_mass_carry[i] = 0;
    cells.air_mass_carry[i] = 0;
    cells.pressure[i] = p;
    cells.liquid_density[i] = rq;
    cells.gas_density[i] = rp;
    cells.vapour_mass[i] = 0;  // a reservoir above p_cav holds no vapour
    cells.compliance[i] = a / kq + (1.0 - a) / kp;
  }
}

double stability_limit(const FluidCells& cells, const FluidChannels& ch, MassBalanceScratch& s,
                       std::size_t* cell) {
  auto& sum = s.conductance_sum;
  sum.assign(cells.size(), 0.0);
  for (std::size_t k = 0; k < ch.size(); ++k) {
    sum[ch.cell_a[k]] += ch.conductance[k];
    sum[ch.cell_b[k]] += ch.conductance[k];
  }
  double dt = kInf;
  if (cell) *cell = cells.size();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells.held[i] || sum[i] <= 0 || !(cells.volume[i] > 0)) continue;
    const double d = cells.volume[i] * cells.compliance[i] / sum[i];
    if (cell && d < dt) *cell = i;
    dt = std::min(dt, d);
  }
  return dt;
}

}  // namespace porodem
