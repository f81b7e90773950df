// Darcy permeability of a rigid specimen (paper section 3): liquid only (saturation 1),
// the left pores held at P0 + dP, the right pores at P0, top and bottom sealed; the fluid
// model runs until the flux is steady, then
//   kappa = Q mu_q L / (A dP)                                                     [m2]
// with Q the steady volumetric flow [m3/s] over the unit depth (the mean of the inflowing
// and outflowing mass flow, divided by the liquid density at P0 + dP / 2), L = W0 the specimen length along the flow [m], A = H0 x 1 m its cross-section,
// dP [Pa], mu_q [Pa s].
#pragma once

#include <cstdint>
#include <span>

#include "flow/pore_fluid.hpp"
#include "model_parameters.hpp"
#include "run_control.hpp"

namespace porodem {

struct PermeabilityResult {
  double permeability = 0;        // [m2]
  double flux = 0;                // Q [m3/s]
  double inflow = 0, outflow = 0; // [m3/s]
  double pressure_difference = 0; // [Pa]
  double length = 0, area = 0;    // L [m], A [m2]
  double simulated_time = 0;      // [s]
  double dt_fluid = 0;            // sub-step at the end [s]
  std::int64_t pores = 0, cells = 0, channels = 0, steps = 0, remeshes = 0;
  std::int64_t inlet_pores = 0, outlet_pores = 0;
  bool converged = false;
  double wall_s = 0;
};

struct SteadyFlowCriterion {
  double balance = 1e-6;   // |M_in - M_out| / M (mass flows)
  double change = 1e-7;    // relative change of Q over one check interval
  std::int64_t max_steps = 20'000'000;
};

// x, y, radius: the particles [m]; box [0, width] x [0, height]. `fluid` supplies
// viscosities, P0, temperature, aperture law, dP (pressure_difference), remesh distance and
// time-step safety; saturation and boundary are overridden (1, sealed). `interactions`:
// the specimen's bonds and contacts with their normal forces, which set the S2S
// apertures through B1; empty: every overlapping pair is an unloaded S2S channel.
PermeabilityResult darcy_permeability(std::span<const double> x, std::span<const double> y,
                                      std::span<const double> radius, double width, double height,
                                      double thickness, const FluidParameters& fluid,
                                      const RunControl& control = {},
                                      const SteadyFlowCriterion& steady = {},
                                      const InteractionView& interactions = {});

}  // namespace porodem
