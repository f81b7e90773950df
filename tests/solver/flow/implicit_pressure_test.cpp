// The implicit pressure step (flow/implicit_pressure.hpp) on the analytic cases of the
// explicit one: two-pore exponential relaxation (the discrete backward-Euler solution, and
// convergence to the exponential), mass conservation, and a chain of cells whose system is
// solved independently (Thomas algorithm) for both solvers (conjugate gradients and the
// Cholesky fallback).
#include "flow/implicit_pressure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "flow/two_layer_channel.hpp"
#include "flow_test_support.hpp"

namespace porodem {
namespace {

using test::eos;
using test::TwoPores;

const std::map<std::string, double>& ref() {
  static const auto r = test::read_values("pore_fluid_reference.txt");
  return r;
}

// One implicit step as PoreFluid takes it at fixed volumes.
void implicit_step(ImplicitPressureStep& step, double h, FluidCells& cells, FluidChannels& ch) {
  static const Viscosities mu;
  MassBalanceScratch scratch;
  std::vector<double> p;
  update_states(eos(), cells);
  channel_flows(mu, cells, ch);
  step.solve(h, cells, ch, p);
  cells.pressure.swap(p);
  channel_flows(mu, cells, ch);
  update_masses(h, cells, ch, scratch);
  update_states(eos(), cells);
}

struct Relaxation {
  double v1 = 3e-8, v2 = 5e-8, h = 3.25e-6, l = 8e-4, dp0 = 100.0;
  double tau() const {
    const double rho = eos().liquid.density(1e5), k = eos().liquid.bulk_modulus(rho);
    const double c = poiseuille_conductance(h, Viscosities{}.liquid) / l;
    return 1.0 / (c * k * (1 / v1 + 1 / v2));
  }
  TwoPores pores() const { return TwoPores(v1, v2, 1e5 + dp0, 1e5, 1.0, 1.0, h, l); }
};

TEST(ImplicitPressure, TwoPoresFollowTheBackwardEulerSolutionFarBeyondTheExplicitLimit) {
  const Relaxation r;
  TwoPores s = r.pores();
  const double step_over_tau = ref().at("implicit_relaxation_step_over_tau");
  const double h = step_over_tau * r.tau();
  MassBalanceScratch limit_scratch;
  channel_flows(Viscosities{}, s.cells, s.ch);
  // Forward Euler diverges beyond twice its limit V / (K C).
  ASSERT_GT(h, 10 * stability_limit(s.cells, s.ch, limit_scratch));
  const double m0 = s.cells.water_mass[0] + s.cells.water_mass[1];
  const double dp_start = s.cells.pressure[0] - s.cells.pressure[1];
  ImplicitPressureStep step;
  for (int n = 1; n <= 4; ++n) {
    implicit_step(step, h, s.cells, s.ch);
    const double dp = s.cells.pressure[0] - s.cells.pressure[1];
    const double expected = std::pow(1 + step_over_tau, -n);
    EXPECT_GT(dp, 0.0) << "no overshoot, step " << n;
    // Plus the absolute round-off of the pressures (about 1e-5 Pa of 1e5 Pa) over dp_start.
    EXPECT_NEAR(dp / dp_start, expected, ref().at("implicit_relaxation_relative_tolerance") * expected + 1e-7) << n;
  }
  const double m1 = s.cells.water_mass[0] + s.cells.water_mass[1] + s.cells.water_mass_carry[0] +
                    s.cells.water_mass_carry[1];
  EXPECT_NEAR(m1, m0, 1e-15 * m0);
  EXPECT_EQ(step.direct_solves(), 0);
}

TEST(ImplicitPressure, ConvergesToTheExponentialAtFirstOrder) {
  const Relaxation r;
  auto error_at_tau = [&](int steps) {
    TwoPores s = r.pores();
    const double dp_start = s.cells.pressure[0] - s.cells.pressure[1];
    ImplicitPressureStep step;
    for (int n = 0; n < steps; ++n) implicit_step(step, r.tau() / steps, s.cells, s.ch);
    return (s.cells.pressure[0] - s.cells.pressure[1]) / dp_start - std::exp(-1.0);
  };
  const double e20 = error_at_tau(20), e40 = error_at_tau(40);
  EXPECT_GT(e20, 0.0);  // backward Euler relaxes more slowly than the exponential
  EXPECT_LT(std::fabs(e20), 0.02);
  EXPECT_NEAR(e20 / e40, 2.0, ref().at("implicit_convergence_ratio_tolerance"));
}

// A chain of n liquid cells, the first and last held.
struct Chain {
  FluidCells cells;
  FluidChannels ch;
  explicit Chain(int n) {
    cells.resize(n);
    ch.resize(n - 1);
    for (int i = 0; i < n; ++i) {
      cells.volume[i] = 3e-8;
      cells.water_mass[i] = eos().liquid.density(1e5) * 3e-8;
      cells.liquid_fraction[i] = 1;
      cells.liquid_density[i] = eos().liquid.density(1e5);
      cells.gas_density[i] = eos().gas.density(1e5);
    }
    for (int k = 0; k + 1 < n; ++k) {
      ch.cell_a[k] = k;
      ch.cell_b[k] = k + 1;
      ch.aperture[k] = 3.25e-6 * (1 + 0.5 * std::sin(k));  // not uniform
      ch.length[k] = 8e-4;
    }
    cells.held[0] = cells.held[n - 1] = 1;
    cells.held_pressure[0] = 1.1e5;
    cells.held_pressure[n - 1] = 1e5;
    update_states(eos(), cells);
    double l = 0, g = 0;
    hold_pressures(eos(), cells, l, g);
    channel_flows(Viscosities{}, cells, ch);
  }
  // The same system, solved by the Thomas algorithm.
  std::vector<double> thomas(double h) const {
    const auto n = cells.size();
    std::vector<double> lower(n, 0), diag(n, 1), upper(n, 0), rhs(n), x(n);
    for (std::size_t i = 0; i < n; ++i) rhs[i] = cells.held[i] ? cells.held_pressure[i] : 0.0;
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double gl = ch.conductance[i - 1], gr = ch.conductance[i];
      const double s = cells.volume[i] * cells.compliance[i] / h;
      diag[i] = s + gl + gr;
      rhs[i] = s * cells.pressure[i];
      if (i == 1) rhs[i] += gl * cells.held_pressure[0]; else lower[i] = -gl;
      if (i + 2 == n) rhs[i] += gr * cells.held_pressure[n - 1]; else upper[i] = -gr;
    }
    for (std::size_t i = 1; i < n; ++i) {
      const double w = lower[i] / diag[i - 1];
      diag[i] -= w * upper[i - 1];
      rhs[i] -= w * rhs[i - 1];
    }
    x[n - 1] = rhs[n - 1] / diag[n - 1];
    for (std::size_t i = n - 1; i-- > 0;) x[i] = (rhs[i] - upper[i] * x[i + 1]) / diag[i];
    return x;
  }
};

TEST(ImplicitPressure, ChainAgreesWithAnIndependentSolveOnBothSolvers) {
  const double tol = ref().at("implicit_chain_relative_tolerance");
  Chain c(400);
  MassBalanceScratch scratch;
  const double tau_cell = stability_limit(c.cells, c.ch, scratch);
  struct Case { double h; bool direct; };
  // A few explicit limits: conjugate gradients converge. A step that reaches across the
  // whole chain (its diffusion time is about n^2 cell limits): the Cholesky fallback.
  for (const Case k : {Case{3 * tau_cell, false}, Case{1e7 * tau_cell, true}}) {
    ImplicitPressureStep step;
    std::vector<double> p;
    step.solve(k.h, c.cells, c.ch, p);
    EXPECT_EQ(step.direct_solves(), k.direct ? 1 : 0) << "h / tau " << k.h / tau_cell;
    const auto expected = c.thomas(k.h);
    for (std::size_t i = 0; i < p.size(); ++i) ASSERT_NEAR(p[i], expected[i], tol * expected[i]) << i;
    EXPECT_EQ(p.front(), 1.1e5);  // held cells keep their pressure exactly
    EXPECT_EQ(p.back(), 1e5);
    if (k.direct) {  // near the steady state: the pressure falls along the chain
      for (std::size_t i = 1; i < p.size(); ++i) ASSERT_LT(p[i], p[i - 1]) << i;
    }
  }
}

TEST(ImplicitPressure, NonPositiveStepIsRefused) {
  Chain c(3);
  ImplicitPressureStep step;
  std::vector<double> p;
  EXPECT_THROW(step.solve(0.0, c.cells, c.ch, p), std::invalid_argument);
}

}  // namespace
}  // namespace porodem
