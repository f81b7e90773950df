// The bonds of a specimen at t = 0: every overlapping pair, with its reference overlap
// U0 = R_a + R_b - |x_a - x_b| so that the specimen starts stress-free (model-notes 1).
// Cell-grid search, linear in the particle count.
#include <algorithm>
#include <cmath>

#include "dem/cell_grid.hpp"
#include "specimen/specimen.hpp"

namespace porodem {

BondTable find_bonds(const Specimen& s) {
  BondTable t;
  const std::size_t n = s.size();
  if (n == 0) return t;
  const double r_max = *std::max_element(s.radius.begin(), s.radius.end());
  CellGrid grid;
  grid.build(s.x.data(), s.y.data(), n, 2.0 * r_max);
  std::vector<std::int32_t> near;
  for (std::size_t i = 0; i < n; ++i) {
    near.clear();
    grid.for_each_near(s.x[i], s.y[i], [&](std::int32_t j) {
      if (static_cast<std::size_t>(j) > i) near.push_back(j);
    });
    std::sort(near.begin(), near.end());
    for (std::int32_t j : near) {
      const double dx = s.x[j] - s.x[i], dy = s.y[j] - s.y[i];
      const double d = std::sqrt(dx * dx + dy * dy);
      const double u = s.radius[i] + s.radius[j] - d;
      if (u > 0) {
        t.a.push_back(static_cast<std::int32_t>(i));
        t.b.push_back(j);
        t.u0.push_back(u);
      }
    }
  }
  return t;
}

}  // namespace porodem
