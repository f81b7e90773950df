// Undrained pore pressure between two flow solves: the multi-rate coupling (issue 20,
// lever 2; docs/MODEL.md "Multi-rate coupling").
//
// The flow between cells (B3-B7, B18-B23) is solved every flow_solve_steps DEM steps. In
// between, a cell that holds water and no air still acts on its particles at every step as
// the stiff spring it is: its pressure follows its own volume V, undrained, on the water's
// equation of state linearised about the last flow solve s, with its cavitation kink
// (model-notes 3):
//
//   P(V) = p_cav + max(0, (V* - V) / (V_s C))        (cavitation on)
//   P(V) = P_s - (V - V_s) / (V_s C)                  (cavitation off)
//   V - V_s = sum_k grad_k . (x_k - x_k,s)            (B19 to first order)
//
// V_s the cell volume at the solve [m3], C = 1 / K the liquid's compliance [1/Pa]
// (pore_mass_balance.hpp; at p_cav for a cavity), grad_k = dV/dx_k of each pore of the cell
// (pore_geometry.hpp) [m3/m], x_k the particle positions [m]. V* is the volume at which the
// water is at p_cav: V_s (1 + (P_s - p_cav) C) for a cell of liquid, its liquid volume
// V_s - V_vapour for a cavity (computed as the pressure change from P_s, so that no change
// of volume is exactly no change of pressure). So a liquid cell stretched below p_cav opens a cavity and a
// cavity squeezed past its vapour volume closes, within the step, without a flow solve. The
// pressure change dP = P - P_s acts through the same virtual work as the pressure itself
// (B26, fluid_forces.hpp): F_k += t dP grad_k, t the thickness [m]. Nothing else changes
// between solves: masses, liquid fractions and the shear forces stay those of the solve, so
// the mass of each phase is conserved exactly as before, and the next solve recomputes
// every pressure, and the vapour, from the masses and volumes through the full equation of
// state.
//
// Cells with air follow the same linear law (floored at p_cav) where they are stiff, their
// compliance at most max_compliance (pore_fluid.cpp: 100 / K of the liquid at P0, so a cell
// holding a trace of air, as in the pores a drained boundary feeds, follows, and a partly
// saturated one does not); every other cell keeps its solved pressure, as every cell does
// with flow_solve_steps = 1 (its compliance lets the advances lie far apart anyway). Every
// cavity follows: at p_cav until it closes. A cavity that holds air and closes is then the
// spring of its water and its trapped air together, the air on its isotherm from the
// cavity's gas pressure p_g (Cavitation::gas_pressure; the ideal gas, which PR air is to
// 1e-4 below 1 MPa):
//
//   s = V_a (1 - p_g / P) + V_w C (P - p_g),  P >= p_g                (closed_cavity_pressure)
//
// s the volume squeezed past the vapour's [m3], V_a the air's volume at p_g (its mass over
// Cavitation::air_density) [m3], V_w = V_s - V_vapour - V_a the water's [m3]: the positive
// root of a quadratic in P - p_g. A trace of air, whose whole volume at p_cav squeezed
// into the water would change the pressure by less than kTraceAirPressure, is left out
// (V_a = 0): the closed cavity is then the water's spring alone, as the pores a drained
// boundary feeds hold. One event ends the picture, and follow_undrained() then asks for a
// flow solve at once instead of waiting for the next one: a followed cell's volume changes
// by more than kLinearVolumeChange x V_s (the linearisation's range). A growing cavity has
// no linear range to leave: its pressure is p_cav however far it opens, and only its
// compression (toward closing) is bounded.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "flow/fluid_forces.hpp"
#include "flow/pore_geometry.hpp"
#include "flow/pore_mass_balance.hpp"

namespace porodem {

inline constexpr double kLinearVolumeChange = 1e-3;  // [-]
inline constexpr double kTraceAirPressure = 1e3;     // [Pa], 1 % of P0

// Each cell's volume gradient per particle, its pores' gradients summed where they share a
// particle (dV/dx, dV/dy of the cell) [m3/m]: cell c's entries are start[c] .. start[c + 1],
// gradient interleaved (x, y). Fixed between exact geometry evaluations.
struct CellGradients {
  std::vector<std::int32_t> start, particle;
  std::vector<double> gradient;
  std::int64_t evaluation = -1;  // the exact evaluation it was gathered from
};

template <class Archive>
void describe(Archive& a, CellGradients& g) {  // checkpoints (state_archive.hpp)
  a("start", g.start), a("particle", g.particle), a("gradient", g.gradient), a("evaluation", g.evaluation);
}
void gather_cell_gradients(const PoreGeometry& g, std::span<const std::int32_t> pore_cell,
                           std::size_t cells, CellGradients& out);

// The cells followed since the last flow solve (follows_undrained).
struct UndrainedTracking {
  std::vector<std::int32_t> cells;         // followed cells
  std::vector<double> vapour_volume;       // per followed cell: its cavity at the solve [m3]
  std::vector<double> compliance;          // per followed cell: C [1/Pa]
  std::vector<double> air_volume;          // per followed cavity: V_a at p_g, 0 for a trace [m3]
  std::vector<double> position_solve;      // particle positions at the solve, (x, y) [m]
  std::vector<double> displacement;        // per particle since the solve, (x, y) [m] (scratch of each follow)
  std::vector<double> pressure_change;     // per followed cell, dP [Pa]
  // per followed cell, dV/dP of its law at this step [m3/Pa]; +inf where the pressure is
  // held at p_cav (an open cavity, or water stretched to p_cav) (scratch of each follow)
  std::vector<double> storage;
  double volume_weighted_pressure_change = 0;  // sum of V_s dP [Pa m3] (the mean pressure's)
  std::vector<double> force;               // per particle, the forces of dP, (x, y) [N]
  bool active() const { return !cells.empty(); }
};

template <class Archive>
void describe(Archive& a, UndrainedTracking& t) {  // checkpoints (state_archive.hpp)
  a("cells", t.cells), a("vapour_volume", t.vapour_volume), a("compliance", t.compliance);
  a("air_volume", t.air_volume), a("position_solve", t.position_solve);
  a("pressure_change", t.pressure_change);
  a("volume_weighted_pressure_change", t.volume_weighted_pressure_change), a("force", t.force);
}

// Whether cell c follows its volume between solves (not held): a cavity, or a cell without
// vapour whose compliance is at most `max_compliance` [1/Pa].
bool follows_undrained(const FluidCells& cells, std::size_t c, double max_compliance);

// At a flow solve: selects the followed cells and keeps the particle positions.
// `vapour_volume`: per cell [m3].
void start_undrained_tracking(const FluidCells& cells, std::span<const double> vapour_volume,
                              const Cavitation& cavitation, double max_compliance,
                              const ParticleCoordinates& p, UndrainedTracking& t);

// Why follow_undrained() asks for a flow solve now, or that it does not (`followed`).
enum class UndrainedFollow : std::uint8_t { followed, beyond_linear_range };

// One DEM step after the solve: dP of every followed cell and its forces into t.force.
// Returns `followed` when t.force holds this step's forces, else the event that needs a flow
// solve now. `cavitation.enabled` selects the law. `with_forces` false: dP only (the flow
// between solves, flow_between_solves.hpp, computes the forces of its own pressures).
UndrainedFollow follow_undrained(const FluidCells& cells, const CellGradients& gradients,
                      const Cavitation& cavitation, const ParticleCoordinates& p, double thickness,
                      UndrainedTracking& t, bool with_forces = true);

// The pressure of a closed cavity squeezed by `squeezed` past its vapour volume [Pa]: its
// air (`air_volume` at `gas_pressure`) on the isotherm and its water (`water_volume`, of
// compliance `compliance`) at one pressure (the law above). Without air, the water's line.
double closed_cavity_pressure(double squeezed, double air_volume, double water_volume,
                              double compliance, double gas_pressure);

// Largest spring constant the followed cells without vapour put on one particle [N/m], Gershgorin's
// bound on their undrained stiffness: the stiffness the DEM step must also resolve.
double undrained_particle_stiffness(const FluidCells& cells, const CellGradients& gradients,
                                    double max_compliance, std::size_t particles, double thickness);

}  // namespace porodem
