// Uniform cell grid (bucket sort of points into square cells) for neighbour search in
// linear time: a pair closer than the cell size lies in the same or an adjacent cell.
// Used by contact detection (verlet_list.cpp), bond finding and the specimen generator.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace porodem {

class CellGrid {
 public:
  // Sort the n points into cells of side >= cell_size covering their bounding box.
  // Within a cell the points keep ascending index order (counting sort), so every
  // traversal is deterministic.
  void build(const double* x, const double* y, std::size_t n, double cell_size);

  int cells_x() const { return nx_; }
  int cells_y() const { return ny_; }
  int cell_of_x(double x) const;
  int cell_of_y(double y) const;
  // Points of cell (cx, cy), which must be inside the grid.
  const std::int32_t* begin(int cx, int cy) const { return items_.data() + start_[index(cx, cy)]; }
  const std::int32_t* end(int cx, int cy) const { return items_.data() + start_[index(cx, cy) + 1]; }

  // Calls f(j) for every point j of the 3 x 3 cells around point (x, y).
  template <class F>
  void for_each_near(double x, double y, F&& f) const {
    const int cx = cell_of_x(x), cy = cell_of_y(y);
    for (int gy = (cy > 0 ? cy - 1 : 0); gy <= (cy + 1 < ny_ ? cy + 1 : cy); ++gy)
      for (int gx = (cx > 0 ? cx - 1 : 0); gx <= (cx + 1 < nx_ ? cx + 1 : cx); ++gx)
        for (const std::int32_t* p = begin(gx, gy); p != end(gx, gy); ++p) f(*p);
  }

 private:
  std::size_t index(int cx, int cy) const { return static_cast<std::size_t>(cy) * nx_ + cx; }
  double x0_ = 0, y0_ = 0, inv_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::int32_t> start_, items_, cell_;
};

}  // namespace porodem
