#include "flow/undrained_pressure.hpp"

#include <algorithm>
#include <cmath>

namespace porodem {

bool follows_undrained(const FluidCells& cells, std::size_t c) {
  return !cells.held[c] && cells.air_mass[c] + cells.air_mass_carry[c] == 0 && cells.volume[c] > 0 &&
         cells.compliance[c] > 0 && (cells.vapour_mass[c] > 0 || cells.liquid_fraction[c] == 1.0);
}

void start_undrained_tracking(const PoreGeometry& g, const FluidCells& cells,
                              std::span<const std::int32_t> pore_cell,
                              std::span<const double> vapour_volume, const Cavitation& cavitation,
                              const ParticleCoordinates& p, UndrainedTracking& t) {
  t.cells.clear();
  t.vapour_volume.clear();
  t.compliance.clear();
  const std::size_t n = cells.size();
  std::vector<std::int32_t> index(n, -1);  // cell -> followed index
  for (std::size_t c = 0; c < n; ++c) {
    if (!follows_undrained(cells, c)) continue;
    const bool cavity = cells.vapour_mass[c] > 0;
    const double compliance = cavity ? cavitation.liquid_compliance : cells.compliance[c];
    if (!(compliance > 0)) continue;
    index[c] = static_cast<std::int32_t>(t.cells.size());
    t.cells.push_back(static_cast<std::int32_t>(c));
    t.compliance.push_back(compliance);
    t.vapour_volume.push_back(cavity ? vapour_volume[c] : 0.0);
  }
  // The followed cells' pores, grouped by cell (in pore order within a cell).
  const std::size_t nf = t.cells.size();
  std::vector<std::int32_t> pore_start(nf + 1, 0);
  for (auto c : pore_cell)
    if (index[c] >= 0) ++pore_start[index[c] + 1];
  for (std::size_t i = 0; i < nf; ++i) pore_start[i + 1] += pore_start[i];
  std::vector<std::int32_t> pores(pore_start[nf]), fill(pore_start.begin(), pore_start.end() - 1);
  for (std::size_t q = 0; q < pore_cell.size(); ++q)
    if (index[pore_cell[q]] >= 0) pores[fill[index[pore_cell[q]]]++] = static_cast<std::int32_t>(q);
  // Each cell's gradient per particle: its pores' entries summed where they share a particle.
  t.entry_start.assign(1, 0);
  t.entry_particle.clear();
  t.entry_gx.clear();
  t.entry_gy.clear();
  for (std::size_t i = 0; i < nf; ++i) {
    const std::size_t first = t.entry_particle.size();
    for (auto k = pore_start[i]; k < pore_start[i + 1]; ++k) {
      const auto q = pores[k];
      for (int e = 0; e < 6; ++e) {
        const std::int32_t j = g.volume_particle[6 * q + e];
        if (j < 0) continue;
        std::size_t slot = first;
        while (slot < t.entry_particle.size() && t.entry_particle[slot] != j) ++slot;
        if (slot == t.entry_particle.size()) {
          t.entry_particle.push_back(j);
          t.entry_gx.push_back(0.0);
          t.entry_gy.push_back(0.0);
        }
        t.entry_gx[slot] += g.volume_gradient[12 * q + 2 * e];
        t.entry_gy[slot] += g.volume_gradient[12 * q + 2 * e + 1];
      }
    }
    t.entry_start.push_back(static_cast<std::int32_t>(t.entry_particle.size()));
  }
  t.x_solve.assign(p.x.begin(), p.x.end());
  t.y_solve.assign(p.y.begin(), p.y.end());
  t.dx.assign(p.x.size(), 0.0);
  t.dy.assign(p.x.size(), 0.0);
  t.pressure_change.assign(nf, 0.0);
  t.volume_weighted_pressure_change = 0;
  t.fx.assign(p.x.size(), 0.0);
  t.fy.assign(p.x.size(), 0.0);
}

bool follow_undrained(const FluidCells& cells, const Cavitation& cavitation,
                      const ParticleCoordinates& p, double thickness, UndrainedTracking& t) {
  const std::size_t np = t.x_solve.size();
  for (std::size_t j = 0; j < np; ++j) {
    t.dx[j] = p.x[j] - t.x_solve[j];
    t.dy[j] = p.y[j] - t.y_solve[j];
  }
  const std::size_t nf = t.cells.size();
  double weighted = 0;
  for (std::size_t i = 0; i < nf; ++i) {
    double dv = 0;
    for (auto e = t.entry_start[i]; e < t.entry_start[i + 1]; ++e) {
      const auto j = t.entry_particle[e];
      dv += t.entry_gx[e] * t.dx[j] + t.entry_gy[e] * t.dy[j];
    }
    const auto c = t.cells[i];
    const double vs = cells.volume[c];
    if (std::fabs(dv) > kLinearVolumeChange * vs) return false;
    const double stiffness = 1.0 / (vs * t.compliance[i]);  // [Pa/m3]
    double dp = 0;
    if (t.vapour_volume[i] > 0) {
      // A cavity: at p_cav until the compression has taken its vapour volume.
      dp = std::max(0.0, (-t.vapour_volume[i] - dv) * stiffness);
    } else {
      dp = -dv * stiffness;
      if (cavitation.enabled) dp = std::max(dp, cavitation.pressure - cells.pressure[c]);
    }
    t.pressure_change[i] = dp;
    weighted += vs * dp;
  }
  t.volume_weighted_pressure_change = weighted;
  std::fill(t.fx.begin(), t.fx.end(), 0.0);
  std::fill(t.fy.begin(), t.fy.end(), 0.0);
  for (std::size_t i = 0; i < nf; ++i) {
    const double w = t.pressure_change[i] * thickness;
    if (w == 0) continue;
    for (auto e = t.entry_start[i]; e < t.entry_start[i + 1]; ++e) {
      const auto j = t.entry_particle[e];
      t.fx[j] += w * t.entry_gx[e];
      t.fy[j] += w * t.entry_gy[e];
    }
  }
  return true;
}

// Gershgorin's bound on the undrained stiffness: a followed cell c is the rank-one stiffness
// (t / (V C)) g g^T over its particles' gradients g (summed over its pores); row k of it is
// at most (t / (V C)) |g_k|_1 |g|_1, and |g|_1 at most the sum over the pores' gradients.
double undrained_particle_stiffness(const PoreGeometry& g, const FluidCells& cells,
                                    std::span<const std::int32_t> pore_cell, std::size_t particles,
                                    double thickness) {
  const std::size_t n = cells.size();
  auto followed = [&](std::int32_t c) { return follows_undrained(cells, c) && cells.vapour_mass[c] == 0; };
  auto l1 = [&](std::size_t q, int k) {
    return std::fabs(g.volume_gradient[12 * q + 2 * k]) + std::fabs(g.volume_gradient[12 * q + 2 * k + 1]);
  };
  std::vector<double> cell_sum(n, 0.0);
  for (std::size_t q = 0; q < pore_cell.size(); ++q) {
    if (!followed(pore_cell[q])) continue;
    for (int k = 0; k < 6; ++k)
      if (g.volume_particle[6 * q + k] >= 0) cell_sum[pore_cell[q]] += l1(q, k);
  }
  std::vector<double> row(particles, 0.0);
  for (std::size_t q = 0; q < pore_cell.size(); ++q) {
    const auto c = pore_cell[q];
    if (!followed(c)) continue;
    const double s = thickness * cell_sum[c] / (cells.volume[c] * cells.compliance[c]);
    for (int k = 0; k < 6; ++k) {
      const std::int32_t j = g.volume_particle[6 * q + k];
      if (j >= 0) row[j] += s * l1(q, k);
    }
  }
  return row.empty() ? 0.0 : *std::max_element(row.begin(), row.end());
}

}  // namespace porodem
