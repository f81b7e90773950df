#include "extensometer.hpp"

#include <cmath>

namespace porodem {
namespace {

double mean_y(const std::vector<std::int32_t>& set, const double* y) {
  double sum = 0;
  for (std::int32_t i : set) sum += y[i];
  return set.empty() ? 0.0 : sum / static_cast<double>(set.size());
}

}  // namespace

Extensometer place_extensometer(const double* y, std::size_t n, double height, double gauge_length,
                                double band) {
  Extensometer g;
  const double lo = 0.5 * (height - gauge_length), hi = 0.5 * (height + gauge_length);
  for (std::size_t i = 0; i < n; ++i) {
    if (std::fabs(y[i] - lo) <= band) g.lower.push_back(static_cast<std::int32_t>(i));
    if (std::fabs(y[i] - hi) <= band) g.upper.push_back(static_cast<std::int32_t>(i));
  }
  g.length0 = mean_y(g.upper, y) - mean_y(g.lower, y);
  return g;
}

double gauge_strain(const Extensometer& g, const double* y) {
  if (!g.valid()) return 0.0;
  return (mean_y(g.upper, y) - mean_y(g.lower, y)) / g.length0 - 1.0;
}

}  // namespace porodem
