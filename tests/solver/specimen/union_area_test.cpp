// The exact union-of-disks area (void fraction) against closed forms and a fine raster.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "solver/test_support.hpp"
#include "specimen/portable_random.hpp"
#include "specimen/specimen.hpp"
#include "specimen/union_area.hpp"

namespace porodem {
namespace {

double lens_area(double r1, double r2, double d) {
  const double a1 = std::acos((d * d + r1 * r1 - r2 * r2) / (2 * d * r1));
  const double a2 = std::acos((d * d + r2 * r2 - r1 * r1) / (2 * d * r2));
  return r1 * r1 * (a1 - std::sin(2 * a1) / 2) + r2 * r2 * (a2 - std::sin(2 * a2) / 2);
}

TEST(UnionArea, ClosedForms) {
  const double tol = test::reference()["union_area"]["closed_form_rel_tolerance"].get<double>();
  const double pi = std::numbers::pi;
  {  // One disk inside.
    const double x[] = {0.5}, y[] = {0.5}, r[] = {0.2};
    EXPECT_NEAR(union_area_in_box(x, y, r, 1, 1, 1), pi * 0.04, tol * pi * 0.04);
  }
  {  // Centred on the edge: half the disk; on a corner: a quarter.
    const double x[] = {0.0, 1.0}, y[] = {0.5, 1.0}, r[] = {0.2, 0.1};
    const double want = pi * 0.04 / 2 + pi * 0.01 / 4;
    EXPECT_NEAR(union_area_in_box(x, y, r, 2, 1, 1), want, tol * want);
  }
  {  // Two overlapping disks: sum minus lens.
    const double x[] = {0.4, 0.65}, y[] = {0.5, 0.55}, r[] = {0.2, 0.15};
    const double d = std::hypot(0.25, 0.05);
    const double want = pi * (0.04 + 0.0225) - lens_area(0.2, 0.15, d);
    EXPECT_NEAR(union_area_in_box(x, y, r, 2, 1, 1), want, tol * want);
  }
  {  // A disk inside another one adds nothing; a duplicate neither.
    const double x[] = {0.5, 0.55, 0.5}, y[] = {0.5, 0.5, 0.5}, r[] = {0.2, 0.05, 0.2};
    EXPECT_NEAR(union_area_in_box(x, y, r, 3, 1, 1), pi * 0.04, tol * pi * 0.04);
  }
}

TEST(UnionArea, AgreesWithFineRaster) {
  const auto& ref = test::reference()["union_area"];
  const int cells = ref["raster_cells_per_side"].get<int>();
  // 60 strongly overlapping disks in a unit box, some cut by the edges.
  PortableRandom rng(11);
  std::vector<double> x, y, r;
  for (int i = 0; i < 60; ++i) {
    x.push_back(rng.uniform(0.0, 1.0));
    y.push_back(rng.uniform(0.0, 1.0));
    r.push_back(rng.uniform(0.04, 0.09));
  }
  const double exact = union_area_in_box(x.data(), y.data(), r.data(), x.size(), 1, 1);
  long inside = 0;
  for (int iy = 0; iy < cells; ++iy) {
    const double py = (iy + 0.5) / cells;
    for (int ix = 0; ix < cells; ++ix) {
      const double px = (ix + 0.5) / cells;
      for (std::size_t k = 0; k < x.size(); ++k) {
        const double dx = px - x[k], dy = py - y[k];
        if (dx * dx + dy * dy <= r[k] * r[k]) {
          ++inside;
          break;
        }
      }
    }
  }
  const double raster = static_cast<double>(inside) / (static_cast<double>(cells) * cells);
  EXPECT_NEAR(exact, raster, ref["raster_tolerance"].get<double>());
  EXPECT_GT(exact, 0.3);
  EXPECT_LT(exact, 0.9);
}

}  // namespace
}  // namespace porodem
