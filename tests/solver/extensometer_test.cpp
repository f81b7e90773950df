// The virtual extensometer reads a homogeneous strain exactly and ignores what happens
// outside its gauge lines.
#include <gtest/gtest.h>

#include <vector>

#include "extensometer.hpp"

namespace porodem {
namespace {

TEST(Extensometer, ReadsAHomogeneousStrainExactly) {
  // A column of particles every 0.5 from 0 to 50.
  std::vector<double> y;
  for (int k = 0; k <= 100; ++k) y.push_back(0.5 * k);
  const Extensometer g = place_extensometer(y.data(), y.size(), 50.0, 20.0, 0.6);
  ASSERT_TRUE(g.valid());
  EXPECT_EQ(g.lower.size(), 3u);  // 14.5, 15, 15.5
  EXPECT_EQ(g.upper.size(), 3u);  // 34.5, 35, 35.5
  EXPECT_DOUBLE_EQ(g.length0, 20.0);
  std::vector<double> moved = y;
  for (double& v : moved) v *= 1.0 + 1e-4;  // uniform stretch about y = 0
  EXPECT_NEAR(gauge_strain(g, moved.data()), 1e-4, 1e-15);
}

TEST(Extensometer, IgnoresDeformationOutsideTheGauge) {
  std::vector<double> y;
  for (int k = 0; k <= 100; ++k) y.push_back(0.5 * k);
  const Extensometer g = place_extensometer(y.data(), y.size(), 50.0, 20.0, 0.6);
  std::vector<double> moved = y;
  for (double& v : moved)
    if (v > 40.0) v += 0.3;  // the top quarter moves as a block: the boundary sees it
  EXPECT_DOUBLE_EQ(gauge_strain(g, moved.data()), 0.0);
}

TEST(Extensometer, EmptyGaugeReadsZero) {
  const std::vector<double> y = {1.0, 2.0};
  const Extensometer g = place_extensometer(y.data(), y.size(), 50.0, 20.0, 0.1);
  EXPECT_FALSE(g.valid());
  EXPECT_EQ(gauge_strain(g, y.data()), 0.0);
}

}  // namespace
}  // namespace porodem
