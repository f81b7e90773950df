#include "flow/peng_robinson.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flow_test_support.hpp"

namespace porodem {
namespace {

const FluidComponent& component(const std::string& name) {
  if (name == "water") return kWater;
  if (name == "air") return kAir;
  throw std::runtime_error("unknown fluid " + name);
}

EosBranch branch(const std::string& name) {
  return name == "water" ? EosBranch::liquid : EosBranch::vapour;
}

TEST(PengRobinson, ReferenceDensities) {
  const auto rows = test::read_rows("peng_robinson_reference.txt");
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) {
    const PengRobinson eos(component(r[0]), std::stod(r[2]), branch(r[0]));
    const double rho = eos.density(std::stod(r[1]));
    EXPECT_NEAR(rho, std::stod(r[3]), std::stod(r[4])) << r[0];
    EXPECT_NEAR(eos.pressure(rho), std::stod(r[1]), 1e-9 * std::stod(r[1])) << r[0];
  }
}

TEST(PengRobinson, InverseRoundTripOverTheBranch) {
  const PengRobinson water(kWater, 293.15, EosBranch::liquid);
  const PengRobinson air(kAir, 293.15, EosBranch::vapour);
  for (double p : {-50e6, -1e6, 1e3, 1e5, 1e6, 1e7, 1e8, 5e8}) {
    const double rho = water.density(p);
    EXPECT_NEAR(water.pressure(rho), p, 1e-7 * std::fabs(p) + 1e-3) << p;
    EXPECT_GT(rho, water.min_density());
    EXPECT_LT(rho, water.max_density());
  }
  for (double p : {1.0, 1e3, 1e5, 1e6, 1e7, 1e8}) {
    const double rho = air.density(p);
    EXPECT_NEAR(air.pressure(rho), p, 1e-9 * p) << p;
  }
}

TEST(PengRobinson, PressureIncreasesOnTheBranch) {
  const PengRobinson water(kWater, 293.15, EosBranch::liquid);
  double last = -1e300;
  for (int i = 1; i < 1000; ++i) {
    const double rho = water.min_density() + (water.max_density() - water.min_density()) * i / 1000.0;
    const double p = water.pressure(rho);
    EXPECT_GT(p, last);
    last = p;
  }
  EXPECT_LT(water.min_pressure(), -1e6);  // the liquid spinodal is deep in tension
}

TEST(PengRobinson, BulkModulusIsRhoDpDrho) {
  for (auto [c, b, p] : {std::tuple{kWater, EosBranch::liquid, 1e5}, std::tuple{kAir, EosBranch::vapour, 1e5}}) {
    const PengRobinson eos(c, 293.15, b);
    const double rho = eos.density(p);
    const double h = 1e-6 * rho;
    const double fd = rho * (eos.pressure(rho + h) - eos.pressure(rho - h)) / (2 * h);
    EXPECT_NEAR(eos.bulk_modulus(rho), fd, 1e-5 * fd);
  }
  // Air at 0.1 MPa is nearly ideal: K ~ P.
  const PengRobinson air(kAir, 293.15, EosBranch::vapour);
  EXPECT_NEAR(air.bulk_modulus(air.density(1e5)), 1e5, 1e3);
}

TEST(PengRobinson, IdealGasLimit) {
  const PengRobinson air(kAir, 293.15, EosBranch::vapour);
  const double p = 10.0;  // Pa
  const double ideal = p * kAir.molar_mass / (kGasConstant * 293.15);
  EXPECT_NEAR(air.density(p), ideal, 1e-6 * ideal);  // Z - 1 ~ -6e-8 at 10 Pa
}

TEST(PengRobinson, RejectsPressuresOffTheBranch) {
  const PengRobinson water(kWater, 293.15, EosBranch::liquid);
  EXPECT_THROW(water.density(water.min_pressure() - 1e6), std::domain_error);
  EXPECT_THROW(water.density(std::nan("")), std::domain_error);
}

}  // namespace
}  // namespace porodem
