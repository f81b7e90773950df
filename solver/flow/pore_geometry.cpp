#include "flow/pore_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "flow/disk_geometry.hpp"
#include "loop_threads.hpp"

namespace porodem {

double face_void_area(const PoreNetwork& net, const ParticleCoordinates& p, std::size_t f,
                      std::int32_t* particles, double* gradient) {
  const std::int32_t v[3] = {net.face_a[f], net.face_b[f], net.face_c[f]};
  double px[3], py[3];
  Disk disks[6];
  std::int32_t owner[6] = {-1, -1, -1, -1, -1, -1};
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    px[k] = p.x[v[k]];
    py[k] = p.y[v[k]];
    owner[n] = v[k];
    disks[n++] = {px[k], py[k], p.radius[v[k]]};
  }
  for (int k = 0; k < 3; ++k) {
    const std::int32_t a = net.face_apex[3 * f + k];
    if (a < 0) continue;
    owner[n] = a;
    disks[n++] = {p.x[a], p.y[a], p.radius[a]};
  }
  double grad[2 * 6 + 6];
  const double area = triangle_void_area(px, py, disks, n, gradient ? grad : nullptr);
  if (gradient) {
    for (int k = 0; k < 6; ++k) {
      particles[k] = owner[k];
      gradient[2 * k] = k < n ? grad[2 * k] : 0.0;
      gradient[2 * k + 1] = k < n ? grad[2 * k + 1] : 0.0;
    }
    // A vertex particle moves its disk and the triangle's corner together.
    for (int k = 0; k < 3; ++k) {
      gradient[2 * k] += grad[2 * n + 2 * k];
      gradient[2 * k + 1] += grad[2 * n + 2 * k + 1];
    }
  }
  return area;
}

namespace {

// Exact volume, gradient and centroid of pore i, and the positions they were taken at.
void evaluate_pore(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g, std::size_t i) {
  const std::size_t f = net.pore_face[i];
  const std::int32_t a = net.face_a[f], b = net.face_b[f], c = net.face_c[f];
  g.centroid_x[i] = (p.x[a] + p.x[b] + p.x[c]) / 3.0;
  g.centroid_y[i] = (p.y[a] + p.y[b] + p.y[c]) / 3.0;
  // Unit third dimension: volume [m3] = area [m2] x 1 m.
  g.volume[i] = face_void_area(net, p, f, &g.volume_particle[6 * i], &g.volume_gradient[12 * i]);
  g.volume_exact[i] = g.volume[i];
  for (int k = 0; k < 6; ++k) {
    const std::int32_t q = g.volume_particle[6 * i + k];
    g.particle_x_exact[6 * i + k] = q < 0 ? 0.0 : p.x[q];
    g.particle_y_exact[6 * i + k] = q < 0 ? 0.0 : p.y[q];
  }
}

// Length, centre distance and angle of channel k from the current centroids.
void evaluate_channel(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g, std::size_t k) {
  const std::size_t e = net.channel_edge[k];
  const std::int32_t i = net.face_pore[net.edge_left[e]], j = net.face_pore[net.edge_right[e]];
  const double lx = g.centroid_x[j] - g.centroid_x[i], ly = g.centroid_y[j] - g.centroid_y[i];
  const std::int32_t a = net.edge_a[e], b = net.edge_b[e];
  const double ex = p.x[b] - p.x[a], ey = p.y[b] - p.y[a];
  const double len = std::sqrt(lx * lx + ly * ly), d = std::sqrt(ex * ex + ey * ey);
  g.length[k] = len;
  g.centre_distance[k] = d;
  g.sin_omega[k] = (len > 0 && d > 0) ? std::fabs(ex * ly - ey * lx) / (len * d) : 0.0;
}

double extrapolated_volume(const PoreGeometry& g, const ParticleCoordinates& p, std::size_t i) {
  double v = g.volume_exact[i];
  for (int k = 0; k < 6; ++k) {
    const std::int32_t q = g.volume_particle[6 * i + k];
    if (q < 0) continue;
    v += g.volume_gradient[12 * i + 2 * k] * (p.x[q] - g.particle_x_exact[6 * i + k]) +
         g.volume_gradient[12 * i + 2 * k + 1] * (p.y[q] - g.particle_y_exact[6 * i + k]);
  }
  return std::max(0.0, v);
}

void update_centre_distances(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g) {
  for (std::size_t k = 0; k < net.channel_edge.size(); ++k) {
    const std::size_t e = net.channel_edge[k];
    const double ex = p.x[net.edge_b[e]] - p.x[net.edge_a[e]], ey = p.y[net.edge_b[e]] - p.y[net.edge_a[e]];
    g.centre_distance[k] = std::sqrt(ex * ex + ey * ey);
  }
}

}  // namespace

void compute_pore_geometry(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g,
                           int threads) {
  const std::size_t np = net.pores(), nc = net.channel_edge.size();
  g.volume.resize(np);
  g.volume_exact.resize(np);
  g.centroid_x.resize(np);
  g.centroid_y.resize(np);
  g.length.resize(nc);
  g.centre_distance.resize(nc);
  g.sin_omega.resize(nc);
  g.volume_particle.resize(6 * np);
  g.volume_gradient.resize(12 * np);
  g.particle_x_exact.resize(6 * np);
  g.particle_y_exact.resize(6 * np);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t i = 0; i < np; ++i) evaluate_pore(net, p, g, i);
  for (std::size_t k = 0; k < nc; ++k) evaluate_channel(net, p, g, k);
}

}  // namespace porodem

namespace porodem {

void extrapolate_pore_geometry(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g,
                               int threads) {
  const std::size_t np = net.pores();
  threads = loop_threads(threads, np);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t i = 0; i < np; ++i) g.volume[i] = extrapolated_volume(g, p, i);
  update_centre_distances(net, p, g);
}

std::size_t refresh_pore_geometry(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g,
                                  double distance, int threads) {
  const std::size_t np = net.pores();
  g.evaluated.assign(np, 0);
  std::size_t evaluated = 0;
  threads = loop_threads(threads, np);
  const double limit = distance * distance;
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1) reduction(+ : evaluated)
  for (std::size_t i = 0; i < np; ++i) {
    // One pass over the pore's particles: their displacements since its exact evaluation
    // give both the deformation (relative to the first vertex) and the first-order volume.
    const std::int32_t* q = &g.volume_particle[6 * i];
    const double* gradient = &g.volume_gradient[12 * i];
    const double* rx = &g.particle_x_exact[6 * i];
    const double* ry = &g.particle_y_exact[6 * i];
    const double dx0 = p.x[q[0]] - rx[0], dy0 = p.y[q[0]] - ry[0];
    double v = g.volume_exact[i] + gradient[0] * dx0 + gradient[1] * dy0, worst = 0;
    for (int k = 1; k < 6; ++k) {
      if (q[k] < 0) continue;
      const double dx = p.x[q[k]] - rx[k], dy = p.y[q[k]] - ry[k];
      v += gradient[2 * k] * dx + gradient[2 * k + 1] * dy;
      worst = std::max(worst, (dx - dx0) * (dx - dx0) + (dy - dy0) * (dy - dy0));
    }
    if (worst > limit) {
      evaluate_pore(net, p, g, i);
      g.evaluated[i] = 1;
      ++evaluated;
    } else {
      g.volume[i] = std::max(0.0, v);
    }
  }
  update_centre_distances(net, p, g);
  if (evaluated == 0) return 0;
  for (std::size_t k = 0; k < net.channel_edge.size(); ++k) {
    const std::size_t e = net.channel_edge[k];
    if (g.evaluated[net.face_pore[net.edge_left[e]]] || g.evaluated[net.face_pore[net.edge_right[e]]])
      evaluate_channel(net, p, g, k);
  }
  return evaluated;
}

double pore_deformation_since_exact(const PoreGeometry& g, const ParticleCoordinates& p, std::size_t i) {
  const std::int32_t v0 = g.volume_particle[6 * i];
  if (v0 < 0) return 0.0;
  const double x0 = p.x[v0] - g.particle_x_exact[6 * i], y0 = p.y[v0] - g.particle_y_exact[6 * i];
  double m = 0;
  for (int k = 1; k < 6; ++k) {
    const std::int32_t q = g.volume_particle[6 * i + k];
    if (q < 0) continue;
    const double dx = p.x[q] - g.particle_x_exact[6 * i + k] - x0;
    const double dy = p.y[q] - g.particle_y_exact[6 * i + k] - y0;
    m = std::max(m, dx * dx + dy * dy);
  }
  return std::sqrt(m);
}

double deformation_since_exact(const PoreNetwork& net, const PoreGeometry& g,
                               const ParticleCoordinates& p) {
  if (g.volume_particle.size() != 6 * net.pores()) return std::numeric_limits<double>::infinity();
  double m = 0;
  for (std::size_t i = 0; i < net.pores(); ++i) m = std::max(m, pore_deformation_since_exact(g, p, i));
  return m;
}

}  // namespace porodem
