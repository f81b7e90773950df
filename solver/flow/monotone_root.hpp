// Root of a monotone function on a bracket: bisection-safeguarded Newton (the "rtsafe"
// scheme). Used for the Peng-Robinson inverse (density from pressure) and for the
// equal-pressure liquid fraction (B23). A Newton step that leaves the current bracket or
// shrinks it too slowly is replaced by a bisection, so the iteration always converges.
#pragma once

#include <cmath>
#include <stdexcept>

namespace porodem {

struct RootResult {
  double x = 0;
  int iterations = 0;
};

// f_df(x, f, df) evaluates f and f'. f(lo) and f(hi) must have opposite signs (or one may
// be infinite: lo/hi may be open ends where f diverges; pass their sign via f_lo_sign).
// Stops when the bracket is narrower than x_tol (absolute) or f hits zero exactly.
template <class F>
RootResult solve_monotone(F&& f_df, double lo, double hi, double x_guess, double x_tol,
                          int max_iterations = 200) {
  double f_lo = 0, d_lo = 0, f_hi = 0, d_hi = 0;
  f_df(lo, f_lo, d_lo);
  f_df(hi, f_hi, d_hi);
  if (f_lo == 0) return {lo, 0};
  if (f_hi == 0) return {hi, 0};
  if ((f_lo > 0) == (f_hi > 0)) throw std::domain_error("solve_monotone: root not bracketed");
  const bool increasing = f_hi > 0;
  double x = (x_guess > lo && x_guess < hi) ? x_guess : 0.5 * (lo + hi);
  double dx_old = hi - lo, dx = dx_old;
  double fx = 0, dfx = 0;
  f_df(x, fx, dfx);
  for (int it = 1; it <= max_iterations; ++it) {
    if (fx == 0) return {x, it};
    if ((fx > 0) == increasing) hi = x; else lo = x;
    const bool newton_ok = std::isfinite(dfx) && dfx != 0 && std::isfinite(fx);
    double x_new = newton_ok ? x - fx / dfx : lo - 1.0;
    if (!(x_new > lo && x_new < hi) || std::fabs(2.0 * (x_new - x)) > std::fabs(dx_old)) {
      dx_old = dx;
      x_new = 0.5 * (lo + hi);
    } else {
      dx_old = dx;
    }
    dx = x_new - x;
    if (std::fabs(dx) <= x_tol || hi - lo <= x_tol) return {x_new, it};
    x = x_new;
    f_df(x, fx, dfx);
  }
  return {x, max_iterations};
}

}  // namespace porodem
