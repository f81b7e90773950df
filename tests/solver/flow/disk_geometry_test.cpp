#include "flow/disk_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flow_test_support.hpp"

namespace porodem {
namespace {

constexpr double kPi = std::numbers::pi;

// Void area by sampling a fine grid over the triangle's bounding box.
double sampled_void(const double px[3], const double py[3], const Disk* d, int n, int grid) {
  const double x0 = std::min({px[0], px[1], px[2]}), x1 = std::max({px[0], px[1], px[2]});
  const double y0 = std::min({py[0], py[1], py[2]}), y1 = std::max({py[0], py[1], py[2]});
  const double hx = (x1 - x0) / grid, hy = (y1 - y0) / grid;
  auto side = [&](int k, double x, double y) {
    const int j = (k + 1) % 3;
    return (px[j] - px[k]) * (y - py[k]) - (py[j] - py[k]) * (x - px[k]);
  };
  const double orient = side(0, px[2], py[2]) > 0 ? 1 : -1;
  long count = 0;
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      const double x = x0 + (i + 0.5) * hx, y = y0 + (j + 0.5) * hy;
      if (orient * side(0, x, y) < 0 || orient * side(1, x, y) < 0 || orient * side(2, x, y) < 0)
        continue;
      bool covered = false;
      for (int k = 0; k < n && !covered; ++k)
        covered = (x - d[k].x) * (x - d[k].x) + (y - d[k].y) * (y - d[k].y) < d[k].r * d[k].r;
      count += !covered;
    }
  return static_cast<double>(count) * hx * hy;
}

TEST(DiskGeometry, SeparateSectorsAnalytic) {
  const double s = 1.0, r = 0.3;
  const double px[3] = {0, s, 0.5 * s}, py[3] = {0, 0, std::sqrt(3.0) / 2 * s};
  const Disk d[3] = {{px[0], py[0], r}, {px[1], py[1], r}, {px[2], py[2], r}};
  const double area = std::sqrt(3.0) / 4 * s * s;
  EXPECT_NEAR(triangle_void_area(px, py, d, 3), area - 0.5 * kPi * r * r, 1e-14);
  // Clockwise order gives the same.
  const double qx[3] = {px[0], px[2], px[1]}, qy[3] = {py[0], py[2], py[1]};
  EXPECT_NEAR(triangle_void_area(qx, qy, d, 3), area - 0.5 * kPi * r * r, 1e-14);
}

TEST(DiskGeometry, CoveredTriangleHasNoVoid) {
  const double px[3] = {0, 1, 0.5}, py[3] = {0, 0, 0.8};
  const Disk d[1] = {{0.5, 0.3, 2.0}};
  EXPECT_EQ(triangle_void_area(px, py, d, 1), 0.0);
}

TEST(DiskGeometry, OverlapsAgainstSampling) {
  test::Random rng(3);
  for (int c = 0; c < 30; ++c) {
    const double px[3] = {0, 1, rng.uniform(0.1, 0.9)};
    const double py[3] = {0, rng.uniform(-0.2, 0.2), rng.uniform(0.4, 1.2)};
    Disk d[6];
    int n = 0;
    for (int k = 0; k < 3; ++k) d[n++] = {px[k], py[k], rng.uniform(0.3, 0.8)};
    // Neighbours across the edges reaching into the triangle.
    for (int k = 0; k < 3; ++k) {
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      const double mx = 0.5 * (px[a] + px[b]), my = 0.5 * (py[a] + py[b]);
      const double cx = (px[0] + px[1] + px[2]) / 3, cy = (py[0] + py[1] + py[2]) / 3;
      d[n++] = {mx + rng.uniform(0.3, 0.8) * (mx - cx), my + rng.uniform(0.3, 0.8) * (my - cy),
                rng.uniform(0.2, 0.5)};
    }
    const double exact = triangle_void_area(px, py, d, n);
    const double sampled = sampled_void(px, py, d, n, 1200);
    EXPECT_NEAR(exact, sampled, 2e-4) << "case " << c;
  }
}

TEST(DiskGeometry, VoidGradientMatchesFiniteDifferences) {
  test::Random rng(13);
  for (int c = 0; c < 20; ++c) {
    double px[3] = {0, 1, rng.uniform(0.2, 0.8)};
    double py[3] = {0, rng.uniform(-0.1, 0.1), rng.uniform(0.6, 1.0)};
    Disk d[4];
    for (int k = 0; k < 3; ++k) d[k] = {px[k], py[k], rng.uniform(0.35, 0.6)};
    d[3] = {0.5, -0.45, 0.5};  // a neighbour across the bottom edge
    const int n = 4;
    double g[2 * n + 6];
    triangle_void_area(px, py, d, n, g);
    // Particle k moves its disk (and, for k < 3, its triangle corner) together.
    const double h = 1e-6;
    for (int k = 0; k < n; ++k)
      for (int axis = 0; axis < 2; ++axis) {
        auto shifted = [&](double s) {
          double qx[3] = {px[0], px[1], px[2]}, qy[3] = {py[0], py[1], py[2]};
          Disk e[4] = {d[0], d[1], d[2], d[3]};
          (axis ? e[k].y : e[k].x) += s;
          if (k < 3) (axis ? qy[k] : qx[k]) += s;
          return triangle_void_area(qx, qy, e, n);
        };
        const double fd = (shifted(h) - shifted(-h)) / (2 * h);
        const double an = g[2 * k + axis] + (k < 3 ? g[2 * n + 2 * k + axis] : 0.0);
        EXPECT_NEAR(an, fd, 1e-6) << "case " << c << " particle " << k << " axis " << axis;
      }
  }
}

}  // namespace
}  // namespace porodem
