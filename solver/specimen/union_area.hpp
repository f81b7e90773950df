// Exact area of the union of disks inside a rectangle, through the power diagram
// (Laguerre cells): inside the power cell of disk i the union coincides with disk i, so
//   |union ∩ box| = sum_i |disk_i ∩ cell_i ∩ box|.
// Only disks that overlap disk i can cut disk_i ∩ cell_i (a point of disk i has negative
// power for i and positive power for any disk not containing it), so each cell is the box
// clipped by the radical half-planes of the overlapping neighbours, and each term is the
// exact disk / convex-polygon intersection area. Cost linear in the disk count.
#pragma once

#include <cstddef>

namespace porodem {

// Area of (union of the disks) ∩ [0, width] x [0, height].
double union_area_in_box(const double* x, const double* y, const double* r, std::size_t n,
                         double width, double height);

}  // namespace porodem
