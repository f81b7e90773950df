// PoreFluid: the network and its geometry (pore_fluid_state.hpp has the map).
//
// Fluid cells. A face whose three disks overlap heavily has almost no void; as an explicit
// cell its limit V / (K sum C) would force a step orders of magnitude below that of a
// typical pore (with water, K = 7 GPa in Peng-Robinson). Such pores are merged, at every
// (re)triangulation, with their best-connected neighbour (largest h^3 / L) until each cell
// holds at least min_cell_volume_fraction x the mean pore void. A cell is one well-mixed
// volume: its pores share pressure, liquid fraction and densities, and the channels inside
// it carry no resistance. Volumes stay exact (the cell's volume is the sum of its pores'),
// so merging changes no pressure; it removes resistance only across the channels inside
// cells.
//
// Geometry between exact evaluations. The exact void areas and the pressure-force arcs cost
// far more than a fluid sub-step, and in a quasi-static run neighbours move relative to each
// other by ~1e-12 m per DEM step. A pore's volume is therefore evaluated exactly (with its
// gradient) only when its own particles' relative positions have changed by more than
// geometry_update_distance since its own last exact evaluation (and every pore at every
// remesh); rigid motion changes nothing. In between the volumes follow the particles to first order,
// V = V_exact + grad V . dx (B19 with the geometric dV/dt); the pressure forces are the
// virtual work of these volumes, (P - P0) t grad V (fluid_forces.hpp). The T2T gaps and S2S
// normal forces are updated at every advance.

#include "flow/pore_fluid_state.hpp"

namespace porodem {

void PoreFluid::State::exact_geometry(const ParticleCoordinates& pc) {
  compute_pore_geometry(net, pc, geom, threads);
  ++stats.geometry_evaluations;
  stats.pore_evaluations += static_cast<std::int64_t>(net.pores());
}

void PoreFluid::State::triangulate(const ParticleCoordinates& pc, const PoreNetwork* previous) {
  net = build_pore_network(pc.x, pc.y, pc.radius, previous);
  exact_geometry(pc);
  x_ref.assign(pc.x.begin(), pc.x.end());
  y_ref.assign(pc.y.begin(), pc.y.end());
  interaction_version = std::numeric_limits<std::uint64_t>::max();
  classify_boundary(pc);
  stats.pores = static_cast<std::int64_t>(net.pores());
  stats.trimmed_faces = static_cast<std::int64_t>(net.trimmed_faces);
  stats.hidden_particles = static_cast<std::int64_t>(net.hidden_particles);
}

void PoreFluid::State::classify_boundary(const ParticleCoordinates& pc) {
  pore_sides.assign(net.pores(), 0);
  for (auto e : net.outer_edge) {
    const auto a = net.edge_a[e], b = net.edge_b[e];
    const double dx = pc.x[b] - pc.x[a], dy = pc.y[b] - pc.y[a];
    const std::int32_t left_pore = net.face_pore[net.edge_left[e]];
    const bool left = left_pore >= 0;
    const std::int32_t pore = left ? left_pore : net.face_pore[net.edge_right[e]];
    // Outward normal: to the right of a -> b when the pore is on its left.
    const double nx = left ? dy : -dy, ny = left ? -dx : dx;
    int side = 0;
    if (std::fabs(nx) >= std::fabs(ny)) side = nx < 0 ? 0 : 1;
    else side = ny < 0 ? 2 : 3;
    pore_sides[pore] |= static_cast<std::uint8_t>(1u << side);
  }
}

void PoreFluid::State::update_interactions(const InteractionView& iv) {
  if (iv.version == interaction_version && iv.n == interaction_count &&
      interaction.size() == net.channel_edge.size())
    return;
  std::unordered_map<std::uint64_t, std::int32_t> index;
  index.reserve(2 * iv.n + 1);
  for (std::size_t k = 0; k < iv.n; ++k) index.emplace(pair_key(iv.a[k], iv.b[k]), static_cast<std::int32_t>(k));
  interaction.assign(net.channel_edge.size(), -1);
  for (std::size_t k = 0; k < net.channel_edge.size(); ++k) {
    const auto e = net.channel_edge[k];
    auto it = index.find(pair_key(net.edge_a[e], net.edge_b[e]));
    if (it != index.end()) interaction[k] = it->second;
  }
  interaction_version = iv.version;
  interaction_count = iv.n;
}

void PoreFluid::State::update_apertures(const ParticleCoordinates& pc, const InteractionView& iv) {
  update_interactions(iv);
  const std::size_t nc = net.channel_edge.size();
  aperture.resize(nc);
  channel_type.resize(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    const auto e = net.channel_edge[k];
    const auto a = net.edge_a[e], b = net.edge_b[e];
    const std::int32_t q = interaction[k];
    const int state = q >= 0 ? static_cast<int>(iv.state[q]) : -1;
    const double fn = q >= 0 ? iv.normal_force[q] : 0.0;
    const auto r = channel_aperture(law, state, fn, pc.radius[a], pc.radius[b],
                                    geom.centre_distance[k], geom.sin_omega[k]);
    aperture[k] = r.aperture;
    channel_type[k] = static_cast<std::uint8_t>(r.type);
  }
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const auto k = channel_net[c];
    channels.aperture[c] = aperture[k];
    channels.length[c] = geom.length[k];
  }
}

void PoreFluid::State::build_cells(const std::vector<double>& pore_liquid, const std::vector<double>& pore_gas) {
  const std::size_t np = net.pores();
  const std::size_t nc = net.channel_edge.size();
  double mean = 0;
  for (double v : geom.volume) mean += v;
  mean = np ? mean / static_cast<double>(np) : 0.0;
  const double threshold = std::max(params.min_cell_volume_fraction * mean, 1e-12 * mean);
  // Pore -> network channels.
  std::vector<std::array<std::int32_t, 3>> pc(np, {-1, -1, -1});
  for (std::size_t k = 0; k < nc; ++k) {
    const auto e = net.channel_edge[k];
    for (auto f : {net.edge_left[e], net.edge_right[e]}) {
      auto& slot = pc[net.face_pore[f]];
      for (auto& s : slot)
        if (s < 0) { s = static_cast<std::int32_t>(k); break; }
    }
  }
  UnionFind uf(np);
  std::vector<double> vol(geom.volume);
  std::vector<std::int32_t> order(np);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return geom.volume[a] < geom.volume[b]; });
  for (int pass = 0; pass < 8; ++pass) {
    bool changed = false;
    for (auto p : order) {
      const auto root = uf.find(p);
      if (vol[root] >= threshold) continue;
      double best = -1;
      std::int32_t other = -1;
      for (auto k : pc[p]) {
        if (k < 0) continue;
        const auto e = net.channel_edge[k];
        const auto i = net.face_pore[net.edge_left[e]], j = net.face_pore[net.edge_right[e]];
        const auto q = i == p ? j : i;
        if (uf.find(q) == root) continue;
        const double h = aperture.empty() ? 1.0 : aperture[k];
        const double g = h * h * h / std::max(geom.length[k], 1e-30);
        if (g > best) { best = g; other = q; }
      }
      if (other < 0) continue;
      const auto r2 = uf.find(other);
      uf.unite(root, r2);
      vol[r2] += vol[root];
      changed = true;
    }
    if (!changed) break;
  }
  // Number the cells.
  std::vector<std::int32_t> cell_of_root(np, -1);
  pore_cell.assign(np, -1);
  std::int32_t ncells = 0;
  for (std::size_t p = 0; p < np; ++p) {
    const auto r = uf.find(static_cast<std::int32_t>(p));
    if (cell_of_root[r] < 0) cell_of_root[r] = ncells++;
    pore_cell[p] = cell_of_root[r];
  }
  const double p0 = params.initial_pressure;
  FluidCells fresh;
  fresh.resize(ncells);
  for (std::size_t p = 0; p < np; ++p) {
    const auto c = pore_cell[p];
    fresh.volume[c] += geom.volume[p];
    fresh.water_mass[c] += pore_liquid[p];
    fresh.air_mass[c] += pore_gas[p];
  }
  for (std::int32_t c = 0; c < ncells; ++c) {
    fresh.liquid_fraction[c] = params.saturation;
    fresh.pressure[c] = p0;
    fresh.liquid_density[c] = eos.liquid.density(p0);
    fresh.gas_density[c] = eos.gas.density(p0);
  }
  cells = std::move(fresh);
  volume_end = cells.volume;
  update_states(eos, cells);
  apply_holds_to_cells();

  fluid_channel.assign(nc, -1);
  channel_net.clear();
  for (std::size_t k = 0; k < nc; ++k) {
    const auto e = net.channel_edge[k];
    const auto a = pore_cell[net.face_pore[net.edge_left[e]]];
    const auto b = pore_cell[net.face_pore[net.edge_right[e]]];
    if (a == b) continue;
    fluid_channel[k] = static_cast<std::int32_t>(channel_net.size());
    channel_net.push_back(static_cast<std::int32_t>(k));
  }
  channels = FluidChannels{};
  channels.resize(channel_net.size());
  for (std::size_t c = 0; c < channel_net.size(); ++c) {
    const auto k = channel_net[c];
    const auto e = net.channel_edge[k];
    channels.cell_a[c] = pore_cell[net.face_pore[net.edge_left[e]]];
    channels.cell_b[c] = pore_cell[net.face_pore[net.edge_right[e]]];
    channels.aperture[c] = aperture.empty() ? 0.0 : aperture[k];
    channels.length[c] = geom.length[k];
  }
  channels.index_cells(cells.size());
  stats.cells = ncells;
  stats.channels = static_cast<std::int64_t>(channel_net.size());
}

void PoreFluid::State::apply_holds_to_cells() {
  std::fill(cells.held.begin(), cells.held.end(), 0);
  for (std::size_t p = 0; p < net.pores(); ++p) {
    for (int s = 0; s < 4; ++s) {
      if (!(pore_sides[p] & (1u << s)) || std::isnan(side_pressure[s])) continue;
      const auto c = pore_cell[p];
      cells.held[c] = 1;
      cells.held_pressure[c] = side_pressure[s];
      // The reservoir outside a drained side is the specimen's initial fluid (alpha_q at
      // P0), whatever has flowed into the held cell since.
      cells.held_liquid_fraction[c] = params.saturation;
    }
  }
  double l = 0, g = 0;
  hold_pressures(eos, cells, l, g);
  stats.held_liquid_added += l;
  stats.held_gas_added += g;
}

void PoreFluid::State::pore_masses(std::vector<double>& liquid, std::vector<double>& gas) const {
  const std::size_t np = net.pores();
  liquid.assign(np, 0.0);
  gas.assign(np, 0.0);
  std::vector<std::vector<std::int32_t>> members(cells.size());
  for (std::size_t p = 0; p < np; ++p) members[pore_cell[p]].push_back(static_cast<std::int32_t>(p));
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const auto& m = members[c];
    if (m.empty()) continue;
    double vsum = 0;
    for (auto p : m) vsum += geom.volume[p];
    const double ml = cells.water_mass[c] + cells.water_mass_carry[c];
    const double mg = cells.air_mass[c] + cells.air_mass_carry[c];
    double gl = 0, gg = 0;
    for (std::size_t k = 0; k + 1 < m.size(); ++k) {
      const double w = vsum > 0 ? geom.volume[m[k]] / vsum : 1.0 / static_cast<double>(m.size());
      liquid[m[k]] = ml * w;
      gas[m[k]] = mg * w;
      gl += liquid[m[k]];
      gg += gas[m[k]];
    }
    liquid[m.back()] = ml - gl;
    gas[m.back()] = mg - gg;
  }
}

void PoreFluid::State::remesh(const ParticleCoordinates& pc, const InteractionView& iv) {
  const auto t0 = Clock::now();
  std::vector<double> old_liquid, old_gas;
  pore_masses(old_liquid, old_gas);
  const std::vector<double> old_volume(geom.volume);
  PoreNetwork old_net = std::move(net);
  triangulate(pc, &old_net);
  std::vector<double> new_liquid, new_gas;
  const auto report = transfer_pore_masses(old_net, old_liquid, old_gas, old_volume, net, pc,
                                           geom.volume, new_liquid, new_gas,
                                           eos.liquid.density(kKeptPoreMaxPressure));
  stats.remeshed_pores += static_cast<std::int64_t>(report.vanished);
  stats.pooled_cavities += static_cast<std::int64_t>(report.refilled);
  stats.remesh_fallbacks += static_cast<std::int64_t>(report.fallbacks);
  stats.remesh_max_fallback_distance = std::max(stats.remesh_max_fallback_distance, report.max_fallback_distance);
  channels = FluidChannels{};
  channel_net.clear();
  update_apertures(pc, iv);
  build_cells(new_liquid, new_gas);
  update_apertures(pc, iv);
  note_undrained_stiffness();
  ++stats.remeshes;
  stats.time_remesh += seconds_since(t0);
}

void PoreFluid::State::cell_volumes(std::vector<double>& v) const {
  v.assign(cells.size(), 0.0);
  for (std::size_t p = 0; p < net.pores(); ++p) v[pore_cell[p]] += geom.volume[p];
}
}  // namespace porodem
