// Flow between two flow solves on the last solve's conductances: the multi-rate coupling's
// `flow_between_solves = linear` (issue 20; docs/MODEL.md 5.12c).
//
// With flow_solve_steps M > 1 the full flow solve (implicit_pressure.hpp: conductances, the
// equation of state, the mass transfer) runs every M DEM steps. Undrained
// (undrained_pressure.hpp), each followed cell is then a spring of its own for up to M steps,
// although the network shares a volume change among neighbouring cells in about 2e-8 s,
// less than one DEM step: at 1.0 1/s that made the mean-pressure curve differ by 2-3 % of
// its range (M = 4 and 20, docs/VALIDATION.md "Multi-rate coupling"). `linear` lets the
// water flow between the steps too, on the linear problem of the last solve s: at a DEM step
// a time tau after it, the pressures are the implicit step of length tau from s,
//
//   V_i C_i (P_i - P*_i) / tau = sum_f G_f (P_j - P_i)     free cell i (f: its channels)
//   P*_i = P_s,i + dP_u,i
//
// dP_u the undrained change of undrained_pressure.hpp (0 for a cell that does not follow),
// V_i [m3] and G_f [m3/(Pa s)] those of the solve (frozen: no equation of state, no
// conductance, no aperture between solves), tau [s] the DEM steps since s times dt, and
// V_i C_i [m3/Pa] the storage dV/dP: the solve's for a cell that does not follow, that of
// the followed law for one that does (V_s C for water, the air's isotherm plus the water's
// line for a cavity that has closed on its air). Fixed, as in the solve: held cells, and
// every cell at p_cav, an open cavity or water the follow has stretched to p_cav (its vapour
// takes up the volume: a cavity opens there at the next solve). The matrix is an M-matrix,
// so each free pressure lies within the P* and fixed pressures around it (no overshoot; not
// below p_cav where they are not). It is the advance that the next solve would make if it came now with its
// coefficients frozen and the equation of state linearised, and the next solve, which
// integrates the flows over all the steps since s with the full equation of state,
// continues it. The masses do not change between solves (each phase conserved exactly, as
// before), so no flow is integrated twice. Every cell's P_i - P_s,i acts through the
// virtual work of B26 (fluid_forces.hpp): F_k += t (P_i - P_s,i) grad_k.
#pragma once

#include <cstdint>
#include <vector>

#include "flow/implicit_pressure.hpp"
#include "flow/pore_mass_balance.hpp"
#include "flow/undrained_pressure.hpp"

namespace porodem {

// Scratch of one follow (sized here, not checkpointed: every follow computes it again).
struct FlowBetweenSolves {
  ImplicitPressureStep step;           // its own system and counters, apart from the solve's
  std::vector<double> start_pressure;  // P* per cell [Pa]
  std::vector<double> compliance;      // per cell, the followed law's dV/dP over V_s [1/Pa]
  std::vector<std::uint8_t> fixed;     // per cell, 1 where the pressure is fixed
  std::vector<double> fixed_pressure;  // per fixed cell, its pressure [Pa]
  std::vector<double> pressure;        // P per cell, then P - P_s [Pa]
};

// One DEM step `elapsed` [s] (> 0) after the solve, after follow_undrained() has put each
// followed cell's dP_u and storage into t: the forces of every cell's P - P_s into t.force,
// and sum V_s (P - P_s) into t.volume_weighted_pressure_change. `cells` is the solve's state
// (its pressure is P_s), `channels` holds the solve's conductances.
void follow_with_flow(double elapsed, const FluidCells& cells, const FluidChannels& channels,
                      const CellGradients& gradients, double thickness, FlowBetweenSolves& scratch,
                      UndrainedTracking& t);

}  // namespace porodem
