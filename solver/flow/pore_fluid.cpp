// PoreFluid: the two-phase pore fluid on the virtual pore network, tying together the
// network (virtual_pore_network), its geometry (pore_geometry), apertures
// (channel_aperture), the mass balance (pore_mass_balance), forces (fluid_forces) and
// remeshing (remesh). See docs/MODEL.md, "Pore fluid (Appendix B)".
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
// other by ~1e-12 m per DEM step. The volumes are therefore evaluated exactly (with their
// gradients) only when two neighbours' relative position has changed by more than
// geometry_update_distance since the last exact evaluation (and at every remesh); rigid
// motion changes nothing. In between the volumes follow the particles to first order,
// V = V_exact + grad V . dx (B19 with the geometric dV/dt); the pressure forces are the
// virtual work of these volumes, (P - P0) t grad V (fluid_forces.hpp). The T2T gaps and S2S normal forces are updated at every advance.
#include "flow/pore_fluid.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <stdexcept>
#include <unordered_map>

#include "flow/channel_aperture.hpp"
#include "flow/fluid_forces.hpp"
#include "flow/implicit_pressure.hpp"
#include "flow/pore_geometry.hpp"
#include "flow/pore_mass_balance.hpp"
#include "flow/remesh.hpp"
#include "flow/two_layer_channel.hpp"
#include "flow/undrained_pressure.hpp"
#include "flow/union_find.hpp"
#include "flow/virtual_pore_network.hpp"
#include "state_archive.hpp"

namespace porodem {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

ParticleCoordinates coordinates(const ParticleView& p) {
  return {std::span<const double>(p.x, p.n), std::span<const double>(p.y, p.n),
          std::span<const double>(p.radius, p.n)};
}


constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

struct PoreFluid::State {
  FluidParameters params;
  PhaseEos eos;
  Viscosities mu;
  ApertureLaw law;
  double width = 0, height = 0, thickness = 0;
  std::size_t particles = 0;

  PoreNetwork net;
  PoreGeometry geom;
  std::vector<double> x_ref, y_ref;  // positions at the last triangulation

  // Per network channel (net.channel_edge order).
  std::vector<double> aperture;
  std::vector<std::uint8_t> channel_type;
  std::vector<std::int32_t> interaction;  // index into the InteractionView, -1 none
  std::vector<std::int32_t> fluid_channel;  // -1: inside one cell
  std::uint64_t interaction_version = std::numeric_limits<std::uint64_t>::max();
  std::size_t interaction_count = std::numeric_limits<std::size_t>::max();

  // Cells.
  std::vector<std::int32_t> pore_cell;
  FluidCells cells;
  FluidChannels channels;
  std::vector<std::int32_t> channel_net;  // fluid channel -> network channel
  std::vector<double> volume_start, volume_end;  // cell volumes at the ends of an advance
  MassBalanceScratch scratch;
  ImplicitPressureStep implicit_step;
  std::vector<double> implicit_pressure;
  int threads = 1;

  // Boundary: per pore a bit mask of the sides its outer edges face; held pressure per side.
  std::vector<std::uint8_t> pore_sides;
  std::array<double, 4> side_pressure{kNaN, kNaN, kNaN, kNaN};

  // Fluid forces at the last advance.
  std::vector<double> force_x, force_y, force_t;
  std::vector<double> pore_gauge, shear;

  FluidStatistics stats;
  // The totals change only where the cells do (an advance, a hold): computed at the first
  // read after that and kept, since the DEM loop reads them at every new peak.
  mutable FluidTotals totals;
  mutable double totals_volume = 0;  // the cells' volume in `totals` [m3]
  mutable bool totals_stale = true;
  FluidTotals compute_totals() const;

  State(const FluidParameters& p, double w, double h, double t)
      : params(p), eos(PhaseModel{p.temperature, p.liquid_eos, p.cavitation, p.cavitation_pressure}), mu{p.liquid_viscosity, p.gas_viscosity},
        law(ApertureLaw::from(p)), width(w), height(h), thickness(t) {
    stats.min_pressure = kInfinity;  // lowered by track_extremes()
    if (p.boundary == FluidBoundary::drained)
      side_pressure = {p.initial_pressure, p.initial_pressure, p.initial_pressure, p.initial_pressure};
  }

  // Exact geometry: volumes with their gradients (which also give the pressure forces),
  // channel geometry.
  void exact_geometry(const ParticleCoordinates& pc) {
    compute_pore_geometry(net, pc, geom, threads);
    ++stats.geometry_evaluations;
  }

  void triangulate(const ParticleCoordinates& pc, const PoreNetwork* previous = nullptr) {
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

  void classify_boundary(const ParticleCoordinates& pc) {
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

  void update_interactions(const InteractionView& iv) {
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

  void update_apertures(const ParticleCoordinates& pc, const InteractionView& iv) {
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

  // Groups pores into cells and sets up the fluid channels. Cell masses come from
  // `pore_liquid` / `pore_gas`.
  void build_cells(const std::vector<double>& pore_liquid, const std::vector<double>& pore_gas) {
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

  void apply_holds_to_cells() {
    std::fill(cells.held.begin(), cells.held.end(), 0);
    for (std::size_t p = 0; p < net.pores(); ++p) {
      for (int s = 0; s < 4; ++s) {
        if (!(pore_sides[p] & (1u << s)) || std::isnan(side_pressure[s])) continue;
        const auto c = pore_cell[p];
        cells.held[c] = 1;
        cells.held_pressure[c] = side_pressure[s];
      }
    }
    double l = 0, g = 0;
    hold_pressures(eos, cells, l, g);
    stats.held_liquid_added += l;
    stats.held_gas_added += g;
  }

  // Cell masses shared among the cell's pores in proportion to volume (a cell is uniform).
  void pore_masses(std::vector<double>& liquid, std::vector<double>& gas) const {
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

  void remesh(const ParticleCoordinates& pc, const InteractionView& iv) {
    const auto t0 = Clock::now();
    std::vector<double> old_liquid, old_gas;
    pore_masses(old_liquid, old_gas);
    const std::vector<double> old_volume(geom.volume);
    PoreNetwork old_net = std::move(net);
    triangulate(pc, &old_net);
    std::vector<double> new_liquid, new_gas;
    const auto report = transfer_pore_masses(old_net, old_liquid, old_gas, old_volume, net, pc,
                                             geom.volume, new_liquid, new_gas);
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

  void compute_forces(const ParticleCoordinates& pc) {
    force_x.assign(particles, 0.0);
    force_y.assign(particles, 0.0);
    force_t.assign(particles, 0.0);
    const double p0 = params.initial_pressure;
    pore_gauge.resize(net.pores());
    for (std::size_t p = 0; p < net.pores(); ++p) pore_gauge[p] = cells.pressure[pore_cell[p]] - p0;
    ForceAccumulator out{force_x, force_y, force_t};
    add_virtual_work_pressure_forces(geom, pore_gauge, thickness, out);
    shear.assign(net.channel_edge.size(), 0.0);
    for (std::size_t k = 0; k < shear.size(); ++k) {
      if (fluid_channel[k] < 0) continue;
      const auto e = net.channel_edge[k];
      const double pi = cells.pressure[pore_cell[net.face_pore[net.edge_left[e]]]];
      const double pj = cells.pressure[pore_cell[net.face_pore[net.edge_right[e]]]];
      shear[k] = wall_shear_stress(aperture[k], pi - pj, geom.length[k]);
    }
    add_shear_forces(net, pc, geom, shear, thickness, out);
  }

  void track_extremes() {
    double p_min = std::numeric_limits<double>::infinity(), vapour = 0, vapour_volume_sum = 0, v_sum = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      p_min = std::min(p_min, cells.pressure[c]);
      vapour += cells.vapour_mass[c];
      if (cells.vapour_mass[c] > 0) vapour_volume_sum += vapour_volume(c);
      v_sum += cells.volume[c];
    }
    stats.min_pressure = std::min(stats.min_pressure, p_min);
    stats.max_vapour_mass = std::max(stats.max_vapour_mass, vapour);
    if (v_sum > 0) stats.max_vapour_fraction = std::max(stats.max_vapour_fraction, vapour_volume_sum / v_sum);
  }

  // Volume of the cell's vapour [m3]: the gas volume's vapour share, by volume at the
  // cavity's pressure (vapour and air at one pressure fill volumes in proportion to m / rho).
  double vapour_volume(std::size_t c) const {
    const double mv = cells.vapour_mass[c];
    if (!(mv > 0)) return 0.0;
    const double gas_volume = (1.0 - cells.liquid_fraction[c]) * cells.volume[c];
    const double ma = cells.air_mass[c];
    if (!(ma > 0)) return gas_volume;
    const auto& cav = eos.cavitation;
    const double vv = mv / cav.vapour_density, va = ma / cav.air_density;
    return gas_volume * vv / (vv + va);
  }

  void cell_volumes(std::vector<double>& v) const {
    v.assign(cells.size(), 0.0);
    for (std::size_t p = 0; p < net.pores(); ++p) v[pore_cell[p]] += geom.volume[p];
  }

  bool implicit() const { return params.scheme == FluidScheme::implicit_euler; }

  // The interval between two advances the caller may take [s]. Explicit: the stable step
  // and the deformation limit. Implicit: the same interval wherever that is at least the
  // coupling step (the fluid is then advanced as often as in the reference and each advance
  // is computed as there, see implicit_needed), and never below the coupling step otherwise: a
  // saturated fluid is advanced once per DEM step instead of in sub-steps of 2e-8 s. The
  // deformation limit still bounds both.
  // `stable`: the stable explicit step (time_step_safety x the limit).
  // Multi-rate coupling: while liquid cells follow their volume between solves, the floor is
  // flow_solve_steps coupling steps.
  double advance_interval(double stable) const {
    const double floor = multi_rate() && undrained.active()
                             ? coupling_step * static_cast<double>(params.flow_solve_steps)
                             : coupling_step;
    const double wanted = implicit() ? std::max(stable, floor) : stable;
    return std::min(wanted, deformation_limit);
  }
  bool multi_rate() const { return implicit() && params.flow_solve_steps > 1; }
  UndrainedTracking undrained;
  double coupling_step = 0;

  double current_stability_limit() const {
    FluidChannels ch = channels;
    channel_flows(mu, cells, ch);
    MassBalanceScratch scratch_copy;
    return advance_interval(params.time_step_safety * stability_limit(cells, ch, scratch_copy));
  }

  // The flow limit bounds what the channels do within a step, not what the particles do to
  // a cell between two advances: a gas-free cell among partly saturated ones (whose gas
  // allows advances hundreds of DEM steps apart) would be squeezed by its particles past
  // the liquid's dense limit before the next advance (seed 28, saturation 0.99, reached
  // 67 GPa). So the advance interval is also bounded by the time in which each cell's own
  // deformation, at the rate of the last advance, changes its pressure by
  // kDeformationPressureChange x P0: min over free cells of f P0 V C / |dV/dt|.
  static constexpr double kDeformationPressureChange = 0.1;
  double deformation_limit = std::numeric_limits<double>::infinity();
  // The rate is the larger of the last advance's mean and the current one from the
  // particles' velocities (sum of dV/dx . v over the pore's disks): a cell whose particles
  // have just started to move fast must not wait for the next advance to show it.
  std::vector<double> volume_rate;
  std::vector<std::uint8_t> tracked;  // per cell: followed undrained (multi-rate coupling)
  void update_deformation_limit(double dt, const ParticleView& pv) {
    deformation_limit = std::numeric_limits<double>::infinity();
    const double dp = kDeformationPressureChange * params.initial_pressure;
    volume_rate.assign(cells.size(), 0.0);
    for (std::size_t p = 0; p < net.pores(); ++p) {
      double r = 0;
      for (int k = 0; k < 6; ++k) {
        const auto j = geom.volume_particle[6 * p + k];
        if (j < 0) continue;
        r += geom.volume_gradient[12 * p + 2 * k] * pv.vx[j] + geom.volume_gradient[12 * p + 2 * k + 1] * pv.vy[j];
      }
      volume_rate[pore_cell[p]] += r;
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const double rate = std::max(std::fabs(volume_end[c] - volume_start[c]) / dt, std::fabs(volume_rate[c]));
      if (cells.held[c] || !(rate > 0) || !(cells.compliance[c] < kInfinity)) continue;
      // Followed cells bring the next solve forward themselves (undrained_pressure.hpp).
      if (!tracked.empty() && tracked[c]) continue;
      deformation_limit = std::min(deformation_limit, dp * cells.volume[c] * cells.compliance[c] / rate);
    }
  }

  // The explicit step has collapsed: name the cell that sets it, so the reason is visible.
  [[noreturn]] void throw_stalled(double dt, double limit, std::int64_t sub_steps) const {
    std::size_t c = cells.size();
    MassBalanceScratch scratch_copy;
    stability_limit(cells, channels, scratch_copy, &c);
    std::ostringstream m;
    m << "PoreFluid: the fluid cannot advance: ";
    if (sub_steps > params.max_sub_steps)
      m << "more than " << params.max_sub_steps << " sub-steps (max_fluid_sub_steps) for one advance of " << dt
        << " s";
    else
      m << "the stable fluid step is not positive";
    m << " (stable step " << limit << " s";
    if (c < cells.size())
      m << "; set by a cell of volume " << cells.volume[c] << " m3 at " << cells.pressure[c]
        << " Pa, liquid fraction " << cells.liquid_fraction[c] << ", bulk modulus "
        << (cells.compliance[c] > 0 ? 1.0 / cells.compliance[c] : kInfinity) << " Pa";
    m << ")";
    throw std::runtime_error(m.str());
  }

  // Each cell's gradients, gathered again after every exact evaluation (which a remesh has).
  CellGradients cell_gradients;
  const CellGradients& current_cell_gradients() {
    if (cell_gradients.evaluation != stats.geometry_evaluations || cell_gradients.start.size() != cells.size() + 1) {
      gather_cell_gradients(geom, pore_cell, cells.size(), cell_gradients);
      cell_gradients.evaluation = stats.geometry_evaluations;
    }
    return cell_gradients;
  }

  void start_tracking(const ParticleCoordinates& pc) {
    std::vector<double> vapour(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) vapour[c] = vapour_volume(c);
    current_cell_gradients();
    start_undrained_tracking(cells, vapour, eos.cavitation, stiff_cell_compliance(), pc, undrained);
    tracked.assign(cells.size(), 0);
    for (auto c : undrained.cells) tracked[c] = 1;
  }

  bool follow_deformation(const ParticleView& pv) {
    if (!multi_rate() || !undrained.active()) return false;
    const auto t0 = Clock::now();
    // The volumes follow the particles to first order, as between exact evaluations.
    const bool linear = follow_undrained(cells, cell_gradients, eos.cavitation, coordinates(pv), thickness, undrained);
    stats.time_fluid += seconds_since(t0);
    if (linear) ++stats.undrained_steps;
    else ++stats.early_solves;
    return !linear;
  }

  // Cells at least 1 / kStiffCellRatio as stiff as the liquid at P0 follow undrained.
  static constexpr double kStiffCellRatio = 100;
  double stiff_cell_compliance() const {
    return kStiffCellRatio / eos.liquid.bulk_modulus(eos.liquid.density(params.initial_pressure));
  }

  void note_undrained_stiffness() {
    stats.max_undrained_stiffness = std::max(
        stats.max_undrained_stiffness, undrained_particle_stiffness(cells, current_cell_gradients(), stiff_cell_compliance(), particles, thickness));
  }

  void set_volumes(double w) {
    for (std::size_t c = 0; c < cells.size(); ++c)
      cells.volume[c] = volume_start[c] + (volume_end[c] - volume_start[c]) * w;
  }

  void update_states_and_holds() {
    update_states(eos, cells, threads);
    double l = 0, g = 0;
    hold_pressures(eos, cells, l, g);
    stats.held_liquid_added += l;
    stats.held_gas_added += g;
  }

  // Explicit sub-steps below the stability limit (pore_mass_balance.hpp); returns the last.
  double advance_explicit(double dt) {
    double t = 0;
    double last_h = 0;
    std::int64_t sub_steps = 0;
    while (t < dt) {
      channel_flows(mu, cells, channels, threads);
      const double limit = params.time_step_safety * stability_limit(cells, channels, scratch);
      stats.stable_time_step = limit;
      double h = std::min(dt - t, limit);
      if (dt - t - h < 1e-6 * h) h = dt - t;
      if (!(h > 0) || ++sub_steps > params.max_sub_steps) throw_stalled(dt, limit, sub_steps);
      update_masses(h, cells, channels, scratch, threads);
      t += h;
      set_volumes(std::min(t / dt, 1.0));
      update_states_and_holds();
      ++stats.fluid_steps;
      last_h = h;
    }
    return last_h;
  }

  // The implicit scheme steps only where the explicit one would need sub-steps shorter than
  // the coupling step: an advance within the explicit stable step, or one that the explicit
  // scheme splits into sub-steps still longer than a DEM step, is computed explicitly in both
  // schemes (so a partly saturated run, whose gas allows advances hundreds of DEM steps
  // apart, is the reference's bit for bit). Without a coupling step (0): wherever the
  // explicit scheme would sub-step.
  double explicit_limit = 0;
  bool implicit_needed(double dt) {
    if (!implicit()) return false;
    channel_conductances(mu, cells, channels, threads);
    explicit_limit = stability_limit(cells, channels, scratch);
    const double stable = params.time_step_safety * explicit_limit;
    return dt > stable && (coupling_step == 0 || stable < coupling_step);
  }

  // Linearly implicit steps (implicit_pressure.hpp), as few as the accuracy bound
  // implicit_step_ratio x the explicit limit allows (usually one); returns their length.
  // Uses the explicit limit of implicit_needed().
  double advance_implicit(double dt) {
    // An accuracy bound, not a stability one.
    const double limit = params.implicit_step_ratio * explicit_limit;
    const double wanted = limit > 0 ? std::ceil(dt / limit) : kInfinity;
    if (!(wanted <= static_cast<double>(params.max_sub_steps)))
      throw_stalled(dt, limit, params.max_sub_steps + 1);
    const auto steps = std::max<std::int64_t>(1, static_cast<std::int64_t>(wanted));
    const double h = dt / static_cast<double>(steps);
    for (std::int64_t k = 1; k <= steps; ++k) {
      // P*: this step's compression with no flow yet; then the flow of the solved pressures.
      set_volumes(static_cast<double>(k) / static_cast<double>(steps));
      update_states_and_holds();
      channel_conductances(mu, cells, channels, threads);
      implicit_step.solve(h, cells, channels, implicit_pressure);
      cells.pressure.swap(implicit_pressure);
      channel_flows(mu, cells, channels, threads);
      update_masses(h, cells, channels, scratch, threads);
      update_states_and_holds();
      ++stats.fluid_steps;
    }
    return h;
  }

  void advance(double dt, const ParticleView& particles_view, const InteractionView& iv) {
    const auto pc = coordinates(particles_view);
    if (needs_remesh(pc, x_ref, y_ref, params.remesh_distance)) {
      remesh(pc, iv);
    } else {
      if (deformation_since_exact(net, geom, pc) > params.geometry_update_distance) exact_geometry(pc);
      else extrapolate_pore_geometry(net, pc, geom, threads);
      update_apertures(pc, iv);
    }
    const auto t0 = Clock::now();
    volume_start.assign(cells.volume.begin(), cells.volume.end());
    cell_volumes(volume_end);
    const bool implicit_steps = implicit_needed(dt);
    stats.last_sub_step = implicit_steps ? advance_implicit(dt) : advance_explicit(dt);
    for (std::size_t c = 0; c < cells.size(); ++c)
      if (!std::isfinite(cells.pressure[c]))
        throw std::runtime_error(
            "PoreFluid: a pore's fluid was compressed past the equation of state's limit "
            "(its volume shrank faster than the fluid could flow out); advance the fluid more "
            "often or reduce remesh_distance");
    if (multi_rate()) start_tracking(pc);
    update_deformation_limit(dt, particles_view);
    // The explicit sub-steps set stable_time_step (their last limit); after implicit steps
    // it is the limit with the conductances of their last flows.
    if (implicit_steps)
      stats.stable_time_step = params.time_step_safety * stability_limit(cells, channels, scratch);
    stats.stable_time_step = advance_interval(stats.stable_time_step);
    track_extremes();
    compute_forces(pc);
    totals_stale = true;
    stats.time_fluid += seconds_since(t0);
  }

  // Checkpoints: every member above that an advance reads and the parameters do not give;
  // the totals are a cache, computed again at their first read.
  template <class Archive>
  void describe(Archive& a) {
    a("network", net), a("geometry", geom), a("x_ref", x_ref), a("y_ref", y_ref);
    a("aperture", aperture), a("channel_type", channel_type), a("interaction", interaction);
    a("fluid_channel", fluid_channel), a("interaction_version", interaction_version);
    a("interaction_count", interaction_count), a("pore_cell", pore_cell);
    a("cells", cells), a("channels", channels), a("channel_net", channel_net);
    a("volume_start", volume_start), a("volume_end", volume_end), a("scratch", scratch);
    a("implicit_step", implicit_step), a("implicit_pressure", implicit_pressure);
    a("pore_sides", pore_sides), a("side_pressure", side_pressure);
    a("force_x", force_x), a("force_y", force_y), a("force_t", force_t);
    a("pore_gauge", pore_gauge), a("shear", shear), a("statistics", stats);
    a("deformation_limit", deformation_limit), a("volume_rate", volume_rate), a("tracked", tracked);
    a("undrained", undrained), a("coupling_step", coupling_step), a("cell_gradients", cell_gradients);
    a("explicit_limit", explicit_limit);
    if constexpr (Archive::reading) totals_stale = true;
  }
};

PoreFluid::PoreFluid(const FluidParameters& params, double box_width, double box_height,
                     double thickness, const ParticleView& particles,
                     const InteractionView& interactions)
    : state_(std::make_unique<State>(params, box_width, box_height, thickness)) {
  auto& s = *state_;
  if (!(params.saturation >= 0 && params.saturation <= 1))
    throw std::invalid_argument("PoreFluid: saturation must be in [0, 1]");
  s.particles = particles.n;
  const auto pc = coordinates(particles);
  const auto t0 = Clock::now();
  s.triangulate(pc);
  s.update_apertures(pc, interactions);
  // Initial fill: alpha_q uniform at P0, densities from the EOS (model-notes 3).
  const double p0 = params.initial_pressure;
  const double rq = s.eos.liquid.density(p0), rp = s.eos.gas.density(p0);
  std::vector<double> liquid(s.net.pores()), gas(s.net.pores());
  for (std::size_t p = 0; p < s.net.pores(); ++p) {
    liquid[p] = params.saturation * rq * s.geom.volume[p];
    gas[p] = (1.0 - params.saturation) * rp * s.geom.volume[p];
  }
  s.build_cells(liquid, gas);
  s.update_apertures(pc, interactions);
  channel_flows(s.mu, s.cells, s.channels);
  // The first advance is one DEM step (explicit limit), whatever the scheme: the deformation
  // limit that bounds the implicit advance needs one advance's volume rates.
  s.stats.stable_time_step = params.time_step_safety * stability_limit(s.cells, s.channels, s.scratch);
  s.track_extremes();
  s.compute_forces(pc);
  s.note_undrained_stiffness();
  if (s.multi_rate()) s.start_tracking(pc);
  s.stats.time_remesh += seconds_since(t0);
}

PoreFluid::~PoreFluid() = default;
PoreFluid::PoreFluid(PoreFluid&&) noexcept = default;
PoreFluid& PoreFluid::operator=(PoreFluid&&) noexcept = default;

void PoreFluid::set_threads(int threads) { state_->threads = std::max(1, threads); }

void PoreFluid::set_coupling_step(double dt) { state_->coupling_step = std::max(0.0, dt); }

double PoreFluid::stable_time_step() const { return state_->current_stability_limit(); }

double PoreFluid::advance_interval() const { return state_->stats.stable_time_step; }

void PoreFluid::advance(double dt, const ParticleView& particles, const InteractionView& interactions) {
  if (!(dt > 0)) return;
  state_->advance(dt, particles, interactions);
}

bool PoreFluid::follow_deformation(const ParticleView& particles) {
  return state_->follow_deformation(particles);
}

void PoreFluid::add_forces(const ParticleView& particles, std::span<double> fx, std::span<double> fy,
                           std::span<double> torque) const {
  const auto& s = *state_;
  const std::size_t n = particles.n;
  // Every array is one entry per particle: a mismatch is a programming error, never a
  // state to run on (it would silently drop the fluid force on some particles).
  if (s.force_x.size() != n || fx.size() != n || fy.size() != n || torque.size() != n)
    throw std::logic_error("PoreFluid::add_forces: " + std::to_string(n) + " particles but " +
                           std::to_string(s.force_x.size()) + " fluid forces and force arrays of " +
                           std::to_string(fx.size()) + ", " + std::to_string(fy.size()) + ", " +
                           std::to_string(torque.size()));
  for (std::size_t i = 0; i < n; ++i) {
    fx[i] += s.force_x[i];
    fy[i] += s.force_y[i];
    torque[i] += s.force_t[i];
  }
  if (s.multi_rate() && s.undrained.force.size() == 2 * n)
    for (std::size_t i = 0; i < n; ++i) {
      fx[i] += s.undrained.force[2 * i];
      fy[i] += s.undrained.force[2 * i + 1];
    }
}

void PoreFluid::write_state(StateWriter& out) const {
  // describe() serves both directions; writing only reads the state.
  const_cast<State&>(*state_).describe(out);
}

void PoreFluid::read_state(StateReader& in) {
  state_->describe(in);
  if (state_->force_x.size() != state_->particles)
    throw CheckpointError("checkpoint: the fluid state is of another specimen (" +
                          std::to_string(state_->force_x.size()) + " particles, not " +
                          std::to_string(state_->particles) + ")");
}

FluidTotals PoreFluid::totals() const {
  const auto& s = *state_;
  if (s.totals_stale) {
    s.totals = s.compute_totals();
    s.totals_stale = false;
  }
  FluidTotals t = s.totals;
  // Between flow solves the followed cells' pressures have moved on (undrained_pressure.hpp).
  if (s.multi_rate() && s.undrained.active() && s.totals_volume > 0)
    t.mean_pressure += s.undrained.volume_weighted_pressure_change / s.totals_volume;
  return t;
}

FluidTotals PoreFluid::State::compute_totals() const {
  const auto& s = *this;
  FluidTotals t;
  double vsum = 0, water_carry = 0, air_carry = 0, vapour_volume = 0;
  for (std::size_t c = 0; c < s.cells.size(); ++c) {
    const double v = s.cells.volume[c];
    t.water_mass += s.cells.water_mass[c];
    t.gas_mass += s.cells.air_mass[c];
    t.vapour_mass += s.cells.vapour_mass[c];
    water_carry += s.cells.water_mass_carry[c];
    air_carry += s.cells.air_mass_carry[c];
    if (!(v > 0)) continue;
    t.max_pressure = vsum > 0 ? std::max(t.max_pressure, s.cells.pressure[c]) : s.cells.pressure[c];
    vsum += v;
    t.mean_pressure += v * s.cells.pressure[c];
    t.mean_liquid_fraction += v * s.cells.liquid_fraction[c];
    vapour_volume += s.vapour_volume(c);
  }
  t.water_mass += water_carry;
  t.gas_mass += air_carry;
  t.liquid_mass = t.water_mass - t.vapour_mass;
  s.totals_volume = vsum;
  t.pore_volume = vsum;
  if (vsum > 0) {
    t.mean_pressure /= vsum;
    t.mean_liquid_fraction /= vsum;
    t.vapour_fraction = vapour_volume / vsum;
  }
  double speed_sum = 0;
  for (std::size_t c = 0; c < s.channels.size(); ++c) {
    const double h = s.channels.aperture[c];
    const double u = h > 0 ? std::fabs(s.channels.liquid_flow[c] + s.channels.gas_flow[c]) / h : 0.0;
    speed_sum += u;
    t.max_fluid_speed = std::max(t.max_fluid_speed, u);
  }
  if (s.channels.size() > 0) t.mean_fluid_speed = speed_sum / static_cast<double>(s.channels.size());
  return t;
}

FluidSnapshot PoreFluid::snapshot() const {
  const auto& s = *state_;
  FluidSnapshot out;
  const std::size_t np = s.net.pores();
  out.pore_a.resize(np);
  out.pore_b.resize(np);
  out.pore_c.resize(np);
  out.pore_x = s.geom.centroid_x;
  out.pore_y = s.geom.centroid_y;
  out.pressure.resize(np);
  out.liquid_fraction.resize(np);
  out.vapour_fraction.resize(np);
  out.velocity_x.assign(np, 0.0);
  out.velocity_y.assign(np, 0.0);
  out.volume = s.geom.volume;
  std::vector<int> count(np, 0);
  for (std::size_t p = 0; p < np; ++p) {
    const auto f = s.net.pore_face[p];
    out.pore_a[p] = s.net.face_a[f];
    out.pore_b[p] = s.net.face_b[f];
    out.pore_c[p] = s.net.face_c[f];
    const auto c = s.pore_cell[p];
    out.pressure[p] = s.cells.pressure[c];
    out.liquid_fraction[p] = s.cells.liquid_fraction[c];
    out.vapour_fraction[p] = s.cells.volume[c] > 0 ? s.vapour_volume(c) / s.cells.volume[c] : 0.0;
  }
  const std::size_t nc = s.net.channel_edge.size();
  out.channel_pore_a.resize(nc);
  out.channel_pore_b.resize(nc);
  out.channel_aperture = s.aperture;
  out.channel_type = s.channel_type;
  for (std::size_t k = 0; k < nc; ++k) {
    const auto e = s.net.channel_edge[k];
    const auto i = s.net.face_pore[s.net.edge_left[e]], j = s.net.face_pore[s.net.edge_right[e]];
    out.channel_pore_a[k] = i;
    out.channel_pore_b[k] = j;
    // Pore velocity: mean over its channels of the channel's mean velocity vector.
    const auto c = s.fluid_channel[k];
    if (c < 0) continue;
    const double h = s.channels.aperture[c];
    const double u = h > 0 ? (s.channels.liquid_flow[c] + s.channels.gas_flow[c]) / h : 0.0;
    const double dx = s.geom.centroid_x[j] - s.geom.centroid_x[i], dy = s.geom.centroid_y[j] - s.geom.centroid_y[i];
    const double l = std::hypot(dx, dy);
    if (l == 0) continue;
    for (auto p : {i, j}) {
      out.velocity_x[p] += u * dx / l;
      out.velocity_y[p] += u * dy / l;
      ++count[p];
    }
  }
  for (std::size_t p = 0; p < np; ++p)
    if (count[p]) {
      out.velocity_x[p] /= count[p];
      out.velocity_y[p] /= count[p];
    }
  return out;
}

FluidStatistics PoreFluid::statistics() const {
  const auto& s = *state_;
  FluidStatistics st = s.stats;
  st.implicit_iterations = s.implicit_step.iterations();
  st.implicit_direct_solves = s.implicit_step.direct_solves();
  st.min_phase_mass = std::numeric_limits<double>::infinity();
  st.min_liquid_fraction = std::numeric_limits<double>::infinity();
  st.max_liquid_fraction = -std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < s.cells.size(); ++c) {
    st.min_phase_mass = std::min({st.min_phase_mass, s.cells.water_mass[c] + s.cells.water_mass_carry[c],
                                  s.cells.air_mass[c] + s.cells.air_mass_carry[c]});
    st.min_liquid_fraction = std::min(st.min_liquid_fraction, s.cells.liquid_fraction[c]);
    st.max_liquid_fraction = std::max(st.max_liquid_fraction, s.cells.liquid_fraction[c]);
  }
  return st;
}

void PoreFluid::hold_side(BoundarySide side, double pressure) {
  auto& s = *state_;
  s.side_pressure[static_cast<int>(side)] = pressure;
  s.apply_holds_to_cells();
  s.totals_stale = true;
}

SideFlow PoreFluid::side_flow(BoundarySide side) const {
  const auto& s = *state_;
  SideFlow f;
  const auto bit = static_cast<std::uint8_t>(1u << static_cast<int>(side));
  std::vector<std::uint8_t> on_side(s.cells.size(), 0);
  for (std::size_t p = 0; p < s.net.pores(); ++p)
    if (s.pore_sides[p] & bit) {
      on_side[s.pore_cell[p]] = 1;
      ++f.pores;
    }
  for (std::size_t c = 0; c < s.channels.size(); ++c) {
    const auto a = s.channels.cell_a[c], b = s.channels.cell_b[c];
    const bool ia = on_side[a] && s.cells.held[a], ib = on_side[b] && s.cells.held[b];
    if (ia == ib) continue;
    const double sign = ia ? 1.0 : -1.0;  // from the side into the rest
    f.liquid_mass += sign * s.channels.water_mass_flow[c];
    f.gas_mass += sign * s.channels.air_mass_flow[c];
    f.liquid_volume += sign * s.channels.liquid_flow[c];
    f.gas_volume += sign * s.channels.gas_flow[c];
  }
  return f;
}

}  // namespace porodem
