#include "flow/flow_between_solves.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace porodem {

namespace {
// The solve reads P*, C and which cells are cavities (fixed) from the cells: the followed
// state is swapped in for the call and out again, whatever the call does.
struct SwappedIn {
  FluidCells& cells;
  FlowBetweenSolves& s;
  SwappedIn(FluidCells& c, FlowBetweenSolves& scratch) : cells(c), s(scratch) { swap(); }
  ~SwappedIn() { swap(); }
  SwappedIn(const SwappedIn&) = delete;
  SwappedIn& operator=(const SwappedIn&) = delete;
  void swap() {
    cells.pressure.swap(s.start_pressure);
    cells.compliance.swap(s.compliance);
    cells.vapour_mass.swap(s.fixed);
  }
};
}  // namespace

void follow_with_flow(double elapsed, FluidCells& cells, const FluidChannels& channels,
                      const CellGradients& gradients, double thickness, FlowBetweenSolves& scratch,
                      UndrainedTracking& t) {
  if (!(elapsed > 0)) throw std::invalid_argument("follow_with_flow: the time since the solve must be positive");
  const std::size_t n = cells.size();
  scratch.start_pressure.assign(cells.pressure.begin(), cells.pressure.end());
  scratch.compliance.assign(cells.compliance.begin(), cells.compliance.end());
  scratch.fixed.assign(cells.vapour_mass.begin(), cells.vapour_mass.end());
  for (std::size_t i = 0; i < t.cells.size(); ++i) {
    const auto c = static_cast<std::size_t>(t.cells[i]);
    scratch.start_pressure[c] += t.pressure_change[i];
    const bool held = !(t.storage[i] < std::numeric_limits<double>::infinity());
    scratch.fixed[c] = held ? 1.0 : 0.0;  // the solve fixes a cell holding vapour
    if (!held) scratch.compliance[c] = t.storage[i] / cells.volume[c];
  }
  {
    const SwappedIn followed(cells, scratch);
    scratch.step.solve(elapsed, cells, channels, scratch.pressure);
  }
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
