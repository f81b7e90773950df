#include "dem/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace porodem {

int CellGrid::cell_of_x(double x) const {
  const double c = std::floor((x - x0_) * inv_);
  return c < 0 ? 0 : (c >= nx_ ? nx_ - 1 : static_cast<int>(c));
}

int CellGrid::cell_of_y(double y) const {
  const double c = std::floor((y - y0_) * inv_);
  return c < 0 ? 0 : (c >= ny_ ? ny_ - 1 : static_cast<int>(c));
}

void CellGrid::build(const double* x, const double* y, std::size_t n, double cell_size) {
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  if (n > 0) {
    xmin = xmax = x[0];
    ymin = ymax = y[0];
  }
  for (std::size_t i = 1; i < n; ++i) {
    xmin = std::min(xmin, x[i]);
    xmax = std::max(xmax, x[i]);
    ymin = std::min(ymin, y[i]);
    ymax = std::max(ymax, y[i]);
  }
  x0_ = xmin;
  y0_ = ymin;
  inv_ = 1.0 / cell_size;
  // Cap the cell count at about 4 per point so a stray particle far away cannot blow up memory.
  const double cap = std::max(16.0, 4.0 * static_cast<double>(n));
  double fx = std::floor((xmax - xmin) * inv_) + 1, fy = std::floor((ymax - ymin) * inv_) + 1;
  while (fx * fy > cap) {
    inv_ *= 0.5;
    fx = std::floor((xmax - xmin) * inv_) + 1;
    fy = std::floor((ymax - ymin) * inv_) + 1;
  }
  nx_ = static_cast<int>(fx);
  ny_ = static_cast<int>(fy);
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  start_.assign(cells + 1, 0);
  cell_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<std::int32_t>(index(cell_of_x(x[i]), cell_of_y(y[i])));
    cell_[i] = c;
    ++start_[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(n);
  std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) items_[fill[cell_[i]]++] = static_cast<std::int32_t>(i);
}

}  // namespace porodem
