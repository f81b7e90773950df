#include "lateral_gauge.hpp"

#include <cmath>

namespace porodem {

LateralGauge place_lateral_gauge(const double* x, const double* y, const std::uint8_t* role,
                                 std::size_t n, double height, double gauge_length, bool ends) {
  LateralGauge g;
  for (std::size_t i = 0; i < n; ++i) {
    const bool end_row = role[i] == 1 || role[i] == 2 || role[i] == 3;
    const bool in = ends ? end_row : !end_row && std::fabs(y[i] - 0.5 * height) <= 0.5 * gauge_length;
    if (!in) continue;
    g.set.push_back(static_cast<std::int32_t>(i));
    g.x0.push_back(x[i]);
  }
  double sum = 0;
  for (double v : g.x0) sum += v;
  g.mean_x0 = g.x0.empty() ? 0.0 : sum / static_cast<double>(g.x0.size());
  for (double v : g.x0) g.sxx += (v - g.mean_x0) * (v - g.mean_x0);
  return g;
}

double lateral_strain(const LateralGauge& g, const double* x) {
  if (!g.valid()) return 0.0;
  double sxu = 0;
  for (std::size_t k = 0; k < g.set.size(); ++k) sxu += (g.x0[k] - g.mean_x0) * (x[g.set[k]] - g.x0[k]);
  return sxu / g.sxx;
}

}  // namespace porodem
