#include "specimen/union_area.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "dem/cell_grid.hpp"

namespace porodem {
namespace {

struct Pt {
  double x, y;
};

// Signed area of disk(0, r) ∩ triangle(0, a, b): split the segment ab where it crosses
// the circle; inner pieces add a triangle, outer pieces a circular sector.
double disk_triangle_area(Pt a, Pt b, double r) {
  const double r2 = r * r;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double qa = dx * dx + dy * dy;
  if (qa == 0.0) return 0.0;
  const double qb = a.x * dx + a.y * dy;  // half the linear coefficient
  const double qc = a.x * a.x + a.y * a.y - r2;
  double ts[4] = {0.0, 0.0, 0.0, 1.0};
  int nt = 1;
  const double disc = qb * qb - qa * qc;
  if (disc > 0) {
    const double sq = std::sqrt(disc);
    const double t1 = (-qb - sq) / qa, t2 = (-qb + sq) / qa;
    if (t1 > 0 && t1 < 1) ts[nt++] = t1;
    if (t2 > 0 && t2 < 1) ts[nt++] = t2;
  }
  ts[nt++] = 1.0;
  double area = 0;
  for (int k = 0; k + 1 < nt; ++k) {
    const Pt p{a.x + ts[k] * dx, a.y + ts[k] * dy};
    const Pt q{a.x + ts[k + 1] * dx, a.y + ts[k + 1] * dy};
    const double tm = 0.5 * (ts[k] + ts[k + 1]);
    const double mx = a.x + tm * dx, my = a.y + tm * dy;
    const double cross = p.x * q.y - p.y * q.x;
    if (mx * mx + my * my <= r2) {
      area += 0.5 * cross;
    } else {
      area += 0.5 * r2 * std::atan2(cross, p.x * q.x + p.y * q.y);
    }
  }
  return area;
}

// Keep the part of the convex polygon `poly` with nx*x + ny*y <= c.
void clip(std::vector<Pt>& poly, std::vector<Pt>& out, double nx, double ny, double c) {
  out.clear();
  const std::size_t m = poly.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Pt p = poly[k], q = poly[(k + 1) % m];
    const double fp = nx * p.x + ny * p.y - c, fq = nx * q.x + ny * q.y - c;
    if (fp <= 0) out.push_back(p);
    if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) {
      const double t = fp / (fp - fq);
      out.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
    }
  }
  poly.swap(out);
}

}  // namespace

double union_area_in_box(const double* x, const double* y, const double* r, std::size_t n,
                         double width, double height) {
  if (n == 0) return 0.0;
  const double r_max = *std::max_element(r, r + n);
  CellGrid grid;
  grid.build(x, y, n, 2.0 * r_max);
  std::vector<Pt> poly, scratch;
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = x[i], yi = y[i], ri = r[i];
    poly = {{0, 0}, {width, 0}, {width, height}, {0, height}};
    bool empty = false;
    grid.for_each_near(xi, yi, [&](std::int32_t jj) {
      const auto j = static_cast<std::size_t>(jj);
      if (j == i || empty || poly.empty()) return;
      const double dx = x[j] - xi, dy = y[j] - yi, rs = ri + r[j];
      const double d2 = dx * dx + dy * dy;
      if (d2 >= rs * rs) return;
      if (d2 == 0.0) {
        // Coincident centres: the larger disk owns everything (the lower index on a tie).
        if (r[j] > ri || (r[j] == ri && j < i)) empty = true;
        return;
      }
      // Power of p wrt i <= power wrt j  <=>  2 p.(cj - ci) <= |cj|^2 - |ci|^2 + ri^2 - rj^2.
      // Written relative to centre i to keep the numbers small.
      const double c = 0.5 * (d2 + ri * ri - r[j] * r[j]);
      // In coordinates relative to ci: (p - ci).(d) <= c.
      clip(poly, scratch, dx, dy, c + dx * xi + dy * yi);
    });
    if (empty || poly.size() < 3) continue;
    double a = 0;
    const std::size_t m = poly.size();
    for (std::size_t k = 0; k < m; ++k) {
      const Pt p{poly[k].x - xi, poly[k].y - yi};
      const Pt q{poly[(k + 1) % m].x - xi, poly[(k + 1) % m].y - yi};
      a += disk_triangle_area(p, q, ri);
    }
    total += a;
  }
  return total;
}

}  // namespace porodem
