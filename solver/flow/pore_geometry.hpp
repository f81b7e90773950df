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

#include <cstdint>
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

  // First-order expansion of each pore's volume about its own last exact evaluation: the
  // up to six particles whose disks bound the pore and dV/dx, dV/dy of each
  // (disk_geometry's transport-theorem gradient, the B19 dV/dt per unit velocity) [m3/m].
  // Pores are evaluated one by one (refresh_pore_geometry), so each keeps the positions of
  // its own particles at its own evaluation.
  std::vector<double> volume_exact;
  std::vector<std::int32_t> volume_particle;  // 6 per pore, -1 unused
  std::vector<double> volume_gradient;        // 12 per pore
  std::vector<double> particle_x_exact, particle_y_exact;  // 6 per pore, beside volume_particle [m]
  std::vector<std::uint8_t> evaluated;  // scratch of refresh_pore_geometry: 1 = evaluated now
};

// Checkpoints (state_archive.hpp): the volumes between exact evaluations follow from these.
template <class Archive>
void describe(Archive& a, PoreGeometry& g) {
  a("volume", g.volume), a("centroid_x", g.centroid_x), a("centroid_y", g.centroid_y);
  a("length", g.length), a("centre_distance", g.centre_distance), a("sin_omega", g.sin_omega);
  a("volume_exact", g.volume_exact), a("volume_particle", g.volume_particle);
  a("volume_gradient", g.volume_gradient);
  a("particle_x_exact", g.particle_x_exact), a("particle_y_exact", g.particle_y_exact);
}

// Exact evaluation: fills `g` for every pore and channel of `net`.
// `threads` > 1 splits the pores among threads; every pore writes only its own entries, so
// the result does not depend on the thread count.
void compute_pore_geometry(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g,
                           int threads = 1);

// Between exact evaluations: V = V_exact + sum_k grad_k . (x_k - x_k,exact) for every pore,
// and the channels' centre distances (the T2T gap). Centroids, lengths and angles keep their
// exact values. The neglected second-order term is ~|dx|^2 in area (dx the relative
// displacement of neighbours), so the caller re-evaluates exactly once that has grown.
void extrapolate_pore_geometry(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g,
                               int threads = 1);

// Exact evaluation where it is due (issue 20, lever 4): pore i is evaluated exactly (volume,
// gradient, centroid, and the lengths and angles of its channels) when its own particles'
// relative positions have changed by more than `distance` [m] since its own last exact
// evaluation (pore_deformation_since_exact); every other pore follows to first order
// (extrapolate_pore_geometry). The error bound of each pore is that of a global evaluation
// at the same `distance`, while a vibration in one corner of the specimen no longer
// re-evaluates every pore. Returns the number of pores evaluated exactly.
std::size_t refresh_pore_geometry(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g,
                                  double distance, int threads = 1);

// Largest change of the position of one of pore i's particles relative to the pore's
// first vertex since the pore's last exact evaluation [m]. A rigid motion changes no volume
// (the gradients of a pore sum to zero), so the first-order volume only errs by ~ this
// squared.
double pore_deformation_since_exact(const PoreGeometry& g, const ParticleCoordinates& p, std::size_t i);

// The largest pore_deformation_since_exact over all pores [m].
double deformation_since_exact(const PoreNetwork& net, const PoreGeometry& g,
                               const ParticleCoordinates& p);

// Void area of face f of the network [m2] (the pore volume per metre of depth); with
// `particles` (6) and `gradient` (12) also its first-order sensitivity per particle.
double face_void_area(const PoreNetwork& net, const ParticleCoordinates& p, std::size_t f,
                      std::int32_t* particles = nullptr, double* gradient = nullptr);

}  // namespace porodem
