// PoreFluid: the two-phase pore fluid on the virtual pore network, tying together the
// network (virtual_pore_network), its geometry (pore_geometry), apertures
// (channel_aperture), the mass balance (pore_mass_balance), forces (fluid_forces) and
// remeshing (remesh). See docs/MODEL.md, "Pore fluid (Appendix B)".
//
// This file: the public methods; pore_fluid_state.hpp maps the rest.

#include "flow/pore_fluid_state.hpp"

namespace porodem {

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
  s.stats.advance_interval = params.time_step_safety * stability_limit(s.cells, s.channels, s.scratch);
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

double PoreFluid::advance_interval() const { return state_->stats.advance_interval; }

void PoreFluid::advance(double dt, const ParticleView& particles, const InteractionView& interactions) {
  if (!(dt > 0)) return;
  state_->advance(dt, particles, interactions);
}

bool PoreFluid::follow_deformation(const ParticleView& particles, double since_advance) {
  return state_->follow_deformation(particles, since_advance);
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
