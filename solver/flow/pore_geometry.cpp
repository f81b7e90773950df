#include "flow/pore_geometry.hpp"

#include <cmath>

#include "flow/disk_geometry.hpp"

namespace porodem {

double face_void_area(const PoreNetwork& net, const ParticleCoordinates& p, std::size_t f) {
  const std::int32_t v[3] = {net.face_a[f], net.face_b[f], net.face_c[f]};
  double px[3], py[3];
  Disk disks[6];
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    px[k] = p.x[v[k]];
    py[k] = p.y[v[k]];
    disks[n++] = {px[k], py[k], p.radius[v[k]]};
  }
  for (int k = 0; k < 3; ++k) {
    const std::int32_t a = net.face_apex[3 * f + k];
    if (a >= 0) disks[n++] = {p.x[a], p.y[a], p.radius[a]};
  }
  return triangle_void_area(px, py, disks, n);
}

void compute_pore_geometry(const PoreNetwork& net, const ParticleCoordinates& p, PoreGeometry& g) {
  const std::size_t np = net.pores(), nc = net.channel_edge.size();
  g.volume.resize(np);
  g.centroid_x.resize(np);
  g.centroid_y.resize(np);
  g.length.resize(nc);
  g.centre_distance.resize(nc);
  g.sin_omega.resize(nc);
  for (std::size_t i = 0; i < np; ++i) {
    const std::size_t f = net.pore_face[i];
    const std::int32_t a = net.face_a[f], b = net.face_b[f], c = net.face_c[f];
    g.centroid_x[i] = (p.x[a] + p.x[b] + p.x[c]) / 3.0;
    g.centroid_y[i] = (p.y[a] + p.y[b] + p.y[c]) / 3.0;
    g.volume[i] = face_void_area(net, p, f) * 1.0;  // unit third dimension
  }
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
