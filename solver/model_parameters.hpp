// The physics' own parameter structs, all SI (m, s, kg, Pa, K). Built once from the
// user-facing Parameters by to_model(); the solver never sees mm or MPa.
#pragma once

#include <cstdint>

#include <limits>

#include "flow/liquid_eos.hpp"

namespace porodem {

struct SpecimenParameters {
  double width = 0.05;          // W0 [m]
  double height = 0.05;         // H0 [m]
  double d_min = 1.0e-3;        // [m]
  double d_max = 1.8e-3;        // [m]
  double porosity = 0.05;       // 2D void fraction [-]
  std::uint64_t seed = 1;
  double notch_depth = 2.5e-3;  // [m]
  double notch_height = 1.4e-3; // [m]
  // > 0: each notch is the notch_particles particles of the mid-height band nearest its
  // edge (notch_depth then unused) [-].
  int notch_particles = 5;
  double thickness = 1.4e-3;    // t [m], stress and fluid forces
};

enum class InitialStateKind { stress_free, residual };

// The specimen's state at t = 0 (model-notes 1, docs/MODEL.md 3.3; initial_state.cpp).
struct InitialStateParameters {
  InitialStateKind kind = InitialStateKind::stress_free;
  double bonding_stress = 0.0;       // mean contact normal stress Fn / Rs^2 at bonding [Pa]
  double relaxation_damping = 0.7;   // Cundall damping while the residual field relaxes [-]
  double kinetic_fraction = 1e-4;    // relaxed once E_kin < this x its peak [-]
  std::int64_t max_steps = 400000;   // relaxation bound; beyond it the run fails [-]
};

struct ContactParameters {
  double modulus = 27e9;              // E_c [Pa] (A3)
  double poisson_ratio = 0.2;         // nu_c [-] (A3)
  double cohesion = 120e6;            // C [Pa] (A6)
  double tensile_strength = 24e6;     // T [Pa] (A6)
  double friction_angle = 0.3141592653589793;  // mu_c [rad] (A4, A5)
  double density = 2600.0;            // rho [kg/m3], times density_scaling
  double density_scaling = 1.0;       // f [-] (dem/density_scaling.hpp), already in density
  double damping = 0.08;              // alpha_d [-] (A7)
};

// Which way the top row moves (issue 22): away from the bottom row or toward it.
enum class LoadingTest { tension, compression };

struct LoadingParameters {
  LoadingTest test = LoadingTest::tension;
  double platen_friction = 0.0;       // Coulomb coefficient of the platens, compression [-]
  double strain_rate = 0.01;          // [1/s]
  double max_strain = 5e-4;           // [-]
  double stop_stress_fraction = 0.3;  // [-]
  double time_step_safety = 0.2;      // [-]
  double dt_cap = 0.0;                // [s], 0 = none
  double curve_interval_strain = 2e-6;     // [-]
  double snapshot_interval_strain = 5e-5;  // [-]
  double gauge_length = 0.0;               // extensometer length [m], 0 = H0 / 2
  int threads = 1;
};

enum class FluidBoundary { sealed, drained };

// How the mass balance advances (flow/pore_fluid.cpp): explicit sub-steps below the
// stability limit (the paper's scheme), or one linearly implicit pressure step per advance
// (flow/implicit_pressure.hpp).
enum class FluidScheme { explicit_euler, implicit_euler };
// Multi-rate coupling, between two flow solves: each followed cell undrained
// (flow/undrained_pressure.hpp), or with the flow on the last solve's conductances
// (flow/flow_between_solves.hpp).
enum class BetweenSolves { undrained, linear_flow };

struct FluidParameters {
  bool enabled = false;               // saturation > 0
  double saturation = 0.0;            // alpha_q initial [-]
  double liquid_viscosity = 10.02e-4; // mu_q [Pa s]
  double gas_viscosity = 2.0507e-5;   // mu_p [Pa s]
  double initial_pressure = 0.1e6;    // P0 [Pa]
  double temperature = 293.15;        // T [K]
  FluidBoundary boundary = FluidBoundary::sealed;
  double h_inf = 4.5e-7;              // [m] (B1)
  double h0 = 3.25e-6;                // [m] (B1)
  double beta = 1.0;                  // [-] (B1)
  double gamma = 0.012;               // [-] (B2)
  double remesh_distance = 5e-5;      // [m]
  double time_step_safety = 0.5;      // [-]
  double pressure_difference = 0.01e6;  // [Pa], permeability test
  // Pores whose void is below this fraction of the mean pore void are merged with their
  // best-connected neighbour into one fluid cell (flow/pore_fluid.cpp) [-].
  double min_cell_volume_fraction = 0.1;
  // Exact pore geometry once two neighbours' relative position has changed by this much
  // since the last exact evaluation; first-order volumes in between (flow/pore_fluid.cpp) [m].
  double geometry_update_distance = 1e-7;
  // Liquid EOS (Peng-Robinson, the paper; or Tait, water's measured compressibility).
  LiquidEosKind liquid_eos = LiquidEosKind::peng_robinson;
  // Cavitation (model-notes section 3): on by default; p_cav [Pa], NaN = the saturation
  // pressure of water at the temperature.
  bool cavitation = true;
  double cavitation_pressure = std::numeric_limits<double>::quiet_NaN();
  // Bound on the fluid sub-steps of one advance (one or more DEM steps): a run whose
  // explicit fluid step collapses fails with the reason instead of hanging [-].
  std::int64_t max_sub_steps = 10000;
  FluidScheme scheme = FluidScheme::implicit_euler;
  // Implicit scheme: the longest fluid step as a multiple of the explicit stability limit
  // (the accuracy bound beside the deformation limit; pore_fluid.cpp) [-].
  double implicit_step_ratio = 1000;
  // Implicit scheme: DEM steps between two flow solves (multi-rate coupling,
  // flow/undrained_pressure.hpp); between them gas-free liquid cells follow their own volume
  // undrained. 1: a solve wherever the advance interval allows (every step when saturated) [-].
  std::int64_t flow_solve_steps = 1;
  BetweenSolves between_solves = BetweenSolves::undrained;
};

struct ModelParameters {
  SpecimenParameters specimen;
  InitialStateParameters initial_state;
  ContactParameters contact;
  LoadingParameters loading;
  FluidParameters fluid;
};

}  // namespace porodem
