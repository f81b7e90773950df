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

#include <limits>

#include "flow/liquid_eos.hpp"
#include "flow/peng_robinson.hpp"

namespace porodem {

// Cavitation (model-notes section 3): pore water that would be stretched below p_cav forms
// vapour. Liquid and vapour coexist in a cell only at P = p_cav; the cavity holds saturated
// vapour and any air at the gas pressure max(p_cav, p_sat) (equal to p_cav by default,
// p_cav = p_sat). Densities at those pressures are fixed by T, so they are computed once.
struct Cavitation {
  bool enabled = false;
  double pressure = 0;            // p_cav [Pa]
  double gas_pressure = 0;        // max(p_cav, p_sat) [Pa]
  double liquid_density = 0;      // liquid EOS at p_cav [kg/m3]
  double vapour_density = 0;      // PR water, vapour branch, at gas_pressure [kg/m3]
  double air_density = 0;         // PR air at gas_pressure [kg/m3]
  double liquid_compliance = 0;   // 1 / K of the liquid at p_cav [1/Pa]
};

// What selects the fluid model, in SI: temperature [K], the liquid's EOS, cavitation on or
// off, and p_cav [Pa] (NaN: the saturation pressure of water at T).
struct PhaseModel {
  double temperature = 293.15;
  LiquidEosKind liquid_eos = LiquidEosKind::peng_robinson;
  bool cavitation = false;
  double cavitation_pressure = std::numeric_limits<double>::quiet_NaN();
};

struct PhaseEos {
  LiquidEos liquid;    // the liquid water (B10 or Tait)
  PengRobinson gas;    // air (B10), the paper's gas
  PengRobinson vapour; // water on PR's vapour branch: the vapour of a cavity
  Cavitation cavitation;
  // Throws std::invalid_argument when p_cav is outside the liquid branch.
  explicit PhaseEos(const PhaseModel& model);
  explicit PhaseEos(double temperature) : PhaseEos(PhaseModel{temperature}) {}
};

struct Viscosities {
  double liquid = 10.02e-4, gas = 2.0507e-5;  // [Pa s]
};

// One fluid cell per virtual pore (or per group of merged tiny pores). Structure of arrays.
// The conserved masses are the water (liquid plus vapour) and the air; how the water splits
// into liquid and vapour follows from the cell's state (update_states), as its pressure does.
struct FluidCells {
  std::vector<double> volume;            // V [m3]
  std::vector<double> water_mass, air_mass;  // [kg]
  // Round-off carried by the mass updates (compensated summation): the exact mass is
  // water_mass + water_mass_carry. A steady flux that changes a cell's mass by less than
  // its last digit per step still accumulates, and each total stays exact.
  std::vector<double> water_mass_carry, air_mass_carry;
  std::vector<double> liquid_fraction;   // alpha_q: liquid volume / V [-]
  std::vector<double> pressure;          // [Pa]
  // Liquid and gas-phase (air plus vapour) densities [kg/m3] (EOS value at P if absent).
  std::vector<double> liquid_density, gas_density;
  std::vector<double> vapour_mass;       // the part of water_mass that is vapour [kg]
  std::vector<double> compliance;        // 1 / K_mix = alpha / K_q + (1 - alpha) / K_p [1/Pa]
  std::vector<std::uint8_t> held;        // 1: a reservoir cell, held at held_pressure
  std::vector<double> held_pressure;     // [Pa]
  // The reservoir's composition: a held cell is reset to this liquid fraction, not to its
  // own, so gas that flows into it (vapour from a cavity) cannot turn the reservoir into
  // air at P0 that then flows back into a saturated specimen.
  std::vector<double> held_liquid_fraction;  // [-]

  std::size_t size() const { return volume.size(); }
  void resize(std::size_t n);
};

template <class Archive>
void describe(Archive& a, FluidCells& c) {  // checkpoints (state_archive.hpp)
  a("volume", c.volume), a("water_mass", c.water_mass), a("air_mass", c.air_mass);
  a("water_mass_carry", c.water_mass_carry), a("air_mass_carry", c.air_mass_carry);
  a("liquid_fraction", c.liquid_fraction), a("pressure", c.pressure);
  a("liquid_density", c.liquid_density), a("gas_density", c.gas_density), a("vapour_mass", c.vapour_mass);
  a("compliance", c.compliance), a("held", c.held), a("held_pressure", c.held_pressure);
  a("held_liquid_fraction", c.held_liquid_fraction);
}

// Channels between distinct cells. Structure of arrays.
struct FluidChannels {
  std::vector<std::int32_t> cell_a, cell_b;
  std::vector<double> length, aperture;  // [m]
  // Outputs of channel_flows(), positive from a to b: volume flows of the two layers, and
  // the mass flows of water (the liquid layer plus the vapour in the gas layer) and of air.
  std::vector<double> liquid_flow, gas_flow;            // [m3/s]
  std::vector<double> water_mass_flow, air_mass_flow;   // [kg/s]
  std::vector<double> conductance;  // (c_q + c_p) / L [m3/(Pa s)]: for the stability limit
  // Two-layer conductances c_q, c_p [m3/(Pa s) x m] and the (aperture, alpha_f) they were
  // computed for: within an advance apertures are fixed and a saturated cell's alpha stays
  // 1, so most sub-steps reuse them (bit-identical to recomputing).
  std::vector<double> liquid_conductance, gas_conductance, conductance_aperture, conductance_alpha;
  // Each cell's channels in ascending order (cell c: cell_channel[cell_channel_start[c] ..
  // cell_channel_start[c + 1]]), from index_cells(): lets update_masses sum per cell in
  // parallel, in the order a serial sweep over the channels would. Empty: a serial sweep.
  std::vector<std::int32_t> cell_channel_start, cell_channel;

  std::size_t size() const { return cell_a.size(); }
  void resize(std::size_t n);
  // Builds cell_channel_start / cell_channel for `cells` cells from cell_a / cell_b.
  void index_cells(std::size_t cells);
};

template <class Archive>
void describe(Archive& a, FluidChannels& c) {  // checkpoints (state_archive.hpp)
  a("cell_a", c.cell_a), a("cell_b", c.cell_b), a("length", c.length), a("aperture", c.aperture);
  a("liquid_flow", c.liquid_flow), a("gas_flow", c.gas_flow);
  a("water_mass_flow", c.water_mass_flow), a("air_mass_flow", c.air_mass_flow);
  a("conductance", c.conductance), a("liquid_conductance", c.liquid_conductance);
  a("gas_conductance", c.gas_conductance), a("conductance_aperture", c.conductance_aperture);
  a("conductance_alpha", c.conductance_alpha);
  a("cell_channel_start", c.cell_channel_start), a("cell_channel", c.cell_channel);
}

struct CellEquilibrium {
  double liquid_fraction = 0, pressure = 0, liquid_density = 0, gas_density = 0;
  double vapour_mass = 0;  // [kg]
  double compliance = 0;   // 1 / K_mix [1/Pa]
  int iterations = 0;
};

// B23 + B10 for one cell of liquid and air, no phase change. alpha_guess: the previous value
// (warm start).
CellEquilibrium equal_pressure_state(const PhaseEos& eos, double liquid_mass, double gas_mass,
                                     double volume, double alpha_guess);

// Whether the equal-pressure state of water_mass and air_mass in V (B23, cavitation on) lies
// below p_cav, decided without solving it where the answer is certain; false where it is
// not (the caller then solves). B23's residual f(alpha) = P_q(alpha) - P_p(alpha) falls with
// alpha, and the liquid is at p_cav at alpha_c = m_q / (rho_q* V). If f is clearly positive
// just above alpha_c, the root lies beyond it and every solve ends there, where the liquid
// is lighter than at p_cav, so below p_cav. "Clearly": f above 1 Pa (a million times its
// round-off, ~1e-6 Pa) at 1e-11 alpha_c above alpha_c (P_q 0.02 Pa below p_cav), with a gas
// volume of at least 1e-6 V, so that f's slope there (at most ~1e10 Pa per unit alpha)
// cannot stop a solve short of the root.
bool equal_pressure_below_cavitation(const PhaseEos& eos, double water_mass, double air_mass,
                                     double volume);

// The state of a cell holding water_mass of water and air_mass of air in V: with cavitation
// off (or when the all-liquid state is at or above p_cav) equal_pressure_state with all the
// water liquid, so vapour condenses first on recompression. Below p_cav a cavity opens:
// P = p_cav, the liquid at its density there and the vapour mass that fills the rest of V,
//   m_v = (V - W / rho_q* - m_air / rho_air*) / (1 / rho_v* - 1 / rho_q*),
// which keeps the water W = m_liquid + m_v exact. Once all the water is vapour the cell is a
// gas of vapour and air (B23 with the vapour branch in place of the liquid), below p_cav.
// The compliance of a cell holding vapour counts its vapour volume as liquid: a cavity
// closes within a step, and the explicit limit must hold for the liquid it becomes.
CellEquilibrium cell_state(const PhaseEos& eos, double water_mass, double air_mass, double volume,
                           double alpha_guess);

// The loops below take a thread count: each writes only its own cell's or channel's entries
// in a fixed order, so the results are bit-identical for any count.

// Step 1. `current`: the caller has just computed the conductances (channel_conductances)
// and no liquid fraction or aperture has changed since, as after an implicit pressure solve,
// which moves only pressures: their refresh is skipped.
enum class Conductances : std::uint8_t { refresh, current };
void channel_flows(const Viscosities& mu, const FluidCells& cells, FluidChannels& ch, int threads = 1,
                   Conductances conductances = Conductances::refresh);
// Only the conductances of step 1 (ch.conductance and the cached c_q, c_p), no flows.
void channel_conductances(const Viscosities& mu, const FluidCells& cells, FluidChannels& ch, int threads = 1);

struct MassBalanceScratch {
  // Step 2 per cell: the water and air mass the step sends out of it [kg] (the serial sweep
  // only), then the factor that scales its outflows so that it cannot send more than it
  // holds [-].
  std::vector<double> water_outflow, air_outflow;
  std::vector<double> water_outflow_scale, air_outflow_scale;
  std::vector<double> conductance_sum;
};

template <class Archive>
void describe(Archive& a, MassBalanceScratch& s) {  // checkpoints (state_archive.hpp)
  // The scale factors under their old keys, so that earlier checkpoints still read; the
  // outflow sums are rebuilt by every update_masses.
  a("out_liquid", s.water_outflow_scale), a("out_gas", s.air_outflow_scale);
  a("conductance_sum", s.conductance_sum);
}
// Steps 2 and 3.
void update_masses(double dt, FluidCells& cells, const FluidChannels& ch, MassBalanceScratch& s,
                   int threads = 1);
// Step 5 for every free cell (cell_state; uses cells.volume as V^{n+1}); a held cell is left
// to hold_pressures, which sets its whole state from its reservoir.
void update_states(const PhaseEos& eos, FluidCells& cells, int threads = 1);
// Step 6. Adds the mass put in (negative: taken out) to the two totals.
void hold_pressures(const PhaseEos& eos, FluidCells& cells, double& liquid_added, double& gas_added);

// Explicit stability limit [s]: min over free cells of V / (K_mix sum_f C_f), with the Wood
// mixture stiffness K_mix = 1 / (alpha / K_q + (1 - alpha) / K_p) (cells.compliance, set by
// update_states) and the channels' conductances C_f = (c_q + c_p) / L from the last
// channel_flows(). Below this step the update of each cell's pressure is a convex
// combination of its own and its neighbours' (no overshoot).
// `cell`, when given, receives the free cell that sets the limit (cells.size() if none).
double stability_limit(const FluidCells& cells, const FluidChannels& ch, MassBalanceScratch& s,
                       std::size_t* cell = nullptr);

}  // namespace porodem
