// Stratified laminar two-layer flow between two parallel plates (paper B3-B7, B25).
//
// A channel of aperture h [m] carries the liquid (viscosity mu_q [Pa s]) in the bottom layer
// 0 < y < alpha_f h and the gas (mu_p) above it, driven by the pressure gradient
// G = -dp/dx = (P_i - P_j) / L [Pa/m]. Steady, fully developed, incompressible within the
// channel (B3, B4 reduce to mu_k u_k'' = -G), with
//   no slip at both walls:           u_q(0) = 0, u_p(h) = 0                       (B5)
//   continuous velocity:             u_q(a) = u_p(a),  a = alpha_f h               (B6)
//   continuous shear stress:         mu_q u_q'(a) = mu_p u_p'(a)                   (B7)
// The shear stress is then linear across the whole channel, tau(y) = S - G y, with the
// bottom-wall stress
//   S = (G / 2) [a^2 / mu_q + (h^2 - a^2) / mu_p] / [a / mu_q + (h - a) / mu_p],
// and the volumetric flow rates per unit depth [m2/s] are
//   Q_q = (S a^2 / 2 - G a^3 / 6) / mu_q,
//   Q_p = (h - a)^2 [G (2 h + a) / 6 - S / 2] / mu_p.
// alpha_f -> 0 or 1 (or mu_q = mu_p) gives single-phase Poiseuille, Q = G h^3 / (12 mu).
// The wall stresses are S (bottom) and G h - S (top); their mean G h / 2 is B25's
// tau_f0 = (h / 2)(P_i - P_j) / L, which the fluid forces use for both walls.
#pragma once

namespace porodem {

// Flow per unit pressure gradient: Q = coefficient x G.
struct TwoLayerConductance {
  double liquid = 0;       // Q_q / G [m4/(Pa s)] per unit depth
  double gas = 0;          // Q_p / G
  double bottom_shear = 0; // S / G [m], wall stress on the liquid-side wall per unit G
  double top_shear = 0;    // (G h - S) / G = h - S / G [m]
};

// h [m] >= 0, alpha_f in [0, 1] (clamped), viscosities > 0.
TwoLayerConductance two_layer_conductance(double aperture, double liquid_fraction,
                                          double liquid_viscosity, double gas_viscosity);

// Single phase: h^3 / (12 mu).
inline double poiseuille_conductance(double aperture, double viscosity) {
  return aperture * aperture * aperture / (12.0 * viscosity);
}

// B25: mean wall shear stress [Pa] for the pressure drop dp = P_i - P_j over the length L.
inline double wall_shear_stress(double aperture, double pressure_drop, double length) {
  return 0.5 * aperture * pressure_drop / length;
}

}  // namespace porodem
