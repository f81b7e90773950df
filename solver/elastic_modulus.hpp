// The elastic modulus from a stress-strain curve (docs/MODEL.md section 4): the
// least-squares slope of the initial linear part,
//   E = d sigma / d eps over the rising branch where 0.1 f_t <= sigma <= 0.4 f_t  [Pa],
// sigma and eps read from each curve point by the caller (the boundary strain with the top
// row's stress, or the gauge strain with the mean of both ends' stresses).
#pragma once

#include <vector>

#include "result_sink.hpp"

namespace porodem {

// Least-squares slope of the stress `stress_of` over the strain `strain_of` reads [Pa].
template <class Strain, class Stress>
double fitted_slope(const std::vector<CurvePoint>& pts, Strain strain_of, Stress stress_of) {
  const double n = static_cast<double>(pts.size());
  if (pts.size() < 2) return 0.0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& p : pts) {
    const double e = strain_of(p), t = stress_of(p);
    sx += e;
    sy += t;
    sxx += e * e;
    sxy += e * t;
  }
  const double den = n * sxx - sx * sx;
  return den > 0 ? (n * sxy - sx * sy) / den : 0.0;
}

// E from the initial linear part: the rising branch where `stress_of` lies between 10 % and
// 40 % of f_t, as the slope of `stress_of` over `strain_of`. The band is chosen on the stress
// that is fitted: under the stress wave of 1.0 1/s the top row leads the gauged middle, and a
// band chosen on the top row's stress would fit the middle over the wave's front (docs/MODEL.md
// section 4, "Strain as a lab measures it").
template <class Strain, class Stress>
double elastic_modulus(const std::vector<CurvePoint>& curve, double peak, double peak_time,
                       Strain strain_of, Stress stress_of) {
  std::vector<CurvePoint> part;
  for (const auto& p : curve)
    if (p.time <= peak_time && stress_of(p) >= 0.1 * peak && stress_of(p) <= 0.4 * peak) part.push_back(p);
  if (part.size() >= 3) return fitted_slope(part, strain_of, stress_of);
  // Too few recorded points in that band: secant from the origin to 40 % of the peak.
  for (const auto& p : curve)
    if (p.time <= peak_time && stress_of(p) >= 0.4 * peak && strain_of(p) > 0) return stress_of(p) / strain_of(p);
  return 0.0;
}

}  // namespace porodem
