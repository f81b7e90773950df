#include "flow/fluid_forces.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "flow/disk_geometry.hpp"

namespace porodem {

void pressure_force_coefficients(const PoreNetwork& net, const ParticleCoordinates& p,
                                 double thickness, PressureForceCoefficients& out) {
  out = PressureForceCoefficients{};
  const std::size_t n = p.x.size();
  if (net.neighbour_offset.size() != n + 1) return;
  for (std::size_t j = 0; j < n; ++j) {
    const std::int32_t nb0 = net.neighbour_offset[j], nb1 = net.neighbour_offset[j + 1];
    if (nb1 == nb0) continue;
    constexpr int kMax = 40;
    std::array<Disk, kMax> others;
    const int m = std::min(nb1 - nb0, kMax);
    for (int k = 0; k < m; ++k) {
      const auto q = net.neighbours[nb0 + k];
      others[k] = {p.x[q], p.y[q], p.radius[q]};
    }
    const Disk c{p.x[j], p.y[j], p.radius[j]};
    const auto jj = static_cast<std::int32_t>(j);
    const CircleExposure exposure(c, others.data(), m);
    // Arcs, pore by pore (sector of each incident face at j).
    for (auto s = net.incident_offset[j]; s < net.incident_offset[j + 1]; ++s) {
      const auto f = net.incident_face[s];
      std::int32_t next = 0, prev = 0;
      if (net.face_a[f] == jj) { next = net.face_b[f]; prev = net.face_c[f]; }
      else if (net.face_b[f] == jj) { next = net.face_c[f]; prev = net.face_a[f]; }
      else { next = net.face_a[f]; prev = net.face_b[f]; }
      const double a0 = std::atan2(p.y[next] - c.y, p.x[next] - c.x);
      const double a1 = std::atan2(p.y[prev] - c.y, p.x[prev] - c.x);
      double span = a1 - a0;
      if (span < 0) span += 2 * std::numbers::pi;
      const auto arc = exposure.sector(a0, span);
      if (arc.angle == 0) continue;
      out.arc_particle.push_back(jj);
      out.arc_face.push_back(f);
      out.arc_fx.push_back(-thickness * c.r * arc.cos_integral);
      out.arc_fy.push_back(-thickness * c.r * arc.sin_integral);
    }
    // Contact faces: radical-line pieces inside D_j and inside the power cell.
    for (int k = 0; k < m; ++k) {
      const double wx = others[k].x - c.x, wy = others[k].y - c.y;
      const double d2 = wx * wx + wy * wy;
      if (d2 == 0 || d2 >= (c.r + others[k].r) * (c.r + others[k].r)) continue;
      const double d = std::sqrt(d2);
      const double nx = wx / d, ny = wy / d, tx = -ny, ty = nx;
      const double dj = (d * d + c.r * c.r - others[k].r * others[k].r) / (2 * d);
      const double l2 = c.r * c.r - dj * dj;
      if (l2 <= 0) continue;
      double s1 = -std::sqrt(l2), s2 = -s1;
      for (int l = 0; l < m && s2 > s1; ++l) {
        if (l == k) continue;
        const double ux = others[l].x - c.x, uy = others[l].y - c.y;
        const double rhs = ux * ux + uy * uy - others[l].r * others[l].r + c.r * c.r -
                           2 * dj * (nx * ux + ny * uy);
        const double coef = 2 * (tx * ux + ty * uy);
        if (coef > 0) s2 = std::min(s2, rhs / coef);
        else if (coef < 0) s1 = std::max(s1, rhs / coef);
        else if (rhs < 0) s2 = s1;
      }
      if (s2 <= s1) continue;
      const double len = s2 - s1;
      out.contact_particle.push_back(jj);
      out.contact_edge.push_back(net.neighbour_edge[nb0 + k]);
      out.contact_fx.push_back(-thickness * len * nx);
      out.contact_fy.push_back(-thickness * len * ny);
      out.contact_torque.push_back(thickness * len * 0.5 * (s1 + s2));
    }
  }
}

void add_pressure_forces(const PressureForceCoefficients& c, std::span<const double> face_gauge,
                         std::span<const double> edge_gauge, ForceAccumulator out) {
  for (std::size_t k = 0; k < c.arc_particle.size(); ++k) {
    const double g = face_gauge[c.arc_face[k]];
    out.fx[c.arc_particle[k]] += g * c.arc_fx[k];
    out.fy[c.arc_particle[k]] += g * c.arc_fy[k];
  }
  for (std::size_t k = 0; k < c.contact_particle.size(); ++k) {
    const double g = edge_gauge[c.contact_edge[k]];
    const auto j = c.contact_particle[k];
    out.fx[j] += g * c.contact_fx[k];
    out.fy[j] += g * c.contact_fy[k];
    out.torque[j] += g * c.contact_torque[k];
  }
}

void add_pressure_forces(const PoreNetwork& net, const ParticleCoordinates& p,
                         std::span<const double> face_gauge, std::span<const double> edge_gauge,
                         double thickness, ForceAccumulator out) {
  PressureForceCoefficients c;
  pressure_force_coefficients(net, p, thickness, c);
  add_pressure_forces(c, face_gauge, edge_gauge, out);
}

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
    const double tl = std::hypot(tx, ty);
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
