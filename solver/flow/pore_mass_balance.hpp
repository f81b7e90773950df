// Explicit mass balance of both phases in the fluid cells (paper B18-B23, B10).
//
// Per step of length dt [s]:
//  1. Channel flows (B3-B7, two_layer_channel): Q_q, Q_p [m3/s over the unit depth] from
//     the pressure gradient (P_a - P_b) / L, the channel's liquid fraction
//     alpha_f = (alpha_a + alpha_b) / 2 (the paper's rule) and its aperture h; mass flows
//     M = rho_up Q with the upstream cell's phase density (B18's rho_f).
//  2. Outflow limit: a cell never sends more of a phase than it holds. If the outflows of
//     a phase over dt exceed the cell's mass m, all of them are scaled by m / outflow (the
//     receivers get exactly what the sender loses, so the total is conserved to round-off).
//     Held cells (reservoirs, reset in step 6) are exempt.
//  3. New masses m^{n+1} = m^n - dt sum_f M_f (B18, B20 written in masses), summed with
//     compensation (two-sum): the rounding error of every transfer is kept, so the sender's
//     loss and the receiver's gain are equal exactly and nothing is lost to round-off.
//  4. Volumes V^{n+1} from the geometry (B19: the caller interpolates the pore volumes
//     between the particle positions of successive advance() calls).
//  5. Liquid fraction from "both phases at the same pressure" (B23):
//       P_q(m_q / (alpha V)) = P_p(m_p / ((1 - alpha) V)),
//     with the densities through B21/B22 into B10. The left side falls and the right side
//     rises with alpha on the EOS branches, so the root is unique on the bracket where both
//     densities are on their branches; it is found by a bisection-safeguarded Newton
//     iteration (monotone_root.hpp), not by expanding B23 into a polynomial. Then P (B10).
//     A cell holding only one phase has alpha = 0 or 1 exactly.
//  6. Held cells (drained boundary, permeability inlet/outlet) are reset to their pressure
//     at their liquid fraction; the mass this adds or removes is counted.
// Units: masses [kg] (per unit depth of 1 m), volumes [m3], pressures [Pa], densities
// [kg/m3], viscosities [Pa s], lengths [m].
#pragma once

#include <cstdint>
#include <vector>

#include "flow/peng_robinson.hpp"

namespace porodem {

struct PhaseEos {
  PengRobinson liquid;
  PengRobinson gas;
  explicit PhaseEos(double temperature)
      : liquid(kWater, temperature, EosBranch::liquid), gas(kAir, temperature, EosBranch::vapour) {}
};

struct Viscosities {
  double liquid = 10.02e-4, gas = 2.0507e-5;  // [Pa s]
};

// One fluid cell per virtual pore (or per group of merged tiny pores). Structure of arrays.
struct FluidCells {
  std::vector<double> volume;            // V [m3]
  std::vector<double> liquid_mass, gas_mass;  // [kg]
  // Round-off carried by the mass updates (compensated summation): the exact mass is
  // liquid_mass + liquid_mass_carry. A steady flux that changes a cell's mass by less than
  // its last digit per step still accumulates, and each phase's total stays exact.
  std::vector<double> liquid_mass_carry, gas_mass_carry;
  std::vector<double> liquid_fraction;   // alpha_q [-]
  std::vector<double> pressure;          // [Pa]
  std::vector<double> liquid_density, gas_density;  // [kg/m3] (EOS value at P if absent)
  std::vector<double> compliance;        // 1 / K_mix = alpha / K_q + (1 - alpha) / K_p [1/Pa]
  std::vector<std::uint8_t> held;        // 1: pressure held at held_pressure
  std::vector<double> held_pressure;     // [Pa]

  std::size_t size() const { return volume.size(); }
  void resize(std::size_t n);
};

// Channels between distinct cells. Structure of arrays.
struct FluidChannels {
  std::vector<std::int32_t> cell_a, cell_b;
  std::vector<double> length, aperture;  // [m]
  // Outputs of channel_flows(), positive from a to b.
  std::vector<double> liquid_flow, gas_flow;            // [m3/s]
  std::vector<double> liquid_mass_flow, gas_mass_flow;  // [kg/s]
  std::vector<double> conductance;  // (c_q + c_p) / L [m3/(Pa s)]: for the stability limit
  // Two-layer conductances c_q, c_p [m3/(Pa s) x m] and the (aperture, alpha_f) they were
  // computed for: within an advance apertures are fixed and a saturated cell's alpha stays
  // 1, so most sub-steps reuse them (bit-identical to recomputing).
  std::vector<double> liquid_conductance, gas_conductance, conductance_aperture, conductance_alpha;

  std::size_t size() const { return cell_a.size(); }
  void resize(std::size_t n);
};

struct CellEquilibrium {
  double liquid_fraction = 0, pressure = 0, liquid_density = 0, gas_density = 0;
  double compliance = 0;  // 1 / K_mix [1/Pa]
  int iterations = 0;
};

// B23 + B10 for one cell. alpha_guess: the previous value (warm start).
CellEquilibrium equal_pressure_state(const PhaseEos& eos, double liquid_mass, double gas_mass,
                                     double volume, double alpha_guess);

// Step 1.
void channel_flows(const Viscosities& mu, const FluidCells& cells, FluidChannels& ch);

struct MassBalanceScratch {
  std::vector<double> out_liquid, out_gas, conductance_sum;
};
// Steps 2 and 3.
void update_masses(double dt, FluidCells& cells, const FluidChannels& ch, MassBalanceScratch& s);
// Step 5 for every cell (uses cells.volume as V^{n+1}).
void update_states(const PhaseEos& eos, FluidCells& cells);
// Step 6. Adds the mass put in (negative: taken out) to the two totals.
void hold_pressures(const PhaseEos& eos, FluidCells& cells, double& liquid_added, double& gas_added);

// Explicit stability limit [s]: min over free cells of V / (K_mix sum_f C_f), with the Wood
// mixture stiffness K_mix = 1 / (alpha / K_q + (1 - alpha) / K_p) (cells.compliance, set by
// update_states) and the channels' conductances C_f = (c_q + c_p) / L from the last
// channel_flows(). Below this step the update of each cell's pressure is a convex
// combination of its own and its neighbours' (no overshoot).
double stability_limit(const FluidCells& cells, const FluidChannels& ch, MassBalanceScratch& s);
// The free cell that sets stability_limit() (cells.size() if none): for error messages.
std::size_t stiffest_cell(const FluidCells& cells, const FluidChannels& ch);

}  // namespace porodem
