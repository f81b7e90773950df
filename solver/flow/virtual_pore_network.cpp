#include "flow/virtual_pore_network.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Regular_triangulation_face_base_2.h>
#include <CGAL/Regular_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <deque>
#include <stdexcept>
#include <utility>

#include "interaction_state.hpp"

namespace porodem {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vbb = CGAL::Regular_triangulation_vertex_base_2<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::int32_t, K, Vbb>;
using Fbb = CGAL::Regular_triangulation_face_base_2<K>;
using Fb = CGAL::Triangulation_face_base_with_info_2<std::int32_t, K, Fbb>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Regular = CGAL::Regular_triangulation_2<K, Tds>;
using WeightedPoint = Regular::Weighted_point;
using BarePoint = Regular::Bare_point;

}  // namespace

namespace {

// Open edges (a gap between the two disks), with the hysteresis against the previous
// network's states.
void mark_open_edges(PoreNetwork& net, std::span<const double> x, std::span<const double> y,
                     std::span<const double> radius, const PoreNetwork* previous) {
  std::unordered_map<std::uint64_t, std::uint8_t> was_open;
  if (previous) {
    was_open.reserve(2 * previous->edges());
    for (std::size_t e = 0; e < previous->edges() && e < previous->edge_open.size(); ++e)
      was_open.emplace(pair_key(previous->edge_a[e], previous->edge_b[e]), previous->edge_open[e]);
  }
  net.edge_open.resize(net.edges());
  for (std::size_t e = 0; e < net.edges(); ++e) {
    const auto a = net.edge_a[e], b = net.edge_b[e];
    const double dx = x[a] - x[b], dy = y[a] - y[b];
    const double s = radius[a] + radius[b];
    const auto it = was_open.find(pair_key(a, b));
    if (it == was_open.end()) {
      net.edge_open[e] = dx * dx + dy * dy > s * s;
    } else {
      const double margin = (it->second ? -1.0 : 1.0) * kOpenEdgeHysteresis * s;
      net.edge_open[e] = std::sqrt(dx * dx + dy * dy) - s > margin;
    }
  }

}

// Trimming: flood from the outside through open edges, within the outer layer; returns the
// faces trimmed (1) out of `nf`.
std::vector<std::uint8_t> trim_outer_layer(const PoreNetwork& net, std::span<const double> x, std::span<const double> y,
                                           std::span<const double> radius, const std::vector<std::uint8_t>& on_hull,
                                           std::int32_t nf) {
  // A face belongs to the outer layer when it has a particle on the hull, or when it is a
  // sliver: its orthogonal circle (the circle orthogonal to its three disks, weights R^2) is
  // larger than its largest disk. Nearly collinear boundary particles give stacked slivers
  // along the edge that do not all touch the hull; a pore enclosed by a dense packing fits
  // no circle larger than its particles.
  auto sliver = [&](std::int32_t f) {
    const std::int32_t v[3] = {net.face_a[f], net.face_b[f], net.face_c[f]};
    const double x0 = x[v[0]], y0 = y[v[0]], w0 = radius[v[0]] * radius[v[0]];
    const double ax = x[v[1]] - x0, ay = y[v[1]] - y0, bx = x[v[2]] - x0, by = y[v[2]] - y0;
    const double wa = radius[v[1]] * radius[v[1]] - w0, wb = radius[v[2]] * radius[v[2]] - w0;
    const double ra = ax * ax + ay * ay - wa, rb = bx * bx + by * by - wb;
    const double det = 2.0 * (ax * by - ay * bx);
    const double rmax = std::max({radius[v[0]], radius[v[1]], radius[v[2]]});
    if (det == 0) return true;
    // Orthocentre relative to v0: |c|^2 - w0 = |c - a|^2 - w_a = |c - b|^2 - w_b.
    const double cx = (ra * by - rb * ay) / det, cy = (ax * rb - bx * ra) / det;
    return cx * cx + cy * cy - w0 > rmax * rmax;
  };
  auto touches_hull = [&](std::int32_t f) {
    return on_hull[net.face_a[f]] || on_hull[net.face_b[f]] || on_hull[net.face_c[f]] || sliver(f);
  };
  // Face adjacency from the edge list.
  std::vector<std::int32_t> adjacency(3 * static_cast<std::size_t>(nf), -1);
  std::vector<std::int32_t> adjacency_edge(3 * static_cast<std::size_t>(nf), -1);
  {
    std::vector<int> fill(nf, 0);
    for (std::size_t e = 0; e < net.edges(); ++e) {
      const std::int32_t l = net.edge_left[e], r = net.edge_right[e];
      adjacency[3 * l + fill[l]] = r;
      adjacency_edge[3 * l + fill[l]++] = static_cast<std::int32_t>(e);
      if (r >= 0) {
        adjacency[3 * r + fill[r]] = l;
        adjacency_edge[3 * r + fill[r]++] = static_cast<std::int32_t>(e);
      }
    }
  }
  std::vector<std::uint8_t> trimmed(nf, 0);
  std::deque<std::int32_t> queue;
  // Seeds: faces behind an open hull edge.
  for (std::size_t e = 0; e < net.edges(); ++e) {
    if (net.edge_right[e] >= 0) continue;
    const std::int32_t f = net.edge_left[e];
    if (!trimmed[f] && net.edge_open[e] && touches_hull(f)) {
      trimmed[f] = 1;
      queue.push_back(f);
    }
  }
  while (!queue.empty()) {
    const std::int32_t f = queue.front();
    queue.pop_front();
    for (int k = 0; k < 3; ++k) {
      const std::int32_t g = adjacency[3 * f + k];
      const std::int32_t e = adjacency_edge[3 * f + k];
      if (g < 0 || trimmed[g]) continue;
      if (net.edge_open[e] && touches_hull(g)) {
        trimmed[g] = 1;
        queue.push_back(g);
      }
    }
  }

  return trimmed;
}

// The kept faces become pores; edges between two pores channels, those with one outer edges.
void number_pores_and_channels(PoreNetwork& net, const std::vector<std::uint8_t>& trimmed, std::int32_t nf) {
  net.face_pore.assign(nf, -1);
  for (std::int32_t f = 0; f < nf; ++f) {
    if (trimmed[f]) {
      ++net.trimmed_faces;
      continue;
    }
    net.face_pore[f] = static_cast<std::int32_t>(net.pore_face.size());
    net.pore_face.push_back(f);
  }
  for (std::size_t e = 0; e < net.edges(); ++e) {
    const bool l = net.face_pore[net.edge_left[e]] >= 0;
    const bool r = net.edge_right[e] >= 0 && net.face_pore[net.edge_right[e]] >= 0;
    if (l && r) net.channel_edge.push_back(static_cast<std::int32_t>(e));
    else if (l || r) net.outer_edge.push_back(static_cast<std::int32_t>(e));
  }

}

// Particle neighbours and incident faces, in compressed rows, from the edges and faces.
void index_particles(PoreNetwork& net, std::size_t n, std::int32_t nf) {
  net.neighbour_offset.assign(n + 1, 0);
  for (std::size_t e = 0; e < net.edges(); ++e) {
    ++net.neighbour_offset[net.edge_a[e] + 1];
    ++net.neighbour_offset[net.edge_b[e] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) net.neighbour_offset[i + 1] += net.neighbour_offset[i];
  net.neighbours.resize(net.neighbour_offset[n]);
  net.neighbour_edge.resize(net.neighbour_offset[n]);
  std::vector<std::int32_t> pos(net.neighbour_offset.begin(), net.neighbour_offset.end() - 1);
  for (std::size_t e = 0; e < net.edges(); ++e) {
    const auto ei = static_cast<std::int32_t>(e);
    net.neighbour_edge[pos[net.edge_a[e]]] = ei;
    net.neighbours[pos[net.edge_a[e]]++] = net.edge_b[e];
    net.neighbour_edge[pos[net.edge_b[e]]] = ei;
    net.neighbours[pos[net.edge_b[e]]++] = net.edge_a[e];
  }
  // Incident faces (CSR).
  net.incident_offset.assign(n + 1, 0);
  for (std::int32_t f = 0; f < nf; ++f)
    for (auto v : {net.face_a[f], net.face_b[f], net.face_c[f]}) ++net.incident_offset[v + 1];
  for (std::size_t i = 0; i < n; ++i) net.incident_offset[i + 1] += net.incident_offset[i];
  net.incident_face.resize(net.incident_offset[n]);
  std::vector<std::int32_t> ipos(net.incident_offset.begin(), net.incident_offset.end() - 1);
  for (std::int32_t f = 0; f < nf; ++f)
    for (auto v : {net.face_a[f], net.face_b[f], net.face_c[f]}) net.incident_face[ipos[v]++] = f;
}

}  // namespace

PoreNetwork build_pore_network(std::span<const double> x, std::span<const double> y,
                               std::span<const double> radius, const PoreNetwork* previous) {
  const std::size_t n = x.size();
  if (y.size() != n || radius.size() != n)
    throw std::invalid_argument("build_pore_network: x, y and radius differ in length");
  PoreNetwork net;
  std::vector<std::pair<WeightedPoint, std::int32_t>> points;
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    points.emplace_back(WeightedPoint(BarePoint(x[i], y[i]), radius[i] * radius[i]),
                        static_cast<std::int32_t>(i));
  Regular rt;
  rt.insert(points.begin(), points.end());
  net.hidden_particles = n - rt.number_of_vertices();
  if (rt.dimension() < 2) {
    net.neighbour_offset.assign(n + 1, 0);
    net.incident_offset.assign(n + 1, 0);
    return net;
  }

  // Faces.
  std::int32_t nf = 0;
  for (auto f : rt.finite_face_handles()) {
    f->info() = nf++;
    net.face_a.push_back(f->vertex(0)->info());
    net.face_b.push_back(f->vertex(1)->info());
    net.face_c.push_back(f->vertex(2)->info());
  }
  for (auto f : rt.all_face_handles())
    if (rt.is_infinite(f)) f->info() = -1;
  net.face_apex.assign(3 * static_cast<std::size_t>(nf), -1);
  std::vector<std::uint8_t> on_hull(n, 0);
  {
    auto v = rt.incident_vertices(rt.infinite_vertex()), done = v;
    do {
      if (!rt.is_infinite(v)) on_hull[v->info()] = 1;
    } while (++v != done);
  }

  // Edges, each once, with the faces on both sides.
  for (auto f : rt.finite_face_handles()) {
    const std::int32_t fi = f->info();
    for (int k = 0; k < 3; ++k) {
      auto g = f->neighbor(k);
      if (!rt.is_infinite(g)) net.face_apex[3 * fi + k] = g->vertex(g->index(f))->info();
      const std::int32_t gi = g->info();
      if (gi >= 0 && gi < fi) continue;  // recorded from g
      // CCW face: f lies left of vertex(k+1) -> vertex(k+2).
      net.edge_a.push_back(f->vertex((k + 1) % 3)->info());
      net.edge_b.push_back(f->vertex((k + 2) % 3)->info());
      net.edge_left.push_back(fi);
      net.edge_right.push_back(gi);
    }
  }

  mark_open_edges(net, x, y, radius, previous);
  const std::vector<std::uint8_t> trimmed = trim_outer_layer(net, x, y, radius, on_hull, nf);
  number_pores_and_channels(net, trimmed, nf);
  index_particles(net, n, nf);
  return net;
}

}  // namespace porodem
