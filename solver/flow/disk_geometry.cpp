#include "flow/disk_geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace porodem {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Interval {
  double lo, hi;
};

// A small fixed-capacity list of angular intervals, relative to a reference angle, in
// [0, 2 pi]. Capacity covers 3 triangle edges and 21 other disks, two pieces each.
struct IntervalList {
  std::array<Interval, 48> v;
  int n = 0;
  bool full = false;
  void push(double lo, double hi) {
    if (n < static_cast<int>(v.size())) v[n++] = {lo, hi};
  }
};

double wrap(double a) {
  if (a >= 0 && a < kTwoPi) return a;
  a = std::fmod(a, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a;
}

// Exclude the arc centred at absolute angle `mid` with half-width `half`.
void exclude_arc(IntervalList& ex, double ref, double mid, double half) {
  if (half >= kPi) {
    ex.full = true;
    return;
  }
  if (half <= 0) return;
  const double lo = wrap(mid - half - ref);
  const double hi = lo + 2.0 * half;
  if (hi <= kTwoPi) {
    ex.push(lo, hi);
  } else {
    ex.push(lo, kTwoPi);
    ex.push(0.0, hi - kTwoPi);
  }
}

// Part of circle i covered by disk k. k_first breaks the tie between identical disks.
void exclude_disk(IntervalList& ex, double ref, const Disk& i, const Disk& k, bool k_first) {
  const double dx = k.x - i.x, dy = k.y - i.y;
  const double d2 = dx * dx + dy * dy;
  const double rs = i.r + k.r;
  if (d2 >= rs * rs) return;
  const double d = std::sqrt(d2);
  if (d + k.r <= i.r) {
    // k lies inside i (or coincides with it: then only the first copy keeps its circle).
    if (d == 0 && k.r == i.r && k_first) ex.full = true;
    return;
  }
  if (d + i.r <= k.r) {
    ex.full = true;
    return;
  }
  const double c = std::clamp((d2 + i.r * i.r - k.r * k.r) / (2.0 * d * i.r), -1.0, 1.0);
  exclude_arc(ex, ref, std::atan2(dy, dx), std::acos(c));
}

// A triangle edge as a half-plane: inward unit normal, its angle, and a point.
struct Edge {
  double px, py, nx, ny, normal_angle;
};

// Part of circle i outside the half-plane of edge e.
void exclude_outside_edge(IntervalList& ex, double ref, const Disk& i, const Edge& e) {
  const double delta = e.nx * (i.x - e.px) + e.ny * (i.y - e.py);
  if (delta >= i.r) return;
  if (delta <= -i.r) {
    ex.full = true;
    return;
  }
  exclude_arc(ex, ref, e.normal_angle + kPi, kPi - std::acos(-delta / i.r));
}

// Calls f(lo, hi) for each maximal sub-interval of [0, span] not excluded.
template <class F>
void for_each_included(IntervalList& ex, double span, F&& f) {
  if (ex.full || span <= 0) return;
  std::sort(ex.v.begin(), ex.v.begin() + ex.n,
            [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
  double cursor = 0;
  for (int k = 0; k < ex.n && cursor < span; ++k) {
    const Interval& iv = ex.v[k];
    if (iv.lo > cursor) f(cursor, std::min(iv.lo, span));
    cursor = std::max(cursor, iv.hi);
  }
  if (cursor < span) f(cursor, span);
}

// Squared distance from (x, y) to the segment a-b.
double segment_distance2(double x, double y, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay;
  const double l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((x - ax) * dx + (y - ay) * dy) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = ax + t * dx - x, ey = ay + t * dy - y;
  return ex * ex + ey * ey;
}

}  // namespace

namespace {

constexpr int kMaxDisks = 16;  // disks that reach into one triangle, at most

// Disk k's arcs inside the triangle and outside every other disk (CCW) added to
// `covered`, and their motion with disk_index[k]'s centre to `gradient`.
void add_arc_coverage(int k, const Edge edges[3], const Disk* d, const int* disk_index, int m,
                      double& covered, double* gradient) {
  const Disk& c = d[k];
  IntervalList ex;
  for (int e = 0; e < 3 && !ex.full; ++e) exclude_outside_edge(ex, 0.0, c, edges[e]);
  for (int j = 0; j < m && !ex.full; ++j)
    if (j != k) exclude_disk(ex, 0.0, c, d[j], j < k);
  for_each_included(ex, kTwoPi, [&](double a, double b) {
    const double sa = std::sin(a), sb = std::sin(b), ca = std::cos(a), cb = std::cos(b);
    covered += 0.5 * (c.r * c.r * (b - a) + c.r * c.x * (sb - sa) - c.r * c.y * (cb - ca));
    if (gradient) {
      // The void's outward normal on this arc points into the disk: -(cos, sin).
      gradient[2 * disk_index[k]] -= c.r * (sb - sa);
      gradient[2 * disk_index[k] + 1] -= -c.r * (cb - ca);
    }
  });
}

// Edge e's pieces inside the union of the disks d[0..m) (CCW) added to `covered` (in order,
// as the caller's sum goes), and the void pieces' motion with the edge's ends to `gradient`.
void add_edge_coverage(int e, const double px[3], const double py[3], const Edge edges[3],
                       const int vertex_index[3], const Disk* d, int m, int n, double& covered,
                       double* gradient) {
  const double ax = px[e], ay = py[e], bx = px[(e + 1) % 3], by = py[(e + 1) % 3];
  const double dx = bx - ax, dy = by - ay;
  const double A = dx * dx + dy * dy;
  std::array<Interval, kMaxDisks> in;
  int ni = 0;
  for (int k = 0; k < m; ++k) {
    const double fx = ax - d[k].x, fy = ay - d[k].y;
    const double B = 2.0 * (dx * fx + dy * fy);
    const double C = fx * fx + fy * fy - d[k].r * d[k].r;
    const double disc = B * B - 4.0 * A * C;
    if (disc <= 0) continue;
    const double s = std::sqrt(disc);
    // Numerically stable pair of roots.
    const double q = -0.5 * (B + std::copysign(s, B));
    double t1 = q / A, t2 = (q != 0) ? C / q : -t1;
    if (t1 > t2) std::swap(t1, t2);
    t1 = std::max(t1, 0.0);
    t2 = std::min(t2, 1.0);
    if (t2 > t1) in[ni++] = {t1, t2};
  }
  std::sort(in.begin(), in.begin() + ni,
            [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
  auto piece = [&](double t1, double t2) {
    const double x1 = ax + t1 * dx, y1 = ay + t1 * dy, x2 = ax + t2 * dx, y2 = ay + t2 * dy;
    covered += 0.5 * (x1 * y2 - x2 * y1);
  };
  // Void pieces of the edge (the complement of the covered ones) move with the edge's
  // ends: weight 1 - t for vertex e, t for vertex e + 1; outward normal -n_in.
  const double len = std::sqrt(A);
  auto void_piece = [&](double t1, double t2) {
    if (!gradient || t2 <= t1) return;
    const double w_end = 0.5 * (t2 * t2 - t1 * t1) * len, w_start = (t2 - t1) * len - w_end;
    const int vs = vertex_index[e], ve = vertex_index[(e + 1) % 3];
    gradient[2 * n + 2 * vs] -= w_start * edges[e].nx;
    gradient[2 * n + 2 * vs + 1] -= w_start * edges[e].ny;
    gradient[2 * n + 2 * ve] -= w_end * edges[e].nx;
    gradient[2 * n + 2 * ve + 1] -= w_end * edges[e].ny;
  };
  double lo = 0, hi = -1, free_from = 0;
  for (int k = 0; k < ni; ++k) {
    if (in[k].lo > hi) {
      if (hi > lo) {
        piece(lo, hi);
        void_piece(free_from, lo);
        free_from = hi;
      }
      lo = in[k].lo;
      hi = in[k].hi;
    } else {
      hi = std::max(hi, in[k].hi);
    }
  }
  if (hi > lo) {
    piece(lo, hi);
    void_piece(free_from, lo);
    free_from = hi;
  }
  void_piece(free_from, 1.0);
}

}  // namespace

double triangle_void_area(const double px_in[3], const double py_in[3], const Disk* disks, int n,
                          double* gradient) {
  // Work relative to the centroid (round-off) and in CCW order.
  const double ox = (px_in[0] + px_in[1] + px_in[2]) / 3.0;
  const double oy = (py_in[0] + py_in[1] + py_in[2]) / 3.0;
  double px[3], py[3];
  for (int k = 0; k < 3; ++k) {
    px[k] = px_in[k] - ox;
    py[k] = py_in[k] - oy;
  }
  int vertex_index[3] = {0, 1, 2};  // input index of each (CCW) vertex
  double area2 = (px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]);
  if (area2 < 0) {
    std::swap(px[1], px[2]);
    std::swap(py[1], py[2]);
    std::swap(vertex_index[1], vertex_index[2]);
    area2 = -area2;
  }
  if (gradient)
    for (int k = 0; k < 2 * n + 6; ++k) gradient[k] = 0;
  const double area = 0.5 * area2;
  if (area == 0) return 0;
  Edge edges[3];
  for (int e = 0; e < 3; ++e) {
    const int f = (e + 1) % 3;
    const double ex = px[f] - px[e], ey = py[f] - py[e];
    const double len = std::sqrt(ex * ex + ey * ey);
    edges[e] = {px[e], py[e], -ey / len, ex / len, std::atan2(ex, -ey)};
  }

  // Only the disks that reach into the triangle matter.
  std::array<Disk, kMaxDisks> d;
  std::array<int, kMaxDisks> disk_index{};  // input index of each kept disk
  int m = 0;
  for (int k = 0; k < n && m < kMaxDisks; ++k) {
    const Disk c{disks[k].x - ox, disks[k].y - oy, disks[k].r};
    if (!(c.r > 0)) continue;
    bool inside = true;
    for (int e = 0; e < 3 && inside; ++e)
      inside = edges[e].nx * (c.x - edges[e].px) + edges[e].ny * (c.y - edges[e].py) >= 0;
    if (!inside) {
      double best = segment_distance2(c.x, c.y, px[0], py[0], px[1], py[1]);
      best = std::min(best, segment_distance2(c.x, c.y, px[1], py[1], px[2], py[2]));
      best = std::min(best, segment_distance2(c.x, c.y, px[2], py[2], px[0], py[0]));
      if (best >= c.r * c.r) continue;
    }
    disk_index[m] = k;
    d[m++] = c;
  }

  double covered = 0;
  for (int k = 0; k < m; ++k) add_arc_coverage(k, edges, d.data(), disk_index.data(), m, covered, gradient);
  for (int e = 0; e < 3; ++e) add_edge_coverage(e, px, py, edges, vertex_index, d.data(), m, n, covered, gradient);
  // Below ~1e-13 of the triangle the difference is round-off (a covered triangle).
  const double v = area - covered > 1e-13 * area ? area - covered : 0.0;
  if (gradient && !(v > 0 && v < area))
    for (int k = 0; k < 2 * n + 6; ++k) gradient[k] = 0;  // clamped: no sensitivity
  return std::clamp(v, 0.0, area);
}

}  // namespace porodem
