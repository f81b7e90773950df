#include "flow/flow_between_solves.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace porodem {

void follow_with_flow(double elapsed, const FluidCells& cells, const FluidChannels& channels,
                      const CellGradients& gradients, double thickness, FlowBetweenSolves& scratch,
                      UndrainedTracking& t) {
  if (!(elapsed > 0)) throw std::invalid_argument("follow_with_flow: the time since the solve must be positive");
  const std::size_t n = cells.size();
  // The solve's system (implicit_pressure.cpp) with the followed cells' P*, storage and
  // fixed pressures in place of the cells' own.
  scratch.start_pressure.assign(cells.pressure.begin(), cells.pressure.end());
  scratch.compliance.assign(cells.compliance.begin(), cells.compliance.end());
  scratch.fixed.resize(n);
  scratch.fixed_pressure.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    scratch.fixed[c] = fixed_in_pressure_step(cells, c);
    scratch.fixed_pressure[c] = fixed_step_pressure(cells, c);
  }
  for (std::size_t i = 0; i < t.cells.size(); ++i) {
    const auto c = static_cast<std::size_t>(t.cells[i]);
    const double p = cells.pressure[c] + t.pressure_change[i];
    const bool at_cavitation = !(t.storage[i] < std::numeric_limits<double>::infinity());
    scratch.start_pressure[c] = p;
    scratch.fixed_pressure[c] = p;
    scratch.fixed[c] = at_cavitation;  // a cavity that has closed takes part in the flow
    if (!at_cavitation) scratch.compliance[c] = t.storage[i] / cells.volume[c];
  }
  scratch.step.solve(elapsed,
                     PressureStepCells{cells.volume, scratch.compliance, scratch.start_pressure, scratch.fixed,
                                       scratch.fixed_pressure},
                     channels, scratch.pressure);
  auto& change = scratch.pressure;  // P - P_s from here on
  double weighted = 0;
  for (std::size_t c = 0; c < n; ++c) {
    change[c] -= cells.pressure[c];
    weighted += cells.volume[c] * change[c];
  }
  t.volume_weighted_pressure_change = weighted;
  const std::int32_t* const first = gradients.start.data();
  const std::int32_t* const particle = gradients.particle.data();
  const double* const grad = gradients.gradient.data();
  double* const f = t.force.data();
  std::fill(t.force.begin(), t.force.end(), 0.0);
  for (std::size_t c = 0; c < n; ++c) {
    const double w = change[c] * thickness;
    if (w == 0) continue;
    for (auto e = first[c]; e < first[c + 1]; ++e) {
      const auto j = particle[e];
      f[2 * j] += w * grad[2 * e];
      f[2 * j + 1] += w * grad[2 * e + 1];
    }
  }
}

}  // namespace porodem
