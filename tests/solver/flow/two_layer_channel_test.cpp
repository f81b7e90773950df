#include "flow/two_layer_channel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "flow_test_support.hpp"

namespace porodem {
namespace {

// Finite-volume solution of d/dy (mu du/dy) = -G on [0, h] with u(0) = u(h) = 0; the
// interface y = a is a cell face, viscosity per cell, harmonic mean on faces (this makes
// the shear stress continuous across the interface, B7). Returns the two layers' flow.
std::pair<double, double> finite_difference_flow(double h, double alpha, double mu_q,
                                                 double mu_p, double G, int cells) {
  const int nq = static_cast<int>(std::lround(alpha * cells));
  const double dy = h / cells;
  std::vector<double> mu(cells), lower(cells), diag(cells), upper(cells), rhs(cells, -G * dy * dy);
  for (int i = 0; i < cells; ++i) mu[i] = i < nq ? mu_q : mu_p;
  for (int i = 0; i < cells; ++i) {
    const double mw = i == 0 ? 2 * mu[0] : 2 * mu[i] * mu[i - 1] / (mu[i] + mu[i - 1]);
    const double me = i == cells - 1 ? 2 * mu[i] : 2 * mu[i] * mu[i + 1] / (mu[i] + mu[i + 1]);
    lower[i] = mw;
    upper[i] = me;
    diag[i] = -(mw + me);
  }
  // Thomas algorithm.
  for (int i = 1; i < cells; ++i) {
    const double m = lower[i] / diag[i - 1];
    diag[i] -= m * upper[i - 1];
    rhs[i] -= m * rhs[i - 1];
  }
  std::vector<double> u(cells);
  u[cells - 1] = rhs[cells - 1] / diag[cells - 1];
  for (int i = cells - 2; i >= 0; --i) u[i] = (rhs[i] - upper[i] * u[i + 1]) / diag[i];
  double qq = 0, qp = 0;
  for (int i = 0; i < cells; ++i) (i < nq ? qq : qp) += u[i] * dy;
  return {qq, qp};
}

TEST(TwoLayerChannel, MatchesFiniteDifferenceAtRandomStates) {
  const auto ref = test::read_values("two_layer_channel_reference.txt");
  const int cells = static_cast<int>(ref.at("cells"));
  const int cases = static_cast<int>(ref.at("cases"));
  const double tol = ref.at("relative_tolerance");
  test::Random rng(7);
  for (int c = 0; c < cases; ++c) {
    const double h = std::pow(10.0, rng.uniform(-7.5, -4.5));
    const int nq = static_cast<int>(rng.uniform(1, cells - 1));
    const double alpha = static_cast<double>(nq) / cells;
    const double mu_q = std::pow(10.0, rng.uniform(-4, -2));
    const double mu_p = mu_q * std::pow(10.0, rng.uniform(-3, 3));
    const double G = rng.uniform(-1e8, 1e8);
    const auto [qq, qp] = finite_difference_flow(h, alpha, mu_q, mu_p, G, cells);
    const auto k = two_layer_conductance(h, alpha, mu_q, mu_p);
    const double scale = std::fabs(qq) + std::fabs(qp);
    EXPECT_NEAR(k.liquid * G, qq, tol * scale) << "h " << h << " alpha " << alpha << " m " << mu_q / mu_p;
    EXPECT_NEAR(k.gas * G, qp, tol * scale) << "h " << h << " alpha " << alpha << " m " << mu_q / mu_p;
    // Force balance on the fluid: both walls together carry G h.
    EXPECT_NEAR(k.bottom_shear + k.top_shear, h, 1e-12 * h);
  }
}

TEST(TwoLayerChannel, SinglePhaseLimits) {
  const double tol = test::read_values("two_layer_channel_reference.txt").at("limit_tolerance");
  test::Random rng(11);
  for (int c = 0; c < 100; ++c) {
    const double h = std::pow(10.0, rng.uniform(-7, -4));
    const double mu_q = 1e-3 * rng.uniform(0.5, 2), mu_p = 2e-5 * rng.uniform(0.5, 2);
    const auto dry = two_layer_conductance(h, 0.0, mu_q, mu_p);
    const auto wet = two_layer_conductance(h, 1.0, mu_q, mu_p);
    EXPECT_EQ(dry.liquid, 0.0);
    EXPECT_NEAR(dry.gas, poiseuille_conductance(h, mu_p), tol * poiseuille_conductance(h, mu_p));
    EXPECT_EQ(wet.gas, 0.0);
    EXPECT_NEAR(wet.liquid, poiseuille_conductance(h, mu_q), tol * poiseuille_conductance(h, mu_q));
    // Equal viscosities: the layers split one Poiseuille profile.
    const double alpha = rng.uniform();
    const auto same = two_layer_conductance(h, alpha, mu_q, mu_q);
    EXPECT_NEAR(same.liquid + same.gas, poiseuille_conductance(h, mu_q),
                1e-12 * poiseuille_conductance(h, mu_q));
    EXPECT_NEAR(same.bottom_shear, 0.5 * h, 1e-12 * h);  // B25's tau = h/2 dP/L
    // Approaching the limits continuously.
    const auto near_dry = two_layer_conductance(h, 1e-9, mu_q, mu_p);
    EXPECT_NEAR(near_dry.gas, dry.gas, 1e-6 * dry.gas);
    const auto near_wet = two_layer_conductance(h, 1 - 1e-9, mu_q, mu_p);
    EXPECT_NEAR(near_wet.liquid, wet.liquid, 1e-6 * wet.liquid);
  }
}

TEST(TwoLayerChannel, MirrorSymmetry) {
  // Liquid at the bottom with fraction a equals gas-like fluid at the bottom with 1 - a.
  const double h = 2e-6, mu_q = 1e-3, mu_p = 2e-5;
  for (double a : {0.1, 0.37, 0.5, 0.9}) {
    const auto k = two_layer_conductance(h, a, mu_q, mu_p);
    const auto m = two_layer_conductance(h, 1 - a, mu_p, mu_q);
    EXPECT_NEAR(k.liquid, m.gas, 1e-12 * k.liquid);
    EXPECT_NEAR(k.gas, m.liquid, 1e-12 * k.gas);
  }
}

TEST(TwoLayerChannel, WallShearB25) {
  EXPECT_DOUBLE_EQ(wall_shear_stress(2e-6, 1000.0, 1e-3), 0.5 * 2e-6 * 1000.0 / 1e-3);
}

}  // namespace
}  // namespace porodem
