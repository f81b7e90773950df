// The undrained pressure between flow solves (flow/undrained_pressure.hpp): the linearised
// law, its cavitation kink both ways, the linear bound, which cells follow, the forces'
// virtual work and the Gershgorin bound, on one pore whose gradients are set by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "flow/undrained_pressure.hpp"

namespace porodem {
namespace {

constexpr double kVolume = 1e-8;       // [m3]
constexpr double kCompliance = 5e-10;  // 1 / (2 GPa) [1/Pa]
constexpr double kP0 = 1e5, kPcav = 2339.0, kThickness = 1.4e-3;
constexpr double kStiff = 100 * kCompliance;  // follow cells at least 1/100 as stiff as water [1/Pa]

// One pore of three particles (0, 1, 2) with dV/dx = (gx, gy) per particle, one cell.
struct OnePore {
  PoreGeometry g;
  FluidCells cells;
  std::vector<std::int32_t> pore_cell{0};
  std::vector<double> x{0, 1e-3, 0}, y{0, 0, 1e-3}, r{5e-4, 5e-4, 5e-4};
  Cavitation cav;
  const double gx[3] = {-2e-4, 3e-4, -1e-4}, gy[3] = {-1e-4, -1e-4, 2e-4};

  OnePore() {
    g.volume_particle = {0, 1, 2, -1, -1, -1};
    g.volume_gradient.assign(12, 0.0);
    for (int k = 0; k < 3; ++k) {
      g.volume_gradient[2 * k] = gx[k];
      g.volume_gradient[2 * k + 1] = gy[k];
    }
    cells.resize(1);
    cells.volume[0] = kVolume;
    cells.water_mass[0] = 998 * kVolume;
    cells.liquid_fraction[0] = 1.0;
    cells.pressure[0] = kP0;
    cells.compliance[0] = kCompliance;
    cav.enabled = true;
    cav.pressure = kPcav;
    cav.gas_pressure = kPcav;
    cav.liquid_compliance = kCompliance;
    cav.air_density = 0.028;  // air at p_cav, 20 C [kg/m3]
  }
  ParticleCoordinates coordinates() const { return {x, y, r}; }
  // The cell as a cavity at p_cav holding vapour (and `air` [kg] of air).
  void make_cavity(double air = 0) {
    cells.pressure[0] = kPcav;
    cells.vapour_mass[0] = 1e-15;
    cells.air_mass[0] = air;
    cells.liquid_fraction[0] = 0.9;
  }
  CellGradients gradients;
  void start(UndrainedTracking& t, double vapour_volume = 0) {
    const std::vector<double> vapour{vapour_volume};
    gather_cell_gradients(g, pore_cell, 1, gradients);
    start_undrained_tracking(cells, vapour, cav, kStiff, coordinates(), t);
  }
  UndrainedFollow follow_result(UndrainedTracking& t) {
    return follow_undrained(cells, gradients, cav, coordinates(), kThickness, t);
  }
  bool follow(UndrainedTracking& t) { return follow_result(t) == UndrainedFollow::followed; }
};

TEST(UndrainedPressure, LiquidCellFollowsItsVolumeAndPushesByVirtualWork) {
  OnePore c;
  UndrainedTracking t;
  c.start(t);
  ASSERT_EQ(t.cells.size(), 1u);
  c.x[1] += 1e-12;  // dV = 3e-4 x 1e-12 = 3e-16 m3 (x: 1e-3 + 1e-12 is exact to ~1e-7)
  ASSERT_TRUE(c.follow(t));
  const double dp = -3e-16 / (kVolume * kCompliance);  // -60 Pa
  EXPECT_NEAR(t.pressure_change[0], dp, 1e-6 * std::fabs(dp));
  EXPECT_NEAR(t.volume_weighted_pressure_change, kVolume * dp, 1e-6 * std::fabs(kVolume * dp));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(t.force[2 * k], kThickness * dp * c.gx[k], 1e-6 * std::fabs(kThickness * dp * c.gx[k]));
    EXPECT_NEAR(t.force[2 * k + 1], kThickness * dp * c.gy[k], 1e-6 * std::fabs(kThickness * dp * c.gy[k]));
  }
  // Back where it was: no change (the law is about the solve's state, not incremental).
  c.x[1] -= 1e-12;
  ASSERT_TRUE(c.follow(t));
  EXPECT_EQ(t.pressure_change[0], 0.0);
  // A rigid motion changes no volume when the gradients sum to zero (they do here), up to
  // the positions' rounding (~1e-19 m, x 3e-4 m3/m x 2e17 Pa/m3).
  for (auto& v : c.x) v += 1e-9;
  ASSERT_TRUE(c.follow(t));
  EXPECT_NEAR(t.pressure_change[0], 0.0, 1e-4);
}

TEST(UndrainedPressure, StretchedPastTheCavitationPressureItStaysThere) {
  OnePore c;
  UndrainedTracking t;
  c.start(t);
  // -1e5 Pa would need dV = 5e-13 m3; twice that (still 1e-4 V) opens a cavity at p_cav.
  c.x[1] += 2 * 5e-13 / 3e-4;
  ASSERT_TRUE(c.follow(t));
  EXPECT_NEAR(kP0 + t.pressure_change[0], kPcav, 1e-6 * kP0);
  // Without cavitation the water is stretched linearly (the paper's model).
  c.cav.enabled = false;
  ASSERT_TRUE(c.follow(t));
  EXPECT_NEAR(t.pressure_change[0], -2e5, 1e-6 * 2e5);
}

// A cavity squeezed past its vapour volume closes within the step: without air, or with a
// trace (1e-18 kg: 3.6e-17 m3 at p_cav, 7 Pa squeezed into the water), the water is then
// compressed by the rest; with air (1e-15 kg: 3.6e-14 m3), the water and the air together
// (closed_cavity_pressure), with no solve asked for.
TEST(UndrainedPressure, CavitySqueezedPastItsVapourClosesOntoItsWaterAndAir) {
  for (const double air : {0.0, 1e-18, 1e-15}) {
    SCOPED_TRACE(air);
    OnePore c;
    c.make_cavity(air);
    UndrainedTracking t;
    const double vapour = 1e-12;  // [m3]
    c.start(t, vapour);
    ASSERT_EQ(t.cells.size(), 1u);
    // Half the vapour volume squeezed out: still a cavity at p_cav.
    c.x[1] -= 0.5 * vapour / 3e-4;
    ASSERT_TRUE(c.follow(t));
    EXPECT_EQ(t.pressure_change[0], 0.0);
    // The vapour volume and 2 % of it more: the air (3.6e-14 m3) is squeezed to about half.
    c.x[1] -= 0.52 * vapour / 3e-4;
    ASSERT_TRUE(c.follow(t));
    const double squeezed = 0.02 * vapour;
    if (air > 1e-16) {
      const double va = air / c.cav.air_density;
      const double p = closed_cavity_pressure(squeezed, va, kVolume - vapour - va, kCompliance, kPcav);
      EXPECT_NEAR(t.pressure_change[0], p - kPcav, 1e-5 * (p - kPcav));
      // Softer than the water alone, and at least what the air alone would reach at the
      // water's share: between the two springs.
      EXPECT_LT(t.pressure_change[0], squeezed / (kVolume * kCompliance));
      EXPECT_GT(t.pressure_change[0], kPcav * squeezed / va);
    } else {
      const double dp = squeezed / (kVolume * kCompliance);
      EXPECT_NEAR(t.pressure_change[0], dp, 1e-5 * dp);
    }
  }
}

// The closed cavity's law: the defining equation s = V_a (1 - p_g / P) + V_w C (P - p_g)
// holds at the root, its two ends are Boyle's law and the water's line, and it is monotone.
TEST(UndrainedPressure, ClosedCavityPressureSolvesTheAirAndWaterBalance) {
  const double va = 3.6e-14, vw = kVolume, pg = kPcav;
  // No water compliance: Boyle, p_g V_a / (V_a - s).
  EXPECT_NEAR(closed_cavity_pressure(0.5 * va, va, vw, 0.0, pg), 2 * pg, 1e-12 * pg);
  // No air: the water's line.
  EXPECT_NEAR(closed_cavity_pressure(1e-13, 0.0, vw, kCompliance, pg), pg + 1e-13 / (vw * kCompliance), 1e-9 * pg);
  EXPECT_EQ(closed_cavity_pressure(0.0, va, vw, kCompliance, pg), pg);
  double last = pg;
  for (const double s : {1e-16, 1e-15, 1e-14, 3e-14, 3.6e-14, 1e-13, 1e-12}) {
    SCOPED_TRACE(s);
    const double p = closed_cavity_pressure(s, va, vw, kCompliance, pg);
    const double balance = va * (1 - pg / p) + vw * kCompliance * (p - pg);
    EXPECT_NEAR(balance, s, 1e-9 * s);
    EXPECT_GT(p, last);
    last = p;
  }
}

TEST(UndrainedPressure, VolumeChangeBeyondTheLinearBoundAsksForASolve) {
  OnePore c;
  UndrainedTracking t;
  c.start(t);
  c.x[1] += 0.9 * kLinearVolumeChange * kVolume / 3e-4;
  EXPECT_TRUE(c.follow(t));
  c.x[1] += 0.2 * kLinearVolumeChange * kVolume / 3e-4;
  EXPECT_EQ(c.follow_result(t), UndrainedFollow::beyond_linear_range);
}

TEST(UndrainedPressure, GrowingCavityNeedsNoSolveButItsCompressionIsBounded) {
  OnePore c;
  c.make_cavity();
  UndrainedTracking t;
  c.start(t, 0.5 * kVolume);
  ASSERT_EQ(t.cells.size(), 1u);
  // Opened by 50 linear ranges: still at p_cav, no solve asked for.
  c.x[1] += 50 * kLinearVolumeChange * kVolume / 3e-4;
  EXPECT_EQ(c.follow_result(t), UndrainedFollow::followed);
  EXPECT_EQ(t.pressure_change[0], 0.0);
  // Squeezed by 1.1 linear ranges from the solve's volume: the linearisation's range again.
  c.x[1] -= 51.1 * kLinearVolumeChange * kVolume / 3e-4;
  EXPECT_EQ(c.follow_result(t), UndrainedFollow::beyond_linear_range);
}

TEST(UndrainedPressure, CompliantOrHeldCellsKeepTheirSolvedPressure) {
  OnePore c;
  EXPECT_TRUE(follows_undrained(c.cells, 0, kStiff));
  c.cells.air_mass[0] = 1e-20;  // a trace of air: still nearly as stiff as water
  c.cells.liquid_fraction[0] = 1 - 1e-9;
  EXPECT_TRUE(follows_undrained(c.cells, 0, kStiff));
  c.cells.compliance[0] = 1e-5;  // half air at 0.1 MPa: K ~ 0.1 MPa
  EXPECT_FALSE(follows_undrained(c.cells, 0, kStiff));
  UndrainedTracking t;
  c.start(t);
  EXPECT_FALSE(t.active());
  c.cells.compliance[0] = kCompliance;
  c.cells.held[0] = 1;
  EXPECT_FALSE(follows_undrained(c.cells, 0, kStiff));
  c.cells.held[0] = 0;
  c.cells.vapour_mass[0] = 1e-15;  // every cavity follows: at p_cav until it closes
  c.cells.compliance[0] = 1e-5;
  EXPECT_TRUE(follows_undrained(c.cells, 0, kStiff));
}

TEST(UndrainedPressure, StiffnessBoundIsGershgorinsRowSum) {
  OnePore c;
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum += std::fabs(c.gx[k]) + std::fabs(c.gy[k]);
  // Particle 1 has the largest |g|_1 (4e-4).
  const double expected = kThickness / (kVolume * kCompliance) * 4e-4 * sum;
  gather_cell_gradients(c.g, c.pore_cell, 1, c.gradients);
  EXPECT_NEAR(undrained_particle_stiffness(c.cells, c.gradients, kStiff, 3, kThickness), expected, 1e-9 * expected);
  // It bounds the true largest eigenvalue of (t / (V C)) g g^T, t |g|^2 / (V C).
  double g2 = 0;
  for (int k = 0; k < 3; ++k) g2 += c.gx[k] * c.gx[k] + c.gy[k] * c.gy[k];
  EXPECT_GE(expected, kThickness * g2 / (kVolume * kCompliance));
}

}  // namespace
}  // namespace porodem
