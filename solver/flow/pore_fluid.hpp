// The two-phase pore fluid on the virtual pore network (paper Appendix B, model-notes 3),
// as the DEM loop sees it. The DEM owns the particles and interactions and passes read-only
// views; PoreFluid owns the triangulation, pores, channels and the phase masses.
//
// Per DEM step the tension test calls:
//   fluid.advance(dt_advance, particles, interactions)   // every m-th step (sub-cycling)
//   fluid.add_forces(particles, fx, fy, torque)           // every step
//   or fluid.follow_deformation(particles) on the steps in between (multi-rate coupling)
// where m is chosen from stable_time_step(). advance() re-triangulates itself when a
// particle has moved more than remesh_distance since the last triangulation.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "interaction_state.hpp"
#include "model_parameters.hpp"
#include "result_sink.hpp"

namespace porodem {

class StateWriter;
class StateReader;

struct ParticleView {
  std::size_t n = 0;
  const double* x = nullptr;       // current centre [m]
  const double* y = nullptr;
  const double* radius = nullptr;  // [m]
  const double* vx = nullptr;      // [m/s] (for dV/dt, B19)
  const double* vy = nullptr;
};


// Every DEM interaction (candidate pair) of this step. Pairs not listed do not touch.
struct InteractionView {
  std::size_t n = 0;
  const std::int32_t* a = nullptr;     // particle indices, a < b
  const std::int32_t* b = nullptr;
  const double* normal_force = nullptr;  // Fn [N], compression positive (0 when apart)
  const std::uint8_t* state = nullptr;   // InteractionState
  std::uint64_t version = 0;             // changes whenever the list itself is rebuilt
};

struct FluidTotals {
  double mean_pressure = 0;         // pore-volume-weighted [Pa]
  double mean_fluid_speed = 0;      // mean over channels of |flow speed| [m/s]
  double max_fluid_speed = 0;       // [m/s]
  double water_mass = 0;            // liquid plus vapour [kg] (unit third dimension)
  double liquid_mass = 0;           // [kg]
  double vapour_mass = 0;           // [kg]
  double gas_mass = 0;              // air [kg]
  double mean_liquid_fraction = 0;  // pore-volume-weighted [-]
  double vapour_fraction = 0;       // share of the pore volume holding vapour [-]
  double max_pressure = 0;          // highest cell pressure (at the last flow solve) [Pa]
  double pore_volume = 0;           // the cells' void volume (unit third dimension) [m3]
};

template <class Archive>
void describe(Archive& a, FluidTotals& t) {  // checkpoints (state_archive.hpp)
  a("mean_pressure", t.mean_pressure), a("mean_fluid_speed", t.mean_fluid_speed);
  a("max_fluid_speed", t.max_fluid_speed), a("water_mass", t.water_mass), a("liquid_mass", t.liquid_mass);
  a("vapour_mass", t.vapour_mass), a("gas_mass", t.gas_mass);
  a("mean_liquid_fraction", t.mean_liquid_fraction), a("vapour_fraction", t.vapour_fraction);
  a("max_pressure", t.max_pressure), a("pore_volume", t.pore_volume);
}

struct FluidStatistics {
  std::int64_t remeshes = 0;
  std::int64_t remeshed_pores = 0;  // pores that vanished in remeshes (state carried over)
  std::int64_t pooled_cavities = 0; // remesh cavities pooled with their neighbours (remesh.hpp)
  // Vanished pores whose centroid lay in no new pore, and the farthest their masses went [m].
  std::int64_t remesh_fallbacks = 0;
  double remesh_max_fallback_distance = 0;
  std::int64_t geometry_evaluations = 0;  // advances (and remeshes) that evaluated any pore exactly
  std::int64_t pore_evaluations = 0;      // exact void-area and force-geometry evaluations of one pore
  std::int64_t fluid_steps = 0;
  // Implicit scheme: conjugate-gradient iterations and direct (Cholesky) solves.
  std::int64_t implicit_iterations = 0, implicit_direct_solves = 0;
  double time_fluid = 0;   // wall seconds in the flow update
  double time_remesh = 0;  // wall seconds in re-triangulation and state transfer
  // Network and step figures (the latest triangulation / advance).
  std::int64_t pores = 0, cells = 0, channels = 0, trimmed_faces = 0, hidden_particles = 0;
  // The interval to the next advance as the last advance (or the initial state) left it:
  // the stable explicit step, floored and bounded as advance_interval() says [s].
  double advance_interval = 0;
  double last_sub_step = 0;     // sub-step used in the last advance [s]
  // Mass put in (negative: taken out) by held boundary pores: water, air [kg].
  double held_liquid_added = 0, held_gas_added = 0;
  // Multi-rate coupling (flow_solve_steps > 1, undrained_pressure.hpp): DEM steps on which
  // liquid cells followed their volume undrained, and flow solves brought forward by a
  // volume change beyond the linear bound.
  std::int64_t undrained_steps = 0, early_solves = 0;
  // Largest undrained spring constant of the gas-free liquid cells on one particle, at the
  // initial state and every remesh (Gershgorin's bound, undrained_pressure.hpp) [N/m].
  double max_undrained_stiffness = 0;
  // Over the initial state and every advance so far: the lowest cell pressure [Pa], the largest share of the pore
  // volume holding vapour [-] and the largest vapour mass [kg].
  double min_pressure = 0, max_vapour_fraction = 0, max_vapour_mass = 0;
  // Smallest mass of either phase in any cell, and the liquid fraction's range [kg], [-].
  double min_phase_mass = 0, min_liquid_fraction = 0, max_liquid_fraction = 0;
};

template <class Archive>
void describe(Archive& a, FluidStatistics& s) {  // checkpoints (state_archive.hpp)
  a("remeshes", s.remeshes), a("remeshed_pores", s.remeshed_pores), a("pooled_cavities", s.pooled_cavities);
  a("remesh_fallbacks", s.remesh_fallbacks), a("remesh_max_fallback_distance", s.remesh_max_fallback_distance);
  a("geometry_evaluations", s.geometry_evaluations), a("pore_evaluations", s.pore_evaluations);
  a("fluid_steps", s.fluid_steps);
  a("implicit_iterations", s.implicit_iterations), a("implicit_direct_solves", s.implicit_direct_solves);
  a("time_fluid", s.time_fluid), a("time_remesh", s.time_remesh);
  a("pores", s.pores), a("cells", s.cells), a("channels", s.channels);
  a("trimmed_faces", s.trimmed_faces), a("hidden_particles", s.hidden_particles);
  // The old key, so that checkpoints written before the rename still read.
  a("stable_time_step", s.advance_interval), a("last_sub_step", s.last_sub_step);
  a("held_liquid_added", s.held_liquid_added), a("held_gas_added", s.held_gas_added);
  a("undrained_steps", s.undrained_steps), a("early_solves", s.early_solves);
  a("max_undrained_stiffness", s.max_undrained_stiffness);
  a("min_pressure", s.min_pressure), a("max_vapour_fraction", s.max_vapour_fraction);
  a("max_vapour_mass", s.max_vapour_mass), a("min_phase_mass", s.min_phase_mass);
  a("min_liquid_fraction", s.min_liquid_fraction), a("max_liquid_fraction", s.max_liquid_fraction);
}

// Sides of the specimen box; a pore belongs to a side through its outer edges (by the
// edge's outward normal).
enum class BoundarySide : std::uint8_t { left = 0, right = 1, bottom = 2, top = 3 };

// Flow from the held pores of one side into the rest of the network (last step).
struct SideFlow {
  double liquid_mass = 0, gas_mass = 0;      // water, air [kg/s]
  double liquid_volume = 0, gas_volume = 0;  // [m3/s]
  std::int64_t pores = 0;                    // pores on that side
};

class PoreFluid {
 public:
  // Triangulates the initial configuration and fills every pore with saturation alpha_q at
  // P0. `box_width`/`box_height` is the specimen box (for boundary trimming), `thickness`
  // the specimen thickness t used for fluid forces (B27, B28).
  PoreFluid(const FluidParameters& params, double box_width, double box_height, double thickness,
            const ParticleView& particles, const InteractionView& interactions);
  ~PoreFluid();
  PoreFluid(PoreFluid&&) noexcept;
  PoreFluid& operator=(PoreFluid&&) noexcept;

  // Worker threads for the per-pore geometry loops (each pore writes only its own entries,
  // so the results do not depend on the count).
  void set_threads(int threads);

  // The step of the DEM loop that advances this fluid [s]. With fluid_scheme = implicit
  // the fluid may then be advanced at this interval even where its explicit limit is
  // shorter (stable_time_step()); 0 (the default): no such floor.
  void set_coupling_step(double dt);

  // Longest interval between two advances for the current state [s]: the stable explicit
  // step (explicit scheme), at least the coupling step (implicit scheme), and in both
  // never longer than the deformation limit.
  double stable_time_step() const;
  // The interval to the next advance as the last advance left it (statistics().
  // advance_interval, without gathering the statistics) [s].
  double advance_interval() const;
  // Advance the fluid by dt (sub-steps internally if dt exceeds the stable step).
  void advance(double dt, const ParticleView& particles, const InteractionView& interactions);
  // The DEM step after the contact forces of a step without an advance (flow_solve_steps
  // > 1): liquid cells follow their volume change undrained (undrained_pressure.hpp), with
  // flow_between_solves = linear also flowing between cells (flow_between_solves.hpp). Returns
  // true when the fluid must be advanced now instead (a cell's volume changed beyond the
  // linear bound); false when add_forces() holds this step's forces.
  // `since_advance`: the time since the last advance [s].
  bool follow_deformation(const ParticleView& particles, double since_advance);
  // Add the pressure (B26, B27) and channel shear (B25, B28) forces, gauge pressure P - P0.
  void add_forces(const ParticleView& particles, std::span<double> fx, std::span<double> fy,
                  std::span<double> torque) const;

  FluidTotals totals() const;
  FluidSnapshot snapshot() const;
  FluidStatistics statistics() const;

  // Hold the pores of one side at `pressure` [Pa] from now on (the permeability test's inlet
  // and outlet); the boundary parameter (sealed / drained) applies to the other sides.
  void hold_side(BoundarySide side, double pressure);
  SideFlow side_flow(BoundarySide side) const;

  // Checkpoints (state_archive.hpp): the network with its opening hysteresis, the geometry
  // of the last exact evaluation, every cell's masses and state, the undrained tracking and
  // the counters. read_state() replaces the state of a fluid built with the same parameters
  // on the same specimen.
  void write_state(StateWriter& out) const;
  void read_state(StateReader& in);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace porodem
