// The uniaxial tension test (paper sections 3-4, model-notes 1-2).
//
// Boundary: the bottom row has vy = 0 and is free in x (smooth), the bottom-middle particle
// is also held in x, the top row moves at vy = strain_rate H0 and is free in x, the sides
// are free. Measured each step:
//   sigma_y = -(sum of the vertical forces the top row receives) / (W0 t)   [Pa], tension > 0
//   eps_y   = top displacement / H0 = strain_rate t                        [-]
// The run stops at max_strain, or once past the peak (strain above 1.1 eps_peak, a bond of
// nonzero strength broken) when sigma_y < stop_stress_fraction x f_t, or on cancel.
//
// Wet runs (saturation > 0): the pore fluid (flow/pore_fluid.hpp) is advanced every m DEM
// steps over the steps since its previous advance (fluid_advance_schedule.hpp), with
// m = floor(fluid stable step / dt) >= 1 re-chosen after every advance
// (sub-steps inside the fluid when its stable step is below dt), and its pressure and shear
// forces are added to the contact forces every step, before damping and before sigma_y is
// measured (the top row receives them like any other force).
//
// Peak-related snapshots (tension_states.hpp) are emitted once the run has ended and the
// peak is known; periodic snapshots are emitted as they happen, so snapshots do not arrive
// in time order; each carries its time.
//
// Compression (test = compression, issue 22; docs/MODEL.md 4a): the top row moves toward
// the bottom row (compression_boundary.hpp), rough platens add Coulomb friction on both end
// rows after the fluid forces (platen_friction.hpp), and every stress and strain of the loop
// and the curve is taken positive in compression:
//   sigma_c = +(sum of fy over the top row) / (W0 t),  eps = strain_rate t   (shortening)
// so that the peak, the stop rule and the E fit read the same as in tension; the summary
// names the peak compressive_strength_mpa and adds the compression figures
// (compression_summary).
//
// The pieces, in the order a run uses them: the specimen and its initial state
// (prepare_specimen), the header (make_header), the fluid coupling (FluidCoupling), the
// curve and the bond breaks (CurveRecorder, BreakTally in tension_records.hpp), the step
// loop (run_tension_test) and the summary (summarize).
//
// Checkpoints (run_control.hpp, docs/MODEL.md 5.19): the whole state at the end of a step,
// before its integration, is written every checkpoint_interval_s of wall time and when the
// run is cancelled; a resumed run replays what it had reported, integrates that step, and
// goes on as the uninterrupted run would have.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "build_stamp.hpp"
#include "compression_boundary.hpp"
#include "crack_orientation.hpp"
#include "crack_pattern.hpp"
#include "dem/cohesive_contact.hpp"
#include "dem/dem_model.hpp"
#include "elastic_modulus.hpp"
#include "extensometer.hpp"
#include "fluid_advance_schedule.hpp"
#include "flow/pore_fluid.hpp"
#include "lateral_gauge.hpp"
#include "model_parameters.hpp"
#include "parameters.hpp"
#include "platen_friction.hpp"
#include "run_housekeeping.hpp"
#include "simulation.hpp"
#include "specimen/initial_state.hpp"
#include "specimen/specimen.hpp"
#include "state_archive.hpp"
#include "tension_boundary.hpp"
#include "tension_records.hpp"
#include "tension_states.hpp"

namespace porodem {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

ParticleView particle_view(const ParticleState& p) {
  return {p.size(), p.x.data(), p.y.data(), p.radius.data(), p.vx.data(), p.vy.data()};
}

// The bottom row and the fixed particle (the rows held at vy = 0).
std::vector<std::int32_t> bottom_row(const Specimen& spec) {
  std::vector<std::int32_t> rows;
  for (std::size_t i = 0; i < spec.size(); ++i)
    if (spec.role[i] == static_cast<std::uint8_t>(ParticleRole::bottom) ||
        spec.role[i] == static_cast<std::uint8_t>(ParticleRole::fixed))
      rows.push_back(static_cast<std::int32_t>(i));
  return rows;
}

// Rebuilt before each use: the contact list may have been reallocated.
InteractionView interaction_view(const Interactions& c) {
  return {c.size(), c.a.data(), c.b.data(), c.fn.data(), c.state.data(), c.version};
}

std::string strain_label(double strain) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "strain_%.4fpct", strain * 100.0);
  return buf;
}

// The specimen a run loads: the given one (checked) or a generated one, bonded in its
// initial state (specimen/initial_state.hpp).
struct LoadedSpecimen {
  Specimen specimen;
  SpecimenReport report;
  InitialStateReport initial;
  double porosity = 0;
  double dt = 0;

  template <class Archive>
  void describe(Archive& a) {  // checkpoints: a resumed run skips the bonding
    a("specimen", specimen), a("report", report), a("initial", initial), a("porosity", porosity), a("dt", dt);
  }
};

LoadedSpecimen prepare_specimen(const ModelParameters& m, const Specimen* given,
                                const RunControl& control) {
  LoadedSpecimen out;
  Specimen& spec = out.specimen;
  if (given) {
    spec = *given;
    if (spec.size() == 0) throw ParameterError(ParameterError::Code::invalid_value, "specimen", "the given specimen has no particles");
    if (spec.weak.size() != spec.size() || spec.role.size() != spec.size() ||
        spec.radius.size() != spec.size() || spec.y.size() != spec.size())
      throw ParameterError(ParameterError::Code::invalid_value, "specimen", "the given specimen's arrays differ in length");
    if (!(spec.width > 0) || !(spec.height > 0))
      throw ParameterError(ParameterError::Code::invalid_value, "specimen", "the given specimen needs a positive width and height");
    out.porosity = void_fraction(spec);
  } else {
    spec = generate_specimen(m.specimen, &out.report);
    out.porosity = out.report.void_fraction;
  }
  out.dt = specimen_time_step(spec, m);
  out.initial = bond_specimen(spec, m.initial_state, m.contact, out.dt, m.loading.threads, control);
  return out;
}

RunHeader make_header(const Parameters& params, const Specimen& spec, const Interactions& it,
                      double thickness, double dt, double dt_fluid) {
  RunHeader h;
  h.kind = "tension";
  h.parameters = to_json(params);
  h.code_version = code_version();
  h.x = spec.x;
  h.y = spec.y;
  h.radius = spec.radius;
  h.weak = spec.weak;
  h.role = spec.role;
  const BondTable& bonds = spec.bonds;
  const auto nb = static_cast<std::ptrdiff_t>(bonds.size());
  h.bond_a = bonds.a;
  h.bond_b = bonds.b;
  h.bond_u0 = bonds.u0;
  h.bond_tensile_limit.assign(it.tensile_limit.begin(), it.tensile_limit.begin() + nb);
  h.bond_shear_limit.assign(it.shear_limit.begin(), it.shear_limit.begin() + nb);
  h.width = spec.width;
  h.height = spec.height;
  h.thickness = thickness;
  h.dt = dt;
  h.dt_fluid = dt_fluid;
  return h;
}

// The pore fluid as the DEM loop drives it: advanced every `every` DEM steps over the steps
// since its previous advance (fluid_advance_schedule.hpp), its forces added every step.
class FluidCoupling {
 public:
  FluidCoupling(const FluidParameters& params, const Specimen& spec, double thickness,
                const DemModel& dem, double dt, int threads, double contact_modulus)
      : dt_(dt), flow_solve_steps_(params.flow_solve_steps) {
    if (!params.enabled) return;
    const auto& radius = dem.particles().radius;
    const double r_max = radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
    largest_bond_stiffness_ = normal_stiffness(contact_modulus, r_max, r_max);
    fluid_.emplace(params, spec.width, spec.height, thickness, particle_view(dem.particles()),
                   interaction_view(dem.interactions()));
    fluid_->set_threads(threads);
    fluid_->set_coupling_step(dt);
    schedule_ = FluidAdvanceSchedule(choose_interval());
    dt_fluid_initial_ = dt_fluid_;
    initial_ = fluid_->totals();
  }

  const PoreFluid* fluid() const { return fluid_ ? &*fluid_ : nullptr; }
  double dt_fluid_initial() const { return dt_fluid_initial_; }
  const FluidTotals& initial_totals() const { return initial_; }
  std::int64_t every() const { return schedule_.every(); }
  double time_in_calls() const { return time_in_calls_; }
  std::int64_t flow_solve_steps() const { return flow_solve_steps_; }
  double largest_bond_stiffness() const { return largest_bond_stiffness_; }  // Kn of A3 [N/m]

  template <class Archive>
  void describe(Archive& a) {  // checkpoints
    a("schedule", schedule_), a("dt_fluid", dt_fluid_), a("dt_fluid_initial", dt_fluid_initial_);
    a("time_in_calls", time_in_calls_), a("initial_totals", initial_);
    if (!fluid_) return;
    if constexpr (Archive::reading) fluid_->read_state(a);
    else fluid_->write_state(a);
  }

  // After the contact forces of `step`: advance when due, then add the fluid forces.
  void couple(std::int64_t step, ParticleState& p, const Interactions& it) {
    if (!fluid_) return;
    const auto t0 = Clock::now();
    const ParticleView pv = particle_view(p);
    // Between two advances liquid cells may follow their volume (multi-rate coupling, the
    // time since the advance for the flow between solves), which can bring the next advance
    // forward.
    if (schedule_.due(step) ||
        fluid_->follow_deformation(pv, static_cast<double>(schedule_.steps_to_integrate(step)) * dt_)) {
      fluid_->advance(static_cast<double>(schedule_.steps_to_integrate(step)) * dt_, pv, interaction_view(it));
      schedule_.advanced(step, choose_interval());
    }
    fluid_->add_forces(pv, p.fx, p.fy, p.torque);
    time_in_calls_ += seconds_since(t0);
  }

 private:
  // DEM steps until the next advance, from the interval the fluid now allows.
  std::int64_t choose_interval() {
    const double stable = fluid_->advance_interval();
    // A fluid that nothing moves (no deformation, no flow) allows any interval, even an
    // infinite one: bounded so that the count stays an integer. The interval is often a
    // whole number of DEM steps (flow_solve_steps x dt), which the quotient must not round
    // below.
    constexpr double kMaxEvery = 1e15;
    const std::int64_t every =
        stable > dt_ ? static_cast<std::int64_t>(std::min(std::floor(stable / dt_ * (1 + 1e-12)), kMaxEvery)) : 1;
    dt_fluid_ = stable > dt_ ? static_cast<double>(every) * dt_ : stable;
    return every;
  }

  double dt_;
  std::int64_t flow_solve_steps_ = 1;
  double largest_bond_stiffness_ = 0;
  std::optional<PoreFluid> fluid_;
  FluidAdvanceSchedule schedule_{1};  // m: DEM steps per fluid advance, and when
  double dt_fluid_ = 0, dt_fluid_initial_ = 0;
  double time_in_calls_ = 0;
  FluidTotals initial_;
};

struct Peak {
  double stress = -std::numeric_limits<double>::infinity(), strain = 0, time = 0;
  std::int64_t broken = 0, strong_broken = 0;

  template <class Archive>
  void describe(Archive& a) {  // checkpoints
    a("stress", stress), a("strain", strain), a("time", time), a("broken", broken), a("strong_broken", strong_broken);
  }
};

// The loop's own state between two steps, and the snapshots emitted so far (kept only when
// the run writes checkpoints: a resumed run's result holds them too).
struct LoopState {
  std::int64_t step = 0;  // the last step done
  double next_curve = 0, next_snap = 1;  // multiples of the recording intervals
  std::vector<Snapshot> snapshots;

  template <class Archive>
  void describe(Archive& a) {
    a("step", step), a("next_curve", next_curve), a("next_snap", next_snap), a("snapshots", snapshots);
  }
};

// The compression figures (docs/MODEL.md 4a): the peak as f_c, Poisson's ratio over the E
// band, the volumetric strain and its turning point (zero dilatancy), the barrel shape, the
// crack orientation and, wet, the pore-pressure extremes.
void compression_summary(Summary& s, const DemModel& dem, const CurveRecorder& curve,
                         const BreakTally& breaks, const CrackPattern& crack, const Peak& peak, bool wet) {
  s.test = "compression";
  s.compressive_strength = s.tensile_strength;
  s.tensile_strength = 0;
  const auto& pts = curve.curve();
  const double fc = s.compressive_strength;
  // Poisson's ratio: the slope of the lateral strain over the gauge strain in the E band.
  std::vector<CurvePoint> band;
  for (const auto& c : pts)
    if (c.time <= peak.time && c.stress >= 0.1 * fc && c.stress <= 0.4 * fc) band.push_back(c);
  s.extra["poisson_ratio"] = band.size() >= 3
                                 ? fitted_slope(band, [](const CurvePoint& c) { return c.gauge_strain; },
                                                [](const CurvePoint& c) { return c.lateral_strain; })
                                 : 0.0;
  const CurvePoint* at_peak = nullptr;  // the recorded point of the peak (the largest stress)
  for (const auto& c : pts)
    if (!at_peak || c.stress > at_peak->stress) at_peak = &c;
  // Zero dilatancy: the most compacted state (least area strain) before the end.
  const CurvePoint* compact = nullptr;
  for (const auto& c : pts)
    if (!compact || c.volumetric_strain < compact->volumetric_strain) compact = &c;
  s.extra["lateral_strain_at_peak_percent"] = at_peak ? at_peak->lateral_strain * 100.0 : 0.0;
  s.extra["volumetric_strain_at_peak_percent"] = at_peak ? at_peak->volumetric_strain * 100.0 : 0.0;
  s.extra["gauge_strain_at_peak_percent"] = at_peak ? at_peak->gauge_strain * 100.0 : 0.0;
  s.extra["zero_dilatancy_strain_percent"] = compact ? compact->strain * 100.0 : 0.0;
  s.extra["zero_dilatancy_gauge_strain_percent"] = compact ? compact->gauge_strain * 100.0 : 0.0;
  s.extra["zero_dilatancy_stress_ratio"] = compact && fc > 0 ? compact->stress / fc : 0.0;
  s.extra["zero_dilatancy_reached"] = compact && !pts.empty() && compact != &pts.back();
  const double mid = at_peak ? at_peak->lateral_strain : 0.0, ends = at_peak ? at_peak->lateral_strain_ends : 0.0;
  s.extra["lateral_strain_ends_at_peak_percent"] = ends * 100.0;
  s.extra["barrel_ratio"] = mid > 0 ? 1.0 - ends / mid : 0.0;
  // Crack orientation over every break, with the particles where they are now.
  const ParticleState& p = dem.particles();
  std::vector<std::int32_t> a, b;
  std::vector<double> mx, my;
  for (const BondBreak& e : breaks.breaks()) {
    a.push_back(e.particle_a);
    b.push_back(e.particle_b);
    if (std::binary_search(crack.bonds.begin(), crack.bonds.end(), e.bond)) {
      mx.push_back(e.x);
      my.push_back(e.y);
    }
  }
  const CrackOrientation o = measure_crack_orientation(p.x.data(), p.y.data(), a.data(), b.data(), a.size(),
                                                       mx.data(), my.data(), mx.size());
  s.extra["crack_plane_mean_inclination_deg"] = o.mean_plane_inclination_deg;
  s.extra["macro_crack_inclination_deg"] = o.macro_inclination_deg;
  s.extra["macro_crack_elongation"] = o.macro_elongation;
  s.extra["crack_pattern"] = o.pattern;
  if (wet) {
    double max_p = 0;
    for (const auto& c : pts) max_p = std::max(max_p, c.max_pressure);
    s.extra["max_pore_pressure_max_mpa"] = max_p * 1e-6;
    s.extra["mean_pore_pressure_at_peak_mpa"] = at_peak ? at_peak->mean_pressure * 1e-6 : 0.0;
  }
}

Summary summarize(const LoadedSpecimen& loaded, const DemModel& dem, const FluidCoupling& coupling,
                  const CurveRecorder& curve, const BreakTally& breaks, const Peak& peak,
                  const PeakStates& peaks, std::int64_t steps, double dt, bool given,
                  const std::string& stop_reason, double density_scaling, bool compression) {
  const Specimen& spec = loaded.specimen;
  const std::size_t nb = spec.bonds.size();
  const InitialStateReport& initial = loaded.initial;
  Summary s;
  s.tensile_strength = std::max(0.0, peak.stress);
  s.strain_at_peak = peak.strain;
  // As a lab measures it: the gauge strain, against the mean of the stresses both ends carry
  // (under a stress wave they differ; their mean is what the gauged middle carries).
  s.elastic_modulus = elastic_modulus(
      curve.curve(), peak.stress, peak.time, [](const CurvePoint& c) { return c.gauge_strain; },
      [](const CurvePoint& c) { return 0.5 * (c.stress + c.stress_bottom); });
  s.elastic_modulus_boundary = elastic_modulus(
      curve.curve(), peak.stress, peak.time, [](const CurvePoint& c) { return c.strain; },
      [](const CurvePoint& c) { return c.stress; });
  s.broken_fraction_at_peak = nb ? static_cast<double>(peak.broken) / static_cast<double>(nb) : 0.0;
  s.particles = static_cast<std::int64_t>(spec.size());
  s.bonds = static_cast<std::int64_t>(nb);
  s.steps = steps;
  s.dt = dt;
  s.achieved_porosity = loaded.porosity;
  s.coordination_number =
      spec.size() ? 2.0 * static_cast<double>(nb) / static_cast<double>(spec.size()) : 0.0;
  s.stop_reason = stop_reason;
  const std::size_t strong = breaks.strong_count();
  s.extra["broken_fraction_at_peak_strong"] =
      strong ? static_cast<double>(peak.strong_broken) / static_cast<double>(strong) : 0.0;
  s.extra["weak_bonds"] = static_cast<std::int64_t>(nb - strong);
  s.extra["breaks_tension"] = breaks.tension;
  s.extra["breaks_shear"] = breaks.shear;
  s.extra["breaks_near_mid_height_fraction"] =
      breaks.strong_broken ? static_cast<double>(breaks.strong_mid) / static_cast<double>(breaks.strong_broken) : 0.0;
  s.extra["mid_height_band_mm"] = breaks.band() * 1e3;
  const CrackPattern crack = breaks.crack_pattern(dem.particles(), spec, !compression);
  s.extra["single_macro_crack"] = crack.single_macro_crack;
  s.extra["macro_crack_spans_width"] = crack.spans_width;
  s.extra["macro_crack_joins_notches"] = crack.joins_notches;
  s.extra["spanning_crack_clusters"] = static_cast<std::int64_t>(crack.spanning_clusters);
  s.extra["crack_clusters"] = static_cast<std::int64_t>(crack.clusters);
  s.extra["macro_crack_bonds"] = static_cast<std::int64_t>(crack.bonds.size());
  s.extra["macro_crack_share"] =
      breaks.all() ? static_cast<double>(crack.bonds.size()) / static_cast<double>(breaks.all()) : 0.0;
  s.extra["macro_crack_mean_height_mm"] = crack.mean_height * 1e3;
  s.extra["macro_crack_height_range_mm"] = crack.height_range * 1e3;
  s.extra["macro_crack_tortuosity"] = crack.tortuosity;
  s.macro_crack_bonds = crack.bonds;
  s.extra["radius_scale"] = given ? 1.0 : loaded.report.radius_scale;
  s.extra["contact_list_builds"] = dem.contact_list_builds();
  s.extra["density_scaling"] = density_scaling;
  const NotchCount notch = count_notch_particles(spec);
  s.extra["notch_particles_left"] = static_cast<std::int64_t>(notch.left);
  s.extra["notch_particles_right"] = static_cast<std::int64_t>(notch.right);
  s.extra["damage_onset_strain_percent"] = breaks.onset_strain * 100.0;
  s.extra["initial_relaxation_steps"] = initial.relaxation_steps;
  s.extra["initial_broken_bonds"] = initial.broken_bonds;
  s.extra["initial_broken_strong_bonds"] = initial.broken_strong_bonds;
  s.extra["initial_mean_contact_stress_mpa"] = initial.mean_contact_stress * 1e-6;
  s.extra["initial_mean_compressive_contact_stress_mpa"] = initial.mean_compressive_stress * 1e-6;
  s.extra["initial_bonds_in_tension_fraction"] = initial.tension_fraction;
  s.extra["initial_max_tension_to_strength"] = initial.max_tension_to_strength;
  s.extra["initial_mean_stress_mpa"] = initial.mean_stress * 1e-6;
  if (const PoreFluid* fluid = coupling.fluid()) {
    const FluidStatistics st = fluid->statistics();
    const FluidTotals end = fluid->totals();
    const FluidTotals& start = coupling.initial_totals();
    s.dt_fluid = coupling.dt_fluid_initial();
    s.mean_pressure_max = curve.mean_pressure_max();
    s.mean_pressure_min = curve.mean_pressure_min();
    s.mean_fluid_speed_max = curve.mean_speed_max();
    s.max_fluid_speed_at_peak = peaks.peak_state().fluid_totals.max_fluid_speed;
    const double water0 = start.water_mass;
    s.water_mass_drift_rel = water0 > 0 ? (end.water_mass - water0) / water0 : 0.0;
    s.cavitated_fraction_max = st.max_vapour_fraction;
    s.vapour_mass_max_rel = water0 > 0 ? st.max_vapour_mass / water0 : 0.0;
    s.gas_mass_drift_rel = start.gas_mass > 0 ? (end.gas_mass - start.gas_mass) / start.gas_mass : 0.0;
    s.remeshes = st.remeshes;
    s.time_fluid = st.time_fluid;
    s.time_remesh = st.time_remesh;
    s.extra["fluid_steps"] = st.fluid_steps;
    s.extra["fluid_geometry_evaluations"] = st.geometry_evaluations;
    s.extra["fluid_pore_evaluations"] = st.pore_evaluations;
    s.extra["implicit_iterations"] = st.implicit_iterations;
    s.extra["implicit_direct_solves"] = st.implicit_direct_solves;
    s.extra["min_pore_pressure_mpa"] = st.min_pressure * 1e-6;
    s.extra["remesh_pooled_cavities"] = st.pooled_cavities;
    s.extra["remesh_fallbacks"] = st.remesh_fallbacks;
    s.extra["remesh_max_fallback_distance_mm"] = st.remesh_max_fallback_distance * 1e3;
    s.extra["fluid_advance_every_dem_steps"] = coupling.every();
    s.extra["flow_solve_steps"] = coupling.flow_solve_steps();
    s.extra["fluid_undrained_steps"] = st.undrained_steps;
    s.extra["fluid_early_solves"] = st.early_solves;
    // The one event that brings a solve forward since e1ea173; the key stays for scripts.
    s.extra["fluid_early_solves_linear_range"] = st.early_solves;
    // The undrained stiffness against the stiffest bond the DEM step is chosen for
    // (dem/time_step.hpp): the step's margin with the pore water included.
    s.extra["fluid_undrained_stiffness_ratio"] = st.max_undrained_stiffness / coupling.largest_bond_stiffness();
    s.extra["pores"] = st.pores;
    s.extra["channels"] = st.channels;
  }
  if (compression) compression_summary(s, dem, curve, breaks, crack, peak, coupling.fluid() != nullptr);
  return s;
}

// The checkpoint's header fields: the solver and the inputs it was written for.
void describe_identity(StateWriter& a, const Parameters& params) {
  a("solver", std::string(solver_identity()));
  a("inputs", resumable_inputs(params));
}
void check_identity(StateReader& a, const Parameters& params) {
  std::string solver;
  nlohmann::json inputs;
  a("solver", solver);
  if (solver != solver_identity())
    throw CheckpointError("checkpoint: written by solver " + solver + ", this is " + solver_identity());
  a("inputs", inputs);
  if (const std::string field = differing_input(inputs, params); !field.empty())
    throw CheckpointError("checkpoint: written for other inputs (" + field + " differs)");
}

// The parts of a run's state that its checkpoints save, in the order they are saved.
struct RunParts {
  DemModel& dem;
  FluidCoupling& coupling;
  BreakTally& breaks;
  CurveRecorder& curve;
  PeakStates& peaks;
  Peak& peak;
  LoopState& loop;

  template <class Archive>
  void describe(Archive& a) {
    a("dem", dem), a("coupling", coupling), a("breaks", breaks), a("curve", curve);
    a("peaks", peaks), a("peak", peak), a("loop", loop);
  }
};

// The curve's recorder with its gauges: about one row of particles on each gauge line,
// half the mean diameter either side.
CurveRecorder make_curve_recorder(ResultSink& sink, const DemModel& dem, const PoreFluid* fluid,
                                  const Specimen& spec, double gauge_length, double thickness, double sense) {
  const double height = spec.height;
  return CurveRecorder(sink, dem, fluid,
                       place_extensometer(spec.y.data(), spec.size(), height, gauge_length,
                                          0.5 * specimen_diameters(spec).mean),
                       bottom_row(spec), spec.width * thickness, sense,
                       place_lateral_gauge(spec.x.data(), spec.y.data(), spec.role.data(), spec.size(), height,
                                           gauge_length, false),
                       place_lateral_gauge(spec.x.data(), spec.y.data(), spec.role.data(), spec.size(), height,
                                           gauge_length, true));
}

// The specimen of a fresh run, or the one a checkpoint (`saved`, checked first) holds.
LoadedSpecimen load_specimen(const Parameters& params, const ModelParameters& m, const Specimen* given,
                             const RunControl& control, StateReader* saved) {
  LoadedSpecimen loaded;
  if (!saved) return prepare_specimen(m, given, control);
  check_identity(*saved, params);
  (*saved)("loaded_specimen", loaded);
  return loaded;
}

// The whole state at the end of the step `parts.loop.step`, before its integration.
RunCheckpoint make_checkpoint(const Parameters& params, const LoadedSpecimen& loaded, RunParts& parts,
                              double time, double strain, bool final, double wall_time) {
  const auto t0 = Clock::now();
  StateWriter out;
  describe_identity(out, params);
  out("loaded_specimen", loaded);
  parts.describe(out);
  RunCheckpoint c;
  c.step = parts.loop.step;
  c.time = time;
  c.strain = strain;
  c.wall_time = wall_time;
  c.final = final;
  c.state = out.take();
  c.encode_s = seconds_since(t0);
  return c;
}

// A resumed run: its state read whole (the sink untouched until then), then what the run had
// reported before its checkpoint, so that the result is whole; then the checkpoint's step
// integrated. `rate`: the strain rate [1/s].
void restore_run(StateReader& in, RunParts& parts, const RunCheckpoint& resume, ResultSink& sink,
                 const RunHeader& header, bool checkpoints, double rate, double max_strain) {
  parts.describe(in);
  in.finish();
  const double reached = rate * static_cast<double>(parts.loop.step) * header.dt;
  if (resume.final && reached >= max_strain)
    throw ParameterError(ParameterError::Code::out_of_range, "max_strain_percent",
                         "a finished run continues only to a larger strain than the " +
                             std::to_string(reached * 100.0) + " % it ended at");
  sink.begin(header);
  for (const Snapshot& snap : parts.loop.snapshots) sink.snapshot(snap);
  for (const CurvePoint& c : parts.curve.curve()) sink.curve_point(c);
  for (const BondBreak& e : parts.breaks.breaks()) sink.bond_break(e);
  if (!checkpoints) parts.loop.snapshots.clear();
  parts.dem.advance(header.dt);
}

// The curve point due at this step, after the peak held back for it.
void emit_curve_point(RunParts& parts, double curve_step, double time, double strain, double stress) {
  parts.curve.release_peak_before(time, stress);
  parts.curve.emit(parts.curve.make_point(time, strain, stress, parts.breaks.tension, parts.breaks.shear));
  while (parts.loop.next_curve * curve_step <= strain) parts.loop.next_curve += 1;
}

// A snapshot to the sink, kept in the loop's state when the run writes checkpoints.
void emit_snapshot(ResultSink& sink, LoopState& loop, bool keep, const Snapshot& snap) {
  sink.snapshot(snap);
  if (keep) loop.snapshots.push_back(snap);
}

// The snapshot due at this strain.
void emit_snapshot_due(ResultSink& sink, RunParts& parts, const PoreFluid* fluid, const Specimen& spec,
                       RunState& now, bool keep, double snap_step, double time, double strain, double stress) {
  LoopState& loop = parts.loop;
  capture(now, parts.dem, fluid, spec, time, strain, stress, false);
  now.snapshot.label = strain_label(loop.next_snap * snap_step);
  emit_snapshot(sink, loop, keep, now.snapshot);
  while (loop.next_snap * snap_step <= strain) loop.next_snap += 1;
}

// The stop rule: past the peak (10 % beyond its strain, full-strength bonds broken) and
// below stop_fraction of it.
bool has_softened(const Peak& peak, const BreakTally& breaks, double stop_fraction, double strain, double stress) {
  return stop_fraction > 0 && peak.stress > 0 && breaks.strong_broken > 0 && strain > 1.1 * peak.strain &&
         stress < stop_fraction * peak.stress;
}

// The run is over, the peak known: the last curve point, the states at the peak and the end.
void emit_end(ResultSink& sink, RunParts& parts, const PoreFluid* fluid, const Specimen& spec, RunState& now,
              double time, double strain, double stress) {
  CurveRecorder& curve = parts.curve;
  curve.flush_peak_before(time);
  curve.emit(curve.make_point(time, strain, stress, parts.breaks.tension, parts.breaks.shear));
  capture(now, parts.dem, fluid, spec, time, strain, stress, false);
  parts.peaks.emit(sink, parts.peak.stress, now);
  now.snapshot.label = "final";
  sink.snapshot(now.snapshot);
}

}  // namespace

Summary run_tension_test(const Parameters& params, const Specimen* given, ResultSink& sink,
                         const RunControl& control) {
  const auto wall0 = Clock::now();
  const ModelParameters m = to_model(params);
  const RunCheckpoint* resume = control.resume;
  std::optional<StateReader> saved;
  if (resume) saved.emplace(resume->state);
  LoadedSpecimen loaded = load_specimen(params, m, given, control, saved ? &*saved : nullptr);
  const Specimen& spec = loaded.specimen;
  const double dt = loaded.dt;
  const double width = spec.width, height = spec.height, thickness = m.specimen.thickness;
  const double rate = m.loading.strain_rate;

  DemModel dem(spec, spec.bonds, m.contact, m.loading.threads);
  ParticleState& p = dem.particles();
  const bool compression = m.loading.test == LoadingTest::compression;
  const double sense = compression ? -1.0 : 1.0;  // the top row's direction
  const double platen_friction = m.loading.platen_friction;
  const EndRows ends = compression ? apply_compression_boundary(p, spec, rate * height)
                                  : EndRows{apply_tension_boundary(p, spec, rate * height), {}};
  const std::vector<std::int32_t>& top = ends.top;
  if (top.empty()) throw ParameterError(ParameterError::Code::invalid_value, "specimen", "the specimen has no top-row particle (role 2)");
  const Interactions& it = dem.interactions();

  FluidCoupling coupling(m.fluid, spec, thickness, dem, dt, m.loading.threads, m.contact.modulus);
  const PoreFluid* fluid = coupling.fluid();
  BreakTally breaks(it, height);
  // A resumed run's header is the fresh run's: built before its state is restored. The sink
  // begins once the state has been read whole, so that a refused state leaves it untouched.
  const RunHeader header = make_header(params, spec, it, thickness, dt, coupling.dt_fluid_initial());

  CurveRecorder curve = make_curve_recorder(sink, dem, fluid, spec, m.loading.gauge_length, thickness, sense);
  PeakStates peaks;
  Peak peak;
  LoopState loop;
  RunParts parts{dem, coupling, breaks, curve, peaks, peak, loop};
  const bool checkpoints = static_cast<bool>(control.checkpoint);
  RunState now;
  double wall_before = 0;  // wall seconds of the segments before this one

  std::string stop_reason = "max_strain";
  const double curve_step = m.loading.curve_interval_strain;
  const double snap_step = m.loading.snapshot_interval_strain;
  const double max_strain = m.loading.max_strain;
  const double stop_fraction = m.loading.stop_stress_fraction;

  auto state_of = [&](double time, double strain, bool final) {
    return make_checkpoint(params, loaded, parts, time, strain, final, wall_before + seconds_since(wall0));
  };

  std::int64_t step = 0;
  if (resume) {
    restore_run(*saved, parts, *resume, sink, header, checkpoints, rate, max_strain);
    wall_before = resume->wall_time;
    step = loop.step + 1;
  } else {
    sink.begin(header);
    capture(now, dem, fluid, spec, 0.0, 0.0, 0.0, false);
    now.snapshot.label = "initial";
    emit_snapshot(sink, loop, checkpoints, now.snapshot);
  }
  const std::int64_t first_step = step;
  // The step of the interrupted run's checkpoint this one continues; a finished run's final
  // state (a continuation to a later end) is not a resume.
  const std::int64_t resumed_from = resume && !resume->final ? resume->step : -1;
  RunHousekeeping housekeeping(control, wall0, first_step, resumed_from, rate, dt, max_strain);
  housekeeping.report_resumed(loop.step, curve.curve().empty() ? 0.0 : curve.curve().back().stress);
  double time = 0, strain = 0, stress = 0;
  for (;; ++step) {
    time = static_cast<double>(step) * dt;
    strain = rate * time;
    dem.compute_forces(dt);
    if (step == 0) describe_initial_state(dem, spec, thickness, loaded.initial);
    coupling.couple(step, p, it);
    if (compression) {
      add_platen_friction(p, ends.top, +1, platen_friction, dt);
      add_platen_friction(p, ends.bottom, -1, platen_friction, dt);
    }
    double fy_top = 0;
    for (std::int32_t i : top) fy_top += p.fy[i];
    stress = compression ? fy_top / (width * thickness) : -fy_top / (width * thickness);
    breaks.record(dem, time, strain, sink);

    const bool new_peak = stress > peak.stress;
    if (new_peak) {
      peak = {stress, strain, time, breaks.all(), breaks.strong_broken};
      curve.hold_peak(curve.make_point(time, strain, stress, breaks.tension, breaks.shear));
    }
    peaks.observe(new_peak, peak.stress, dem, fluid, spec, time, strain, stress);

    if (strain >= loop.next_curve * curve_step) emit_curve_point(parts, curve_step, time, strain, stress);
    if (strain >= loop.next_snap * snap_step)
      emit_snapshot_due(sink, parts, fluid, spec, now, checkpoints, snap_step, time, strain, stress);
    loop.step = step;

    if (strain >= max_strain) break;
    if (has_softened(peak, breaks, stop_fraction, strain, stress)) {
      stop_reason = "softened";
      break;
    }

    if ((step & 255) == 0) housekeeping.tend(step, strain, stress, [&] { return state_of(time, strain, false); });
    dem.advance(dt);
  }
  // Kept for a continuation to a larger strain: the state before the end's outputs.
  if (checkpoints && control.keep_final_state) control.checkpoint(state_of(time, strain, true));

  emit_end(sink, parts, fluid, spec, now, time, strain, stress);

  Summary s = summarize(loaded, dem, coupling, curve, breaks, peak, peaks, step, dt, given != nullptr,
                        stop_reason, m.contact.density_scaling, compression);
  s.wall_time = wall_before + seconds_since(wall0);
  s.time_dem = s.wall_time - coupling.time_in_calls();
  sink.finish(s);
  return s;
}

}  // namespace porodem
