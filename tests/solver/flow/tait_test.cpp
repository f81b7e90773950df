// Tait liquid (solver/flow/tait.hpp): water's density and bulk modulus at the reference
// state, the inverse, the slope, and its use in the equal-pressure state (B23).
#include "flow/tait.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flow/pore_mass_balance.hpp"

namespace porodem {
namespace {

TEST(Tait, WaterAtTheReferenceState) {
  const Tait t;
  EXPECT_DOUBLE_EQ(t.density(0.1e6), 998.21);
  EXPECT_NEAR(t.bulk_modulus(998.21), 2.18e9, 1e-9 * 2.18e9);
  // Against Peng-Robinson's 7.25 GPa: the measured compressibility is about 3.3 times larger.
  const PengRobinson pr(kWater, 293.15, EosBranch::liquid);
  EXPECT_NEAR(pr.bulk_modulus(pr.density(0.1e6)) / t.bulk_modulus(998.21), 3.3, 0.1);
}

TEST(Tait, InverseAndSlope) {
  const Tait t;
  for (double p : {-100e6, -1e6, 2339.0, 0.1e6, 10e6, 500e6}) {
    const double rho = t.density(p);
    EXPECT_NEAR(t.pressure(rho), p, 1e-9 * std::fabs(p) + 1e-6);
    double pv = 0, dp = 0;
    t.pressure_and_slope(rho, pv, dp);
    const double h = 1e-6 * rho;
    EXPECT_NEAR(dp, (t.pressure(rho + h) - t.pressure(rho - h)) / (2 * h), 1e-6 * dp);
  }
  EXPECT_THROW(t.density(-400e6), std::domain_error);
}

TEST(Tait, SelectedLiquidGivesTheEqualPressureState) {
  const PhaseEos eos(PhaseModel{293.15, LiquidEosKind::tait, false});
  const double v = 1e-8, rq = eos.liquid.density(1e5), rp = eos.gas.density(1e5);
  EXPECT_DOUBLE_EQ(rq, 998.21);
  const auto s = equal_pressure_state(eos, 0.7 * v * rq, 0.3 * v * rp, v, 0.5);
  EXPECT_NEAR(s.liquid_fraction, 0.7, 1e-9);
  EXPECT_NEAR(s.pressure, 1e5, 1e-3);
  // Liquid only, 0.1 % stretched: Delta P = -K dV / V = -2.18 MPa to first order.
  const auto q = equal_pressure_state(eos, v * rq, 0.0, 1.001 * v, 1.0);
  EXPECT_NEAR(q.pressure - 1e5, -2.18e6, 0.02 * 2.18e6);
}

}  // namespace
}  // namespace porodem
