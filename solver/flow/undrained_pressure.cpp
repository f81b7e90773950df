#include "flow/undrained_pressure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace porodem {

namespace {
constexpr double kInfinityPressure = std::numeric_limits<double>::infinity();
}  // namespace

void gather_cell_gradients(const PoreGeometry& g, std::span<const std::int32_t> pore_cell,
                           std::size_t cells, CellGradients& out) {
  // The pores grouped by cell (in pore order within a cell).
  std::vector<std::int32_t> pore_start(cells + 1, 0);
  for (auto c : pore_cell) ++pore_start[c + 1];
  for (std::size_t c = 0; c < cells; ++c) pore_start[c + 1] += pore_start[c];
  std::vector<std::int32_t> pores(pore_start[cells]), fill(pore_start.begin(), pore_start.end() - 1);
  for (std::size_t q = 0; q < pore_cell.size(); ++q) pores[fill[pore_cell[q]]++] = static_cast<std::int32_t>(q);
  out.start.assign(1, 0);
  out.particle.clear();
  out.gradient.clear();
  for (std::size_t c = 0; c < cells; ++c) {
    const std::size_t first = out.particle.size();
    for (auto k = pore_start[c]; k < pore_start[c + 1]; ++k) {
      const auto q = pores[k];
      for (int e = 0; e < 6; ++e) {
        const std::int32_t j = g.volume_particle[6 * q + e];
        if (j < 0) continue;
        std::size_t slot = first;
        while (slot < out.particle.size() && out.particle[slot] != j) ++slot;
        if (slot == out.particle.size()) {
          out.particle.push_back(j);
          out.gradient.push_back(0.0);
          out.gradient.push_back(0.0);
        }
        out.gradient[2 * slot] += g.volume_gradient[12 * q + 2 * e];
        out.gradient[2 * slot + 1] += g.volume_gradient[12 * q + 2 * e + 1];
      }
    }
    out.start.push_back(static_cast<std::int32_t>(out.particle.size()));
  }
}

bool follows_undrained(const FluidCells& cells, std::size_t c, double max_compliance) {
  if (cells.held[c] || !(cells.volume[c] > 0) || !(cells.compliance[c] > 0)) return false;
  return cells.vapour_mass[c] > 0 || cells.compliance[c] <= max_compliance;
}

void start_undrained_tracking(const FluidCells& cells, std::span<const double> vapour_volume,
                              const Cavitation& cavitation, double max_compliance,
                              const ParticleCoordinates& p, UndrainedTracking& t) {
  t.cells.clear();
  t.vapour_volume.clear();
  t.compliance.clear();
  t.air_volume.clear();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (!follows_undrained(cells, c, max_compliance)) continue;
    const bool cavity = cells.vapour_mass[c] > 0;
    const double compliance = cavity ? cavitation.liquid_compliance : cells.compliance[c];
    if (!(compliance > 0)) continue;
    t.cells.push_back(static_cast<std::int32_t>(c));
    t.compliance.push_back(compliance);
    t.vapour_volume.push_back(cavity ? vapour_volume[c] : 0.0);
    // Air that, squeezed into the water, would move the closed cell's pressure by less than
    // kTraceAirPressure is a trace: the closed cell is then the water's spring.
    const double air = cells.air_mass[c] + cells.air_mass_carry[c];
    const double air_volume = air > 0 ? air / cavitation.air_density : 0.0;  // at p_cav [m3]
    const bool holds_air = cavity && air_volume > kTraceAirPressure * cells.volume[c] * compliance;
    t.air_volume.push_back(holds_air ? air_volume : 0.0);
  }
  const std::size_t n = p.x.size();
  t.position_solve.resize(2 * n);
  for (std::size_t j = 0; j < n; ++j) {
    t.position_solve[2 * j] = p.x[j];
    t.position_solve[2 * j + 1] = p.y[j];
  }
  t.pressure_change.assign(t.cells.size(), 0.0);
  t.volume_weighted_pressure_change = 0;
  t.force.assign(2 * n, 0.0);
}

namespace {
// The follow, instantiated apart for the two uses so that the undrained one, the
// quasi-static runs' hot loop, carries none of the storage the flow between solves needs.
template <bool kWithForces>
UndrainedFollow follow(const FluidCells& cells, const CellGradients& gradients, const Cavitation& cavitation,
                       const ParticleCoordinates& p, double thickness, UndrainedTracking& t) {
  const std::size_t np = p.x.size();
  t.displacement.resize(2 * np);  // scratch, not checkpointed: sized here
  double* const d = t.displacement.data();
  const double* const x0 = t.position_solve.data();
  for (std::size_t j = 0; j < np; ++j) {
    d[2 * j] = p.x[j] - x0[2 * j];
    d[2 * j + 1] = p.y[j] - x0[2 * j + 1];
  }
  const std::int32_t* const start = gradients.start.data();
  const std::int32_t* const particle = gradients.particle.data();
  const double* const grad = gradients.gradient.data();
  const std::size_t nf = t.cells.size();
  if constexpr (!kWithForces) t.storage.resize(nf);  // scratch, not checkpointed
  constexpr double kHeld = std::numeric_limits<double>::infinity();
  double weighted = 0;
  for (std::size_t i = 0; i < nf; ++i) {
    const auto c = t.cells[i];
    double dv = 0;
    for (auto e = start[c]; e < start[c + 1]; ++e) {
      const auto j = particle[e];
      dv += grad[2 * e] * d[2 * j] + grad[2 * e + 1] * d[2 * j + 1];
    }
    const double vs = cells.volume[c];
    const bool cavity = t.vapour_volume[i] > 0;
    if (dv < -kLinearVolumeChange * vs || (!cavity && dv > kLinearVolumeChange * vs))
      return UndrainedFollow::beyond_linear_range;
    const double stiffness = 1.0 / (vs * t.compliance[i]);  // [Pa/m3]
    double dp = 0;
    double storage = vs * t.compliance[i];  // [m3/Pa]
    if (cavity) {
      // A cavity: at p_cav until the compression has taken its vapour volume; closed, its
      // water and trapped air are squeezed together.
      const double squeezed = -t.vapour_volume[i] - dv;
      const double air = t.air_volume[i];
      if (squeezed > 0 && air > 0) {
        const double water = vs - t.vapour_volume[i] - air;
        const double closed = closed_cavity_pressure(squeezed, air, water, t.compliance[i], cavitation.gas_pressure);
        dp = closed - cells.pressure[c];
        // ds/dP of the law: the air's isotherm and the water's line.
        storage = air * cavitation.gas_pressure / (closed * closed) + std::max(0.0, water) * t.compliance[i];
      } else {
        dp = std::max(0.0, squeezed * stiffness);
        if (!(squeezed > 0)) storage = kHeld;
      }
    } else {
      dp = -dv * stiffness;
      if (cavitation.enabled && dp <= cavitation.pressure - cells.pressure[c]) {
        dp = cavitation.pressure - cells.pressure[c];
        storage = kHeld;
      }
    }
    if constexpr (!kWithForces) t.storage[i] = storage;
    t.pressure_change[i] = dp;
    weighted += vs * dp;
  }
  t.volume_weighted_pressure_change = weighted;
  if constexpr (!kWithForces) return UndrainedFollow::followed;
  double* const f = t.force.data();
  std::fill(t.force.begin(), t.force.end(), 0.0);
  for (std::size_t i = 0; i < nf; ++i) {
    const double w = t.pressure_change[i] * thickness;
    if (w == 0) continue;
    const auto c = t.cells[i];
    for (auto e = start[c]; e < start[c + 1]; ++e) {
      const auto j = particle[e];
      f[2 * j] += w * grad[2 * e];
      f[2 * j + 1] += w * grad[2 * e + 1];
    }
  }
  return UndrainedFollow::followed;
}
}  // namespace

UndrainedFollow follow_undrained(const FluidCells& cells, const CellGradients& gradients,
                                 const Cavitation& cavitation, const ParticleCoordinates& p,
                                 double thickness, UndrainedTracking& t, bool with_forces) {
  return with_forces ? follow<true>(cells, gradients, cavitation, p, thickness, t)
                     : follow<false>(cells, gradients, cavitation, p, thickness, t);
}

double closed_cavity_pressure(double squeezed, double air_volume, double water_volume,
                              double compliance, double gas_pressure) {
  // a x^2 + b x - c = 0 for x = P - p_g >= 0; the root in the form that does not cancel.
  const double a = std::max(0.0, water_volume) * compliance;
  const double b = air_volume + a * gas_pressure - squeezed, c = squeezed * gas_pressure;
  if (!(c > 0)) return gas_pressure;
  if (!(a > 0)) return b < 0 ? kInfinityPressure : gas_pressure + c / b;
  const double root = std::sqrt(b * b + 4 * a * c);
  return gas_pressure + (b >= 0 ? 2 * c / (b + root) : (root - b) / (2 * a));
}

// Gershgorin's bound on the undrained stiffness: a followed cell c without vapour is the rank-one
// stiffness (t / (V C)) g g^T over its particles' gradients g; row k of it is at most
// (t / (V C)) |g_k|_1 |g|_1.
double undrained_particle_stiffness(const FluidCells& cells, const CellGradients& gradients,
                                    double max_compliance, std::size_t particles, double thickness) {
  std::vector<double> row(particles, 0.0);
  for (std::size_t c = 0; c + 1 < gradients.start.size(); ++c) {
    if (!follows_undrained(cells, c, max_compliance) || cells.vapour_mass[c] > 0) continue;
    const auto first = gradients.start[c], last = gradients.start[c + 1];
    auto l1 = [&](std::int32_t e) { return std::fabs(gradients.gradient[2 * e]) + std::fabs(gradients.gradient[2 * e + 1]); };
    double sum = 0;
    for (auto e = first; e < last; ++e) sum += l1(e);
    const double s = thickness * sum / (cells.volume[c] * cells.compliance[c]);
    for (auto e = first; e < last; ++e) row[gradients.particle[e]] += s * l1(e);
  }
  return row.empty() ? 0.0 : *std::max_element(row.begin(), row.end());
}

}  // namespace porodem
