// The flow between two flow solves (flow/flow_between_solves.hpp) on two cells joined by one
// channel, where the implicit step has a closed form: undrained for a short time, the volume
// change shared for a long one, the storage-weighted pressure (the water's volume)
// conserved, fixed cells at p_cav, the forces' virtual work, and P_s left as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flow/flow_between_solves.hpp"

namespace porodem {
namespace {

constexpr double kP0 = 1e5, kPcav = 2339.0, kThickness = 1.4e-3;
constexpr double kVolumeA = 1e-8, kVolumeB = 3e-8;        // [m3]
constexpr double kCompliance = 5e-10;                     // 1 / (2 GPa) [1/Pa]
constexpr double kConductance = 1e-16;                    // G [m3/(Pa s)]
constexpr double kGx = 2e-4, kGy = -1e-4;                 // dV_A/dx of particle 0 [m3/m]

// Cells A (0) and B (1) of water at P0 joined by one channel; A's volume depends on
// particle 0 alone, B's on no particle; both follow (the tracking set by hand).
struct TwoCells {
  FluidCells cells;
  FluidChannels channels;
  CellGradients gradients;
  UndrainedTracking t;
  FlowBetweenSolves scratch;

  TwoCells() {
    cells.resize(2);
    cells.volume = {kVolumeA, kVolumeB};
    cells.pressure = {kP0, kP0};
    cells.compliance = {kCompliance, kCompliance};
    cells.liquid_fraction = {1.0, 1.0};
    channels.resize(1);
    channels.cell_a = {0};
    channels.cell_b = {1};
    channels.conductance = {kConductance};
    gradients.start = {0, 1, 1};
    gradients.particle = {0};
    gradients.gradient = {kGx, kGy};
    t.cells = {0, 1};
    t.pressure_change = {0.0, 0.0};
    t.storage = {kVolumeA * kCompliance, kVolumeB * kCompliance};
    t.force.assign(2, 0.0);
  }
  // A squeezed undrained by dp [Pa]; B unchanged.
  void squeeze_a(double dp) { t.pressure_change[0] = dp; }
  void follow(double tau) { follow_with_flow(tau, cells, channels, gradients, kThickness, scratch, t); }
  // P_A - P_s,A from the force on particle 0 (F = t dP grad).
  double change_a() const { return t.force[0] / (kThickness * kGx); }
};

// The implicit step's closed form for two cells: s_i (P_i - P*_i) = G tau (P_j - P_i).
void two_cell_step(double tau, double star_a, double star_b, double& pa, double& pb) {
  const double sa = kVolumeA * kCompliance, sb = kVolumeB * kCompliance, g = kConductance * tau;
  const double det = sa * sb + g * (sa + sb);  // (sa + g)(sb + g) - g^2, without the cancellation
  pa = ((sb + g) * sa * star_a + g * sb * star_b) / det;
  pb = (g * sa * star_a + (sa + g) * sb * star_b) / det;
}

TEST(FlowBetweenSolves, ShortTimeIsUndrainedLongTimeSharesTheVolumeChange) {
  const double dp = 2e5;
  // Time scale of the pair: s_A s_B / (G (s_A + s_B)) = 3.75e-2 s with these values.
  for (const double tau : {1e-9, 3.75e-2, 3.75}) {
    SCOPED_TRACE(tau);
    TwoCells c;
    c.squeeze_a(dp);
    c.follow(tau);
    double pa = 0, pb = 0;
    two_cell_step(tau, kP0 + dp, kP0, pa, pb);
    EXPECT_NEAR(c.change_a(), pa - kP0, 1e-9 * dp);
    // The mean pressure's share: V_A dP_A + V_B dP_B.
    EXPECT_NEAR(c.t.volume_weighted_pressure_change, kVolumeA * (pa - kP0) + kVolumeB * (pb - kP0), 1e-9 * kVolumeA * dp);
    // The flow moves water, it does not make it: sum s_i (P_i - P*_i) = 0.
    EXPECT_NEAR(kVolumeA * kCompliance * (pa - kP0 - dp) + kVolumeB * kCompliance * (pb - kP0), 0.0,
                1e-12 * kVolumeA * kCompliance * dp);
  }
  TwoCells shortly, long_after;
  shortly.squeeze_a(dp);
  shortly.follow(1e-9);
  EXPECT_NEAR(shortly.change_a(), dp, 1e-6 * dp);  // undrained
  long_after.squeeze_a(dp);
  long_after.follow(3.75e3);  // 1e5 time scales: shared to about 1e-5
  EXPECT_NEAR(long_after.change_a(), dp * kVolumeA / (kVolumeA + kVolumeB), 1e-4 * dp);  // shared
  // The solve's state is as it was: P_s, C and the cavities.
  EXPECT_EQ(long_after.cells.pressure[0], kP0);
  EXPECT_EQ(long_after.cells.compliance[0], kCompliance);
  EXPECT_EQ(long_after.cells.vapour_mass[0], 0.0);
}

TEST(FlowBetweenSolves, ForcesAreTheVirtualWorkOfThePressureChange) {
  TwoCells c;
  c.squeeze_a(1e5);
  c.follow(3.75e-2);
  double pa = 0, pb = 0;
  two_cell_step(3.75e-2, kP0 + 1e5, kP0, pa, pb);
  EXPECT_NEAR(c.t.force[0], kThickness * (pa - kP0) * kGx, 1e-12);
  EXPECT_NEAR(c.t.force[1], kThickness * (pa - kP0) * kGy, 1e-12);
}

TEST(FlowBetweenSolves, ACellHeldAtTheCavitationPressureDrainsItsNeighbour) {
  // B is an open cavity at p_cav (infinite storage): fixed; A, squeezed, drains into it.
  TwoCells c;
  c.cells.pressure[1] = kPcav;
  c.cells.vapour_mass[1] = 1e-15;
  c.t.storage[1] = std::numeric_limits<double>::infinity();
  c.squeeze_a(1e5);
  c.follow(1e5);
  EXPECT_NEAR(c.change_a(), kPcav - kP0, 1e-6 * kP0);  // to p_cav, the cavity's pressure
  EXPECT_EQ(c.cells.vapour_mass[1], 1e-15);
  // Water stretched to p_cav by the follow is held there the same way, vapour or not.
  TwoCells d;
  d.t.storage[1] = std::numeric_limits<double>::infinity();
  d.t.pressure_change[1] = kPcav - kP0;
  d.follow(1e5);
  EXPECT_NEAR(d.change_a(), kPcav - kP0, 1e-6 * kP0);
  EXPECT_NEAR(d.t.volume_weighted_pressure_change, (kVolumeA + kVolumeB) * (kPcav - kP0), 1e-6 * kVolumeB * kP0);
}

TEST(FlowBetweenSolves, ACavityClosedOnItsAirIsAsSoftAsItsLaw) {
  // A closed cavity's storage (its air's isotherm) is far larger than water's: a squeezed
  // neighbour drains into it as into a soft cell, and it barely rises.
  TwoCells c;
  const double soft = 1e4 * kVolumeB * kCompliance;
  c.t.storage[1] = soft;
  c.cells.vapour_mass[1] = 1e-15;  // a cavity at the solve: followed by its law, not fixed
  c.squeeze_a(1e5);
  c.follow(1e5);
  const double sa = kVolumeA * kCompliance;
  EXPECT_NEAR(c.change_a(), 1e5 * sa / (sa + soft), 1e-6 * 1e5);
}

TEST(FlowBetweenSolves, RefusesANonPositiveTime) {
  TwoCells c;
  EXPECT_THROW(c.follow(0.0), std::invalid_argument);
}

}  // namespace
}  // namespace porodem
