// Geometry of the virtual pores and channels at the current particle positions (paper
// Appendix B; model-notes section 3). Topology comes from the PoreNetwork and is fixed
// between remeshes; this is re-evaluated whenever the particles move.
//
//   pore void area  A_v = |T| - |T n (D_1 u ... u D_m)|  [m2], exact (disk_geometry), with
//                   the disks of the face's three particles and of the up to three
//                   particles across its edges (a neighbour's disk can reach into a thin
//                   face); pore volume V = A_v x 1 m (the unit third dimension) [m3].
//   channel length  L = |g_left - g_right|, the distance between the two faces' centroids
//                   g = (x_a + x_b + x_c) / 3 [m].
//   channel angle   sin(omega) between the edge (a, b) and the centre line (B2) [-].
#pragma once

#include <span>
#include <vector>

#include "flow/virtual_pore_network.hpp"

namespace porodem {

struct ParticleCoordinates {
  std::span<const double> x, y, radius;
};

struct PoreGeometry {
  std::vector<double> volume;               // per pore [m3]
  std::vector<double> centroid_x, centroid_y;  // per pore [m]
  std::vector<double> length;               // per network channel [m]
  std::vector<double> centre_distance;      // |x_a - x_b| of the channel's edge [m]
  std::vector<double> sin_omega;            // per channel [-]
};

// Fills `g` for every pore and channel of `net`.
void compute_pore_geometry(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g);

// Void area of face f of the network [m2] (the pore volume per metre of depth).
double face_void_area(const PoreNetwork& net, const ParticleCoordinates& p, std::size_t f);

}  // namespace porodem
