#include "flow/darcy_permeability.hpp"

#include <chrono>
#include <cmath>
#include <vector>

#include "flow/pore_fluid.hpp"
#include "flow/pore_mass_balance.hpp"

namespace porodem {

PermeabilityResult darcy_permeability(std::span<const double> x, std::span<const double> y,
                                      std::span<const double> radius, double width, double height,
                                      double thickness, const FluidParameters& fluid,
                                      const RunControl& control, const SteadyFlowCriterion& steady,
                                      const InteractionView& interactions) {
  const auto t0 = std::chrono::steady_clock::now();
  FluidParameters fp = fluid;
  fp.enabled = true;
  fp.saturation = 1.0;
  fp.boundary = FluidBoundary::sealed;
  const std::size_t n = x.size();
  std::vector<double> zero(n, 0.0);
  const ParticleView particles{n, x.data(), y.data(), radius.data(), zero.data(), zero.data()};
  PoreFluid pf(fp, width, height, thickness, particles, interactions);
  const double p0 = fp.initial_pressure, dp = fp.pressure_difference;
  pf.hold_side(BoundarySide::left, p0 + dp);
  pf.hold_side(BoundarySide::right, p0);
  // A rigid specimen has no DEM step: the implicit scheme goes in steps of
  // implicit_step_ratio explicit limits (the explicit one in its stable steps).
  if (fp.scheme == FluidScheme::implicit_euler) pf.set_coupling_step(fp.implicit_step_ratio * pf.stable_time_step());

  PermeabilityResult r;
  r.pressure_difference = dp;
  r.length = width;
  r.area = height * 1.0;
  double q_last = 0;
  const double rho_mean = PhaseEos(PhaseModel{fp.temperature, fp.liquid_eos}).liquid.density(p0 + 0.5 * dp);
  auto last_report = std::chrono::steady_clock::now();
  while (true) {
    if (control.cancelled()) throw RunCancelled();
    const double chunk = 500.0 * pf.stable_time_step();
    pf.advance(chunk, particles, interactions);
    r.simulated_time += chunk;
    const auto in = pf.side_flow(BoundarySide::left);
    const auto out = pf.side_flow(BoundarySide::right);
    r.inflow = in.liquid_volume;
    r.outflow = -out.liquid_volume;
    r.inlet_pores = in.pores;
    r.outlet_pores = out.pores;
    // Steady state balances mass; the volume flows differ by the liquid's compression
    // (dP / K), so Q is the mean mass flow over the density at the mean pressure.
    const double m_in = in.liquid_mass, m_out = -out.liquid_mass;
    const double q = 0.5 * (m_in + m_out) / rho_mean;
    const auto st = pf.statistics();
    r.steps = st.fluid_steps;
    const bool balanced = std::fabs(m_in - m_out) <= steady.balance * std::fabs(m_in + m_out) * 0.5;
    const bool still = std::fabs(q - q_last) <= steady.change * std::fabs(q);
    q_last = q;
    if (control.report && std::chrono::steady_clock::now() - last_report > std::chrono::duration<double>(control.report_interval_s)) {
      Progress pr;
      pr.steps = r.steps;
      pr.fraction = std::min(1.0, std::fabs(q) > 0 ? steady.balance / std::max(steady.balance, std::fabs(r.inflow - r.outflow) / std::fabs(q)) : 0.0);
      control.report(pr);
      last_report = std::chrono::steady_clock::now();
    }
    if ((balanced && still && q > 0) || r.steps >= steady.max_steps) {
      r.converged = balanced && still && q > 0;
      r.flux = q;
      break;
    }
  }
  const auto st = pf.statistics();
  r.pores = st.pores;
  r.cells = st.cells;
  r.channels = st.channels;
  r.remeshes = st.remeshes;
  r.dt_fluid = st.last_sub_step;
  r.permeability = r.flux * fp.liquid_viscosity * r.length / (r.area * dp);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace porodem
