// PoreFluid: the time integration of the pore fluid, its advance interval and the forces
// it puts on the particles (pore_fluid_state.hpp has the map; docs/MODEL.md 5.10-5.12b).

#include "flow/pore_fluid_state.hpp"

namespace porodem {

void PoreFluid::State::compute_forces(const ParticleCoordinates& pc) {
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

void PoreFluid::State::track_extremes() {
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

double PoreFluid::State::vapour_volume(std::size_t c) const {
  const double mv = cells.vapour_mass[c];
  if (!(mv > 0)) return 0.0;
  const double gas_volume = (1.0 - cells.liquid_fraction[c]) * cells.volume[c];
  const double ma = cells.air_mass[c];
  if (!(ma > 0)) return gas_volume;
  const auto& cav = eos.cavitation;
  const double vv = mv / cav.vapour_density, va = ma / cav.air_density;
  return gas_volume * vv / (vv + va);
}

double PoreFluid::State::implicit_floor() const {
  return multi_rate() && undrained.active() ? coupling_step * static_cast<double>(params.flow_solve_steps)
                                            : coupling_step;
}

double PoreFluid::State::advance_interval(double stable) const {
  const double wanted = implicit() ? std::max(stable, implicit_floor()) : stable;
  return std::min(wanted, deformation_limit);
}

double PoreFluid::State::current_stability_limit() const {
  FluidChannels ch = channels;
  channel_flows(mu, cells, ch);
  MassBalanceScratch scratch_copy;
  return advance_interval(params.time_step_safety * stability_limit(cells, ch, scratch_copy));
}

void PoreFluid::State::update_deformation_limit(double dt, const ParticleView& pv) {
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

void PoreFluid::State::throw_stalled(double dt, double limit, std::int64_t sub_steps) const {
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

const CellGradients& PoreFluid::State::current_cell_gradients() {
  if (cell_gradients.evaluation != stats.geometry_evaluations || cell_gradients.start.size() != cells.size() + 1) {
    gather_cell_gradients(geom, pore_cell, cells.size(), cell_gradients);
    cell_gradients.evaluation = stats.geometry_evaluations;
  }
  return cell_gradients;
}

void PoreFluid::State::start_tracking(const ParticleCoordinates& pc) {
  std::vector<double> vapour(cells.size());
  for (std::size_t c = 0; c < cells.size(); ++c) vapour[c] = vapour_volume(c);
  current_cell_gradients();
  start_undrained_tracking(cells, vapour, eos.cavitation, stiff_cell_compliance(), pc, undrained);
  tracked.assign(cells.size(), 0);
  for (auto c : undrained.cells) tracked[c] = 1;
}

bool PoreFluid::State::follow_deformation(const ParticleView& pv, double since_solve) {
  if (!multi_rate() || !undrained.active()) return false;
  const auto t0 = Clock::now();
  // The volumes follow the particles to first order, as between exact evaluations.
  const bool with_flow = params.between_solves == BetweenSolves::linear_flow;
  const auto followed =
      follow_undrained(cells, cell_gradients, eos.cavitation, coordinates(pv), thickness, undrained, !with_flow);
  if (with_flow && followed == UndrainedFollow::followed)
    follow_with_flow(since_solve, cells, channels, cell_gradients, thickness, flow_between, undrained);
  stats.time_fluid += seconds_since(t0);
  if (followed == UndrainedFollow::followed) {
    ++stats.undrained_steps;
    return false;
  }
  ++stats.early_solves;  // the linear range left (undrained_pressure.hpp: the one event)
  return true;
}

double PoreFluid::State::stiff_cell_compliance() const {
  return kStiffCellRatio / eos.liquid.bulk_modulus(eos.liquid.density(params.initial_pressure));
}

void PoreFluid::State::note_undrained_stiffness() {
  stats.max_undrained_stiffness = std::max(
      stats.max_undrained_stiffness, undrained_particle_stiffness(cells, current_cell_gradients(), stiff_cell_compliance(), particles, thickness));
}

void PoreFluid::State::set_volumes(double w) {
  for (std::size_t c = 0; c < cells.size(); ++c)
    cells.volume[c] = volume_start[c] + (volume_end[c] - volume_start[c]) * w;
}

void PoreFluid::State::update_states_and_holds() {
  update_states(eos, cells, threads);
  double l = 0, g = 0;
  hold_pressures(eos, cells, l, g);
  stats.held_liquid_added += l;
  stats.held_gas_added += g;
}

double PoreFluid::State::advance_explicit(double dt, double& stable) {
  double t = 0;
  double last_h = 0;
  std::int64_t sub_steps = 0;
  while (t < dt) {
    channel_flows(mu, cells, channels, threads);
    const double limit = params.time_step_safety * stability_limit(cells, channels, scratch);
    stable = limit;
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

bool PoreFluid::State::implicit_needed(double dt) {
  if (!implicit()) return false;
  channel_conductances(mu, cells, channels, threads);
  explicit_limit = stability_limit(cells, channels, scratch);
  const double stable = params.time_step_safety * explicit_limit;
  return dt > stable && (coupling_step == 0 || stable < coupling_step);
}

double PoreFluid::State::advance_implicit(double dt) {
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
    channel_flows(mu, cells, channels, threads, Conductances::current);
    update_masses(h, cells, channels, scratch, threads);
    update_states_and_holds();
    ++stats.fluid_steps;
  }
  return h;
}

void PoreFluid::State::advance(double dt, const ParticleView& particles_view, const InteractionView& iv) {
  const auto pc = coordinates(particles_view);
  if (needs_remesh(pc, x_ref, y_ref, params.remesh_distance)) {
    remesh(pc, iv);
  } else {
    const std::size_t evaluated = refresh_pore_geometry(net, pc, geom, params.geometry_update_distance, threads);
    if (evaluated > 0) {
      ++stats.geometry_evaluations;
      stats.pore_evaluations += static_cast<std::int64_t>(evaluated);
    }
    update_apertures(pc, iv);
  }
  const auto t0 = Clock::now();
  volume_start.assign(cells.volume.begin(), cells.volume.end());
  cell_volumes(volume_end);
  const bool implicit_steps = implicit_needed(dt);
  double stable = 0;
  stats.last_sub_step = implicit_steps ? advance_implicit(dt) : advance_explicit(dt, stable);
  for (std::size_t c = 0; c < cells.size(); ++c)
    if (!std::isfinite(cells.pressure[c]))
      throw std::runtime_error(
          "PoreFluid: a pore's fluid was compressed past the equation of state's limit "
          "(its volume shrank faster than the fluid could flow out); advance the fluid more "
          "often or reduce remesh_distance");
  if (multi_rate()) start_tracking(pc);
  update_deformation_limit(dt, particles_view);
  // The explicit sub-steps left their last stable step; after implicit steps it is the
  // limit with the conductances of their last flows, unless the deformation limit is below
  // the implicit floor: the interval is then that limit whatever the stable step (skipped).
  if (implicit_steps)
    stable = deformation_limit <= implicit_floor() ? 0.0 : params.time_step_safety * stability_limit(cells, channels, scratch);
  stats.advance_interval = advance_interval(stable);
  track_extremes();
  compute_forces(pc);
  totals_stale = true;
  stats.time_fluid += seconds_since(t0);
}
}  // namespace porodem
