#include "crack_orientation.hpp"

#include <cmath>
#include <numbers>

namespace porodem {

CrackOrientation measure_crack_orientation(const double* x, const double* y,
                                           const std::int32_t* particle_a,
                                           const std::int32_t* particle_b, std::size_t breaks,
                                           const double* macro_x, const double* macro_y,
                                           std::size_t macro) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  CrackOrientation out;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t r = 0; r < breaks; ++r) {
    const double nx = x[particle_b[r]] - x[particle_a[r]], ny = y[particle_b[r]] - y[particle_a[r]];
    if (nx == 0 && ny == 0) continue;
    sum += std::atan2(std::fabs(nx), std::fabs(ny)) * kDeg;
    ++n;
  }
  out.mean_plane_inclination_deg = n ? sum / static_cast<double>(n) : 0.0;
  if (macro < 3) return out;
  double mx = 0, my = 0;
  for (std::size_t r = 0; r < macro; ++r) mx += macro_x[r], my += macro_y[r];
  mx /= static_cast<double>(macro);
  my /= static_cast<double>(macro);
  double sxx = 0, syy = 0, sxy = 0;
  for (std::size_t r = 0; r < macro; ++r) {
    const double dx = macro_x[r] - mx, dy = macro_y[r] - my;
    sxx += dx * dx, syy += dy * dy, sxy += dx * dy;
  }
  // Principal axis of [[sxx, sxy], [sxy, syy]]: angle 0.5 atan2(2 sxy, sxx - syy).
  const double axis = 0.5 * std::atan2(2 * sxy, sxx - syy);
  out.macro_inclination_deg = std::fabs(axis) * kDeg;  // |axis| <= 90 deg, from the horizontal
  const double mean = 0.5 * (sxx + syy), half = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
  const double lmax = mean + half, lmin = mean - half;
  out.macro_elongation = lmax > 0 ? 1.0 - lmin / lmax : 0.0;
  out.pattern = out.macro_inclination_deg >= kSplittingInclinationDeg ? "axial_splitting"
                : out.macro_inclination_deg >= kBandInclinationDeg   ? "inclined_band"
                                                                     : "horizontal";
  return out;
}

}  // namespace porodem
