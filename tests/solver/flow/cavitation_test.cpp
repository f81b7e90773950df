// Cavitation (solver/flow/pore_mass_balance.hpp, cell_state; model-notes section 3): the
// saturation line, one sealed pore stretched and compressed back, two pores equalising
// through a channel, and a sealed saturated packing stretched through many remeshes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "flow/pore_fluid.hpp"
#include "flow/pore_mass_balance.hpp"
#include "flow/water_vapour.hpp"
#include "flow_test_support.hpp"
#include "model_parameters.hpp"

namespace porodem {
namespace {

const std::map<std::string, double>& ref() {
  static const auto r = test::read_values("water_vapour_reference.txt");
  return r;
}

PhaseEos cavitating_eos(double p_cav = std::numeric_limits<double>::quiet_NaN()) {
  return PhaseEos(PhaseModel{293.15, LiquidEosKind::peng_robinson, true, p_cav});
}

TEST(WaterVapour, SaturationPressureMatchesTheIapwsTable) {
  int checked = 0;
  for (const auto& [key, value] : ref()) {
    if (key.rfind("T_", 0) != 0) continue;
    const double t = std::stod(key.substr(2));
    EXPECT_NEAR(saturation_pressure(t) / value, 1.0, ref().at("relative_tolerance")) << key;
    ++checked;
  }
  EXPECT_GE(checked, 5);
  EXPECT_THROW(saturation_pressure(700.0), std::invalid_argument);
}

// One sealed saturated pore, its volume growing slowly by 2 % and back: the pressure follows
// the liquid's EOS down to p_cav, then stays at p_cav while vapour fills what the liquid
// cannot; the vapour volume is the volume added beyond the liquid's own expansion to p_cav.
TEST(Cavitation, SealedPoreStretchedAndCompressedBack) {
  const PhaseEos eos = cavitating_eos();
  const double p_cav = saturation_pressure(293.15);
  ASSERT_DOUBLE_EQ(eos.cavitation.pressure, p_cav);
  const double v0 = 1e-8, water = v0 * eos.liquid.density(1e5);
  const double v_open = water / eos.cavitation.liquid_density;  // the cavity opens here
  const int steps = 400;
  std::vector<double> p_up(steps + 1), alpha_up(steps + 1);
  double alpha = 1;
  bool cavitated = false;
  for (int k = 0; k <= steps; ++k) {
    const double v = v0 * (1.0 + 0.02 * k / steps);
    const auto s = cell_state(eos, water, 0.0, v, alpha);
    alpha = s.liquid_fraction;
    p_up[k] = s.pressure;
    alpha_up[k] = alpha;
    const double liquid = s.liquid_fraction * v * s.liquid_density;
    EXPECT_NEAR((liquid + s.vapour_mass) / water, 1.0, ref().at("water_mass_tolerance")) << k;
    if (v < v_open * (1 - 1e-9)) {
      EXPECT_EQ(s.vapour_mass, 0.0) << k;
      EXPECT_NEAR(s.pressure, eos.liquid.pressure(water / v), 1e-9 * std::fabs(s.pressure) + 1e-3) << k;
      EXPECT_GT(s.pressure, p_cav) << k;
    } else if (v > v_open * (1 + 1e-9)) {
      cavitated = true;
      EXPECT_EQ(s.pressure, p_cav) << k;
      const double vapour_volume = (1 - s.liquid_fraction) * v;
      // The liquid at p_cav fills v_open minus what evaporated (tiny: rho_v / rho_q ~ 2e-5).
      EXPECT_NEAR(vapour_volume, v - v_open, 1e-4 * (v - v_open) + 1e-20) << k;
      EXPECT_GT(s.compliance, 0.0);
    }
  }
  EXPECT_TRUE(cavitated);
  // Back on the same path, ending with the cavity closed (alpha = 1).
  for (int k = steps; k >= 0; --k) {
    const double v = v0 * (1.0 + 0.02 * k / steps);
    const auto s = cell_state(eos, water, 0.0, v, alpha);
    alpha = s.liquid_fraction;
    EXPECT_EQ(s.pressure, p_up[k]) << k;
    EXPECT_NEAR(s.liquid_fraction, alpha_up[k], 1e-12) << k;
  }
  EXPECT_EQ(alpha, 1.0);
}

TEST(Cavitation, OffStretchesTheLiquidWithoutLimit) {
  const PhaseEos eos(293.15);  // cavitation off
  const double v0 = 1e-8, water = v0 * eos.liquid.density(1e5);
  const auto s = cell_state(eos, water, 0.0, 1.002 * v0, 1.0);
  EXPECT_LT(s.pressure, -1e6);  // about -14 MPa with K = 7 GPa
  EXPECT_EQ(s.vapour_mass, 0.0);
}

TEST(Cavitation, ATensileLimitHoldsTheLiquidAtItsPressure) {
  const PhaseEos eos = cavitating_eos(-2e6);
  const double v0 = 1e-8, water = v0 * eos.liquid.density(1e5);
  const auto before = cell_state(eos, water, 0.0, 1.0002 * v0, 1.0);
  EXPECT_LT(before.pressure, 0.0);
  EXPECT_GT(before.pressure, -2e6);
  const auto after = cell_state(eos, water, 0.0, 1.01 * v0, 1.0);
  EXPECT_EQ(after.pressure, -2e6);
  EXPECT_GT(after.vapour_mass, 0.0);
  EXPECT_THROW(cavitating_eos(-1e10), std::invalid_argument);  // beyond the liquid branch
}

// All the water evaporated: a gas of vapour, below p_cav, whose pressure is PR's vapour
// branch at its density.
TEST(Cavitation, CavityWithAirIsDecidedExactlyAsTheEqualPressureSolveDecidesIt) {
  // cell_state skips the equal-pressure solve where equal_pressure_below_cavitation says its
  // pressure is below p_cav: that must never contradict the solve, from traces of air to 5 %
  // of the volume, on both sides of p_cav down to a relative stretch of 1e-13; and a cell
  // the solve leaves above p_cav keeps the solved state to the bit.
  const PhaseEos eos = cavitating_eos();
  const auto& cav = eos.cavitation;
  const double v = 2e-12;
  int shortcuts = 0, cavities = 0, liquids = 0;
  for (double air_share : {1e-16, 1e-13, 1e-10, 1e-7, 1e-5, 1e-3, 0.05}) {
    const double air = air_share * v * cav.air_density;
    for (double stretch : {-2e-2, -1e-3, -1e-6, -1e-9, -1e-11, -1e-13, 0.0, 1e-13, 1e-11, 1e-9, 1e-6, 1e-3, 2e-2}) {
      const double water = cav.liquid_density * v * (1.0 - air_share) * (1.0 + stretch);
      for (double guess : {1.0, 1.0 - air_share, 0.5}) {
        const CellEquilibrium solved = equal_pressure_state(eos, water, air, v, guess);
        const CellEquilibrium got = cell_state(eos, water, air, v, guess);
        if (equal_pressure_below_cavitation(eos, water, air, v)) {
          ++shortcuts;
          EXPECT_LT(solved.pressure, cav.pressure) << air_share << " " << stretch;
        }
        if (solved.pressure >= cav.pressure) {
          ++liquids;
          EXPECT_EQ(got.pressure, solved.pressure) << air_share << " " << stretch;
          EXPECT_EQ(got.liquid_fraction, solved.liquid_fraction) << air_share << " " << stretch;
          EXPECT_EQ(got.vapour_mass, 0.0);
        } else {
          ++cavities;
          EXPECT_LE(got.pressure, cav.pressure) << air_share << " " << stretch;
        }
      }
    }
  }
  EXPECT_GT(shortcuts, 30);
  EXPECT_GT(cavities, shortcuts);  // near the threshold it solves
  EXPECT_GT(liquids, 30);
}

TEST(Cavitation, AllVapourCellIsAGas) {
  const PhaseEos eos = cavitating_eos();
  const double v = 1e-8, water = 0.5 * eos.cavitation.vapour_density * v;
  const auto s = cell_state(eos, water, 0.0, v, 1.0);
  EXPECT_EQ(s.liquid_fraction, 0.0);
  EXPECT_EQ(s.vapour_mass, water);
  EXPECT_LT(s.pressure, eos.cavitation.pressure);
  EXPECT_NEAR(s.pressure, eos.vapour.pressure(water / v), 1e-9 * s.pressure);
}

// Two pores joined by one channel: a cavitated one and one holding liquid above p_cav. Water
// flows into the cavity until it has closed and the pressures are equal; the water (liquid
// plus vapour) is conserved to round-off.
TEST(Cavitation, CavitatedAndLiquidPoresEqualiseThroughAChannel) {
  const PhaseEos eos = cavitating_eos();
  const Viscosities mu;
  FluidCells cells;
  cells.resize(2);
  const double v = 1e-8, rho0 = eos.liquid.density(1e5);
  cells.volume = {v, v};
  // Cell 0: 0.05 % more volume than its water fills at p_cav (cavitated); cell 1: the water
  // at 10 MPa, enough to close the cavity and stay above p_cav (10 MPa / K = 1.4e-3).
  cells.water_mass = {eos.cavitation.liquid_density * v * (1 - 5e-4), eos.liquid.density(1e7) * v};
  cells.air_mass = {0.0, 0.0};
  cells.liquid_fraction = {1.0, 1.0};
  cells.liquid_density = {rho0, rho0};
  cells.gas_density = {1.0, 1.0};
  update_states(eos, cells);
  ASSERT_GT(cells.vapour_mass[0], 0.0);
  ASSERT_EQ(cells.pressure[0], eos.cavitation.pressure);
  ASSERT_GT(cells.pressure[1], 9e6);
  FluidChannels ch;
  ch.resize(1);
  ch.cell_a = {0};
  ch.cell_b = {1};
  ch.length = {1e-4};
  ch.aperture = {3e-6};
  MassBalanceScratch scratch;
  const double water0 = cells.water_mass[0] + cells.water_mass[1];
  bool closed = false;
  for (int k = 0; k < 200000; ++k) {
    channel_flows(mu, cells, ch);
    const double dt = 0.5 * stability_limit(cells, ch, scratch);
    ASSERT_GT(dt, 0.0);
    update_masses(dt, cells, ch, scratch);
    update_states(eos, cells);
    const double water = cells.water_mass[0] + cells.water_mass_carry[0] + cells.water_mass[1] +
                         cells.water_mass_carry[1];
    ASSERT_NEAR(water / water0, 1.0, ref().at("water_mass_tolerance")) << k;
    ASSERT_GE(cells.pressure[0], eos.cavitation.pressure);
    ASSERT_GE(cells.pressure[1], eos.cavitation.pressure);
    closed = closed || cells.vapour_mass[0] == 0.0;
    if (closed && std::fabs(cells.pressure[0] - cells.pressure[1]) < 1e-6 * cells.pressure[1]) break;
  }
  EXPECT_TRUE(closed);
  EXPECT_EQ(cells.liquid_fraction[0], 1.0);
  EXPECT_NEAR(cells.pressure[0], cells.pressure[1], 1e-6 * cells.pressure[1]);
  EXPECT_GT(cells.pressure[0], eos.cavitation.pressure);
}

// A sealed saturated packing stretched step by step (1e-4 strain per advance) and jiggled so
// that nearly every advance re-triangulates: no cell below p_cav, vapour forms, the water
// (liquid plus vapour) stays within 1e-12 through more than 100 remeshes.
TEST(Cavitation, StretchedSaturatedPackingNeverFallsBelowPcavThroughRemeshes) {
  auto p = test::square_packing(7, 7, 1.2e-3, 0.66e-3);
  const auto x0 = p.x, y0 = p.y;
  std::vector<double> vx(p.size(), 0.0), vy(p.size(), 0.0);
  const ParticleView view{p.size(), p.x.data(), p.y.data(), p.radius.data(), vx.data(), vy.data()};
  FluidParameters fp;
  fp.saturation = 1.0;
  fp.cavitation = true;
  const double jiggle = 2e-8;
  fp.remesh_distance = 0.5 * jiggle;
  test::Random rng(3);
  double stretch = 1.0;
  auto move = [&] {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] = stretch * x0[i] + jiggle * rng.uniform(-1, 1);
      p.y[i] = stretch * y0[i] + jiggle * rng.uniform(-1, 1);
    }
  };
  move();
  PoreFluid fluid(fp, p.width, p.height, 1.4e-3, view, {});
  const auto t0 = fluid.totals();
  const double p_cav = saturation_pressure(fp.temperature);
  double vapour_max = 0;
  for (int k = 0; k < 150; ++k) {
    stretch += 1e-4 / 150 * (k < 100 ? 1.0 : -1.0);
    move();
    fluid.advance(2e-7, view, {});
    const auto t = fluid.totals();
    const auto st = fluid.statistics();
    ASSERT_NEAR(t.water_mass / t0.water_mass, 1.0, ref().at("water_mass_tolerance")) << k;
    ASSERT_GE(st.min_pressure, p_cav) << k;
    ASSERT_GE(st.min_phase_mass, 0.0);
    ASSERT_GE(st.min_liquid_fraction, 0.0);
    ASSERT_LE(st.max_liquid_fraction, 1.0);
    vapour_max = std::max(vapour_max, t.vapour_mass);
  }
  EXPECT_GT(vapour_max, 0.0);
  EXPECT_GE(fluid.statistics().remeshes, 100);
}

}  // namespace
}  // namespace porodem
