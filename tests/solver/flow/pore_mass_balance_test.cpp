#include "flow/pore_mass_balance.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flow/two_layer_channel.hpp"
#include "flow_test_support.hpp"

namespace porodem {
namespace {

using test::eos;
using test::TwoPores;

TEST(EqualPressureState, SolvesB23AtRandomStates) {
  const double tol = test::read_values("pore_fluid_reference.txt").at("equal_pressure_tolerance");
  test::Random rng(5);
  const double rq0 = eos().liquid.density(1e5), rp0 = eos().gas.density(1e5);
  for (int c = 0; c < 2000; ++c) {
    const double v = std::pow(10.0, rng.uniform(-10, -7));
    const double alpha = rng.uniform();
    // Around 0.1 MPa, with both phases compressed or expanded by up to a few percent.
    const double mq = alpha * v * rq0 * rng.uniform(0.995, 1.005);
    const double mp = (1 - alpha) * v * rp0 * rng.uniform(0.5, 3.0);
    const auto s = equal_pressure_state(eos(), mq, mp, v, rng.uniform());
    ASSERT_GE(s.liquid_fraction, 0.0);
    ASSERT_LE(s.liquid_fraction, 1.0);
    const double pq = eos().liquid.pressure(s.liquid_density), pp = eos().gas.pressure(s.gas_density);
    EXPECT_NEAR(pq, pp, tol * std::fabs(pp) + 1e-6) << "case " << c;
    EXPECT_NEAR(s.liquid_density * s.liquid_fraction * v, mq, 1e-12 * mq);
    EXPECT_NEAR(s.gas_density * (1 - s.liquid_fraction) * v, mp, 1e-12 * mp);
    EXPECT_NEAR(s.pressure, pq, 1e-9 * std::fabs(pq) + 1e-6);
  }
}

TEST(EqualPressureState, SinglePhaseAndTinyGas) {
  const double v = 1e-8, rq = eos().liquid.density(1e5), rp = eos().gas.density(1e5);
  const auto liquid = equal_pressure_state(eos(), rq * v, 0.0, v, 0.3);
  EXPECT_EQ(liquid.liquid_fraction, 1.0);
  EXPECT_NEAR(liquid.pressure, 1e5, 1e-3);
  const auto gas = equal_pressure_state(eos(), 0.0, rp * v, v, 0.3);
  EXPECT_EQ(gas.liquid_fraction, 0.0);
  EXPECT_NEAR(gas.pressure, 1e5, 1e-6);
  // A trace of gas: the liquid fraction is just below 1 and the pressure is that of the gas
  // squeezed into what the liquid leaves.
  const auto trace = equal_pressure_state(eos(), 0.999 * rq * v, 1e-9 * rp * v, v, 1.0);
  EXPECT_LT(trace.liquid_fraction, 1.0);
  EXPECT_GT(trace.liquid_fraction, 0.998);
  // The liquid relaxes to nearly zero pressure and the gas fills the rest; the liquid's
  // pressure carries an absolute round-off of about 1e-7 Pa (B10's terms are ~1e9 Pa).
  EXPECT_NEAR(eos().liquid.pressure(trace.liquid_density), eos().gas.pressure(trace.gas_density),
              1e-6 + 1e-6 * trace.pressure);
}

TEST(PoreMassBalance, StretchedPastTheSpinodalSetsNoZeroStep) {
  // Regression: a saturated cell stretched below the liquid spinodal keeps the spinodal
  // pressure (dP/drho = 0, infinitely compliant); it once got compliance 0, a stable step
  // of 0 and "fluid time step is not positive".
  const PhaseEos eos(293.15);
  const double v = 1e-8, rho = 0.99 * eos.liquid.min_density();
  const auto s = equal_pressure_state(eos, rho * v, 0.0, v, 1.0);
  EXPECT_EQ(s.pressure, eos.liquid.min_pressure());
  EXPECT_GT(s.compliance, 0.0);
  FluidCells cells;
  cells.resize(2);
  FluidChannels ch;
  ch.resize(1);
  ch.cell_a[0] = 0;
  ch.cell_b[0] = 1;
  ch.conductance[0] = 1e-12;
  for (int i = 0; i < 2; ++i) cells.volume[i] = v;
  cells.compliance[0] = s.compliance;
  cells.compliance[1] = 1.0 / 7e9;
  MassBalanceScratch scratch;
  const double dt = stability_limit(cells, ch, scratch);
  EXPECT_GT(dt, 0.0);
  EXPECT_NEAR(dt, v / 7e9 / 1e-12, 1e-12 * dt);
}

TEST(PoreMassBalance, TwoPoresRelaxExponentially) {
  const auto ref = test::read_values("pore_fluid_reference.txt");
  const double v1 = 3e-8, v2 = 5e-8, h = 3.25e-6, l = 8e-4, dp0 = 100.0;
  const Viscosities mu;
  TwoPores s(v1, v2, 1e5 + dp0, 1e5, 1.0, 1.0, h, l);
  const double rho = eos().liquid.density(1e5), k = eos().liquid.bulk_modulus(rho);
  const double c = poiseuille_conductance(h, mu.liquid) / l;
  const double tau = 1.0 / (c * k * (1 / v1 + 1 / v2));
  const double dt = tau / ref.at("relaxation_steps_per_tau");
  const double m0 = s.cells.water_mass[0] + s.cells.water_mass[1];
  const double dp_start = s.cells.pressure[0] - s.cells.pressure[1];
  MassBalanceScratch scratch;
  channel_flows(mu, s.cells, s.ch);
  MassBalanceScratch limit_scratch;
  EXPECT_NEAR(stability_limit(s.cells, s.ch, limit_scratch), std::min(v1, v2) / (k * c),
              1e-3 * std::min(v1, v2) / (k * c));
  double t = 0;
  for (double target : {0.5, 1.0, 2.0, 3.0}) {
    while (t < target * tau - 0.5 * dt) {
      channel_flows(mu, s.cells, s.ch);
      update_masses(dt, s.cells, s.ch, scratch);
      update_states(eos(), s.cells);
      t += dt;
    }
    const double dp = s.cells.pressure[0] - s.cells.pressure[1];
    EXPECT_NEAR(dp / dp_start, std::exp(-t / tau), ref.at("relaxation_relative_tolerance") * std::exp(-t / tau))
        << "t / tau = " << t / tau;
  }
  const double m1 = s.cells.water_mass[0] + s.cells.water_mass[1] + s.cells.water_mass_carry[0] +
                    s.cells.water_mass_carry[1];
  EXPECT_NEAR(m1, m0, 1e-15 * m0);
  // Mean pressure: volume-weighted, unchanged in the linear regime.
  EXPECT_NEAR((v1 * s.cells.pressure[0] + v2 * s.cells.pressure[1]) / (v1 + v2),
              1e5 + dp0 * v1 / (v1 + v2), 1e-2);
}

TEST(PoreMassBalance, OutflowLimitKeepsMassesNonNegative) {
  // A big pressure difference across a wide channel, a gas-filled upstream cell with a
  // trace of liquid: the liquid outflow over dt would exceed what the cell holds.
  TwoPores s(1e-9, 1e-7, 3e5, 1e5, 0.01, 0.99, 5e-5, 1e-4);
  const Viscosities mu;
  MassBalanceScratch scratch;
  const double mq = s.cells.water_mass[0] + s.cells.water_mass[1];
  const double mp = s.cells.air_mass[0] + s.cells.air_mass[1];
  channel_flows(mu, s.cells, s.ch);
  ASSERT_GT(s.ch.water_mass_flow[0] * 1e-3, s.cells.water_mass[0]);  // would overdraw
  update_masses(1e-3, s.cells, s.ch, scratch);
  EXPECT_GE(s.cells.air_mass[0] + s.cells.air_mass_carry[0], 0.0);
  EXPECT_GE(s.cells.water_mass[0] + s.cells.water_mass_carry[0], 0.0);
  EXPECT_NEAR(s.cells.water_mass[0] + s.cells.water_mass[1] + s.cells.water_mass_carry[0] +
                  s.cells.water_mass_carry[1], mq, 1e-15 * mq);
  EXPECT_NEAR(s.cells.air_mass[0] + s.cells.air_mass[1] + s.cells.air_mass_carry[0] +
                  s.cells.air_mass_carry[1], mp, 1e-15 * mp);
  update_states(eos(), s.cells);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GE(s.cells.liquid_fraction[i], 0.0);
    EXPECT_LE(s.cells.liquid_fraction[i], 1.0);
  }
}

TEST(PoreMassBalance, HeldCellsReturnToTheirPressure) {
  TwoPores s(3e-8, 3e-8, 1e5, 1e5, 1.0, 1.0, 3.25e-6, 8e-4);
  s.cells.held[0] = 1;
  s.cells.held_pressure[0] = 1.01e5;
  double l = 0, g = 0;
  hold_pressures(eos(), s.cells, l, g);
  EXPECT_DOUBLE_EQ(s.cells.pressure[0], 1.01e5);
  EXPECT_NEAR(l, 3e-8 * (eos().liquid.density(1.01e5) - eos().liquid.density(1e5)), 1e-18);
  EXPECT_EQ(g, 0.0);
}

// A reservoir cell keeps its own composition: vapour that flows into it from a cavity must
// not lower its liquid fraction (it would come back into the specimen as air at P0).
TEST(PoreMassBalance, HeldCellsKeepTheReservoirsLiquidFraction) {
  TwoPores s(3e-8, 3e-8, 1e5, 1e5, 1.0, 1.0, 3.25e-6, 8e-4);
  s.cells.held[0] = 1;
  s.cells.held_pressure[0] = 1e5;
  s.cells.held_liquid_fraction[0] = 1.0;
  s.cells.air_mass[0] += 1e-12;  // vapour arrived: its own state would have alpha < 1
  const double alpha_before = s.cells.liquid_fraction[0], p_before = s.cells.pressure[0];
  update_states(eos(), s.cells);  // leaves the held cell to hold_pressures
  EXPECT_EQ(s.cells.liquid_fraction[0], alpha_before);
  EXPECT_EQ(s.cells.pressure[0], p_before);
  double l = 0, g = 0;
  hold_pressures(eos(), s.cells, l, g);
  EXPECT_EQ(s.cells.liquid_fraction[0], 1.0);
  EXPECT_EQ(s.cells.air_mass[0], 0.0);
  EXPECT_NEAR(g, -1e-12, 1e-24);  // the reservoir took the gas away
}

}  // namespace
}  // namespace porodem
