#include "flow/peng_robinson.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "flow/monotone_root.hpp"

namespace porodem {
namespace {

// Stationary points of B10 in V: dP/dV = 0 on (b, inf). Scanned on a logarithmic grid in
// V - b and refined by bisection; returns the smallest and the largest (or NaN if none).
struct Stationary {
  double first = std::numeric_limits<double>::quiet_NaN();
  double last = std::numeric_limits<double>::quiet_NaN();
};

template <class D>
Stationary stationary_points(double b, D&& dpdv) {
  Stationary s;
  const int n = 4000;
  const double lo = std::log(1e-9 * b), hi = std::log(1e6 * b);
  double v_prev = b + std::exp(lo), d_prev = dpdv(v_prev);
  for (int i = 1; i <= n; ++i) {
    const double v = b + std::exp(lo + (hi - lo) * i / n);
    const double d = dpdv(v);
    if ((d > 0) != (d_prev > 0)) {
      double l = v_prev, r = v;
      for (int k = 0; k < 200 && r - l > 1e-15 * r; ++k) {
        const double m = 0.5 * (l + r);
        if ((dpdv(m) > 0) == (d_prev > 0)) l = m; else r = m;
      }
      const double root = 0.5 * (l + r);
      if (std::isnan(s.first)) s.first = root;
      s.last = root;
    }
    v_prev = v;
    d_prev = d;
  }
  return s;
}

}  // namespace

PengRobinson::PengRobinson(const FluidComponent& c, double temperature, EosBranch branch)
    : temperature_(temperature), molar_mass_(c.molar_mass), shift_(c.volume_shift) {
  if (!(temperature > 0) || !(c.critical_temperature > 0) || !(c.critical_pressure > 0) ||
      !(c.molar_mass > 0))
    throw std::invalid_argument("PengRobinson: temperature and critical constants must be > 0");
  const double R = kGasConstant, tc = c.critical_temperature, pc = c.critical_pressure;
  const double w = c.acentric_factor;
  const double n = 0.37464 + 1.54226 * w - 0.26992 * w * w;           // B12
  const double sq = 1.0 - std::sqrt(temperature / tc);
  const double beta = std::pow(1.0 + c.c1 * sq + c.c2 * sq * sq + c.c3 * sq * sq * sq, 2);  // B16
  const double a_c = 0.457247 * R * R * tc * tc / pc;                 // B14
  a_ = a_c * beta * std::pow(1.0 + n * sq, 2);                         // B11, B13
  b_ = 0.07780 * R * tc / pc;                                          // B15
  // True volume W / rho = V + s must stay positive as V -> b.
  if (!(b_ + shift_ > 0))
    throw std::invalid_argument("PengRobinson: volume shift s must exceed -b");
  rho_max_ = molar_mass_ / (b_ + shift_);

  const auto st = stationary_points(b_, [this](double v) { return dpressure_dvolume(v); });
  if (std::isnan(st.first)) {
    // Supercritical: one branch over all of (b, inf).
    rho_min_ = 0;
    p_min_ = 0;
  } else if (branch == EosBranch::liquid) {
    // Liquid branch ends at the first stationary point (P minimum, the spinodal).
    rho_min_ = molar_mass_ / (st.first + shift_);
    p_min_ = pressure_of_volume(st.first);
  } else {
    // Vapour branch: from the last stationary point (P maximum) to V -> inf; represent it by
    // its dense end so that density() brackets the right root.
    rho_max_ = molar_mass_ / (st.last + shift_);
    rho_min_ = 0;
    p_min_ = 0;
  }
}

double PengRobinson::pressure_of_volume(double v) const {
  const double R = kGasConstant;
  return R * temperature_ / (v - b_) - a_ / (v * v + 2.0 * b_ * v - b_ * b_);
}

double PengRobinson::dpressure_dvolume(double v) const {
  const double R = kGasConstant;
  const double q = v * v + 2.0 * b_ * v - b_ * b_;
  return -R * temperature_ / ((v - b_) * (v - b_)) + a_ * (2.0 * v + 2.0 * b_) / (q * q);
}

double PengRobinson::pressure(double density) const {
  return pressure_of_volume(molar_mass_ / density - shift_);
}

void PengRobinson::pressure_and_slope(double density, double& p, double& dp_drho) const {
  const double R = kGasConstant;
  const double v = molar_mass_ / density - shift_;
  const double q = v * v + 2.0 * b_ * v - b_ * b_;
  const double vb = v - b_;
  p = R * temperature_ / vb - a_ / q;
  const double dpdv = -R * temperature_ / (vb * vb) + a_ * (2.0 * v + 2.0 * b_) / (q * q);
  dp_drho = -dpdv * molar_mass_ / (density * density);
}

double PengRobinson::bulk_modulus(double density) const {
  double p = 0, s = 0;
  pressure_and_slope(density, p, s);
  return density * s;
}

double PengRobinson::density(double p_target) const {
  if (!std::isfinite(p_target)) throw std::domain_error("PengRobinson::density: pressure not finite");
  if (!(p_target > p_min_))
    throw std::domain_error("PengRobinson::density: pressure below the lowest pressure of the branch");
  // Bracket in density: P rises from p_min at rho_min to +inf at rho_max (or to the vapour
  // branch's maximum pressure, checked below).
  double lo = rho_min_ > 0 ? rho_min_ : 0.0;
  double hi = rho_max_;
  if (lo == 0) {
    // Near zero density P ~ rho R T / W: start from an ideal-gas bracket.
    lo = std::min(1e-300 + p_target * molar_mass_ / (kGasConstant * temperature_) * 1e-3, 0.5 * hi);
  }
  // Keep hi strictly inside the branch (P diverges or is stationary there).
  hi = hi * (1.0 - 1e-14);
  if (pressure(hi) < p_target)
    throw std::domain_error("PengRobinson::density: pressure above the highest pressure of the branch");
  auto f = [&](double rho, double& fv, double& dv) {
    double pv = 0;
    pressure_and_slope(rho, pv, dv);
    fv = pv - p_target;
  };
  const double guess = std::min(0.5 * (lo + hi),
                                p_target * molar_mass_ / (kGasConstant * temperature_));
  const bool liquid_like = rho_min_ > 0;
  const auto r = solve_monotone(f, lo, hi, liquid_like ? 0.5 * (lo + hi) : guess,
                                1e-15 * (liquid_like ? hi : guess));
  return r.x;
}

}  // namespace porodem
