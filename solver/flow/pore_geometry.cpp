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

void compute_pore_geometry(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g,
                           int threads) {
  const std::size_t np = net.pores(), nc = net.channel_edge.size();
  g.volume.resize(np);
  g.centroid_x.resize(np);
  g.centroid_y.resize(np);
  g.length.resize(nc);
  g.centre_distance.resize(nc);
  g.sin_omega.resize(nc);
  g.volume_particle.resize(6 * np);
  g.volume_gradient.resize(12 * np);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t i = 0; i < np; ++i) {
    const std::size_t f = net.pore_face[i];
    const std::int32_t a = net.face_a[f], b = net.face_b[f], c = net.face_c[f];
    g.centroid_x[i] = (p.x[a] + p.x[b] + p.x[c]) / 3.0;
    g.centroid_y[i] = (p.y[a] + p.y[b] + p.y[c]) / 3.0;
    // Unit third dimension: volume [m3] = area [m2] x 1 m.
    g.volume[i] = face_void_area(net, p, f, &g.volume_particle[6 * i], &g.volume_gradient[12 * i]);
  }
  g.volume_exact = g.volume;
  g.x_exact.assign(p.x.begin(), p.x.end());
  g.y_exact.assign(p.y.begin(), p.y.end());
  for (std::size_t k = 0; k < nc; ++k) {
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
}

}  // namespace porodem

namespace porodem {

void extrapolate_pore_geometry(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g,
                               int threads) {
  const std::size_t np = net.pores();
  threads = loop_threads(threads, np);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t i = 0; i < np; ++i) {
    double v = g.volume_exact[i];
    for (int k = 0; k < 6; ++k) {
      const std::int32_t q = g.volume_particle[6 * i + k];
      if (q < 0) continue;
      v += g.volume_gradient[12 * i + 2 * k] * (p.x[q] - g.x_exact[q]) +
           g.volume_gradient[12 * i + 2 * k + 1] * (p.y[q] - g.y_exact[q]);
    }
    g.volume[i] = std::max(0.0, v);
  }
  for (std::size_t k = 0; k < net.channel_edge.size(); ++k) {
    const std::size_t e = net.channel_edge[k];
    const double ex = p.x[net.edge_b[e]] - p.x[net.edge_a[e]], ey = p.y[net.edge_b[e]] - p.y[net.edge_a[e]];
    g.centre_distance[k] = std::sqrt(ex * ex + ey * ey);
  }
}

double deformation_since_exact(const PoreNetwork& net, const PoreGeometry& g,
                               const ParticleCoordinates& p) {
  double m = 0;
  if (g.x_exact.size() != p.x.size()) return std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < net.edges(); ++e) {
    const auto a = net.edge_a[e], b = net.edge_b[e];
    const double dx = (p.x[b] - p.x[a]) - (g.x_exact[b] - g.x_exact[a]);
    const double dy = (p.y[b] - p.y[a]) - (g.y_exact[b] - g.y_exact[a]);
    m = std::max(m, dx * dx + dy * dy);
  }
  return std::sqrt(m);
}

}  // namespace porodem
