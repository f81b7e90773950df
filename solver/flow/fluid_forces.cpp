#include "flow/fluid_forces.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "flow/disk_geometry.hpp"

namespace porodem {

void add_virtual_work_pressure_forces(const PoreGeometry& g, std::span<const double> pore_gauge,
                                      double thickness, ForceAccumulator out) {
  for (std::size_t i = 0; i < pore_gauge.size(); ++i) {
    const double w = pore_gauge[i] * thickness;
    if (w == 0) continue;
    for (int k = 0; k < 6; ++k) {
      const std::int32_t q = g.volume_particle[6 * i + k];
      if (q < 0) continue;
      out.fx[q] += w * g.volume_gradient[12 * i + 2 * k];
      out.fy[q] += w * g.volume_gradient[12 * i + 2 * k + 1];
    }
  }
}

void add_shear_forces(const PoreNetwork& net, const ParticleCoordinates& p, const PoreGeometry& g,
                      std::span<const double> shear_stress, double thickness, ForceAccumulator out) {
  for (std::size_t k = 0; k < net.channel_edge.size(); ++k) {
    const double tau = shear_stress[k];
    if (tau == 0) continue;
    const auto e = net.channel_edge[k];
    const auto a = net.edge_a[e], b = net.edge_b[e];
    const auto i = net.face_pore[net.edge_left[e]], j = net.face_pore[net.edge_right[e]];
    const double d = g.centre_distance[k];
    if (d == 0) continue;
    const double nx = (p.x[b] - p.x[a]) / d, ny = (p.y[b] - p.y[a]) / d;
    double tx = g.centroid_x[j] - g.centroid_x[i], ty = g.centroid_y[j] - g.centroid_y[i];
    const double along = tx * nx + ty * ny;
    tx -= along * nx;
    ty -= along * ny;
    const double tl = std::sqrt(tx * tx + ty * ty);  // no over/underflow at these scales
    if (tl == 0) continue;
    const double force = tau * thickness * g.length[k];
    const double fx = force * tx / tl, fy = force * ty / tl;
    // Contact points: on the radical line for overlapping disks, else on each surface.
    const double ra = p.radius[a], rb = p.radius[b];
    const double da = std::min(ra, (d * d + ra * ra - rb * rb) / (2 * d));
    const double db = std::min(rb, d - da);
    out.fx[a] += fx;
    out.fy[a] += fy;
    out.fx[b] += fx;
    out.fy[b] += fy;
    out.torque[a] += da * (nx * fy - ny * fx);
    out.torque[b] -= db * (nx * fy - ny * fx);
  }
}

}  // namespace porodem
