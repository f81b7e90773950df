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
// steps by m dt, with m = floor(fluid stable step / dt) >= 1 re-chosen after every advance
// (sub-steps inside the fluid when its stable step is below dt), and its pressure and shear
// forces are added to the contact forces every step, before damping and before sigma_y is
// measured (the top row receives them like any other force).
//
// Peak-related snapshots are kept as rolling copies while the run goes (the state within
// 0.5 % of the running maximum stress, a ladder of earlier states for "pre_peak", the first
// state below 70 % of the maximum after it for "post_peak") and emitted once the run has
// ended and the peak is known. Periodic snapshots are emitted as they happen, so snapshots
// do not arrive in time order; each carries its time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <optional>

#include "dem/dem_model.hpp"
#include "dem/time_step.hpp"
#include "flow/pore_fluid.hpp"
#include "model_parameters.hpp"
#include "simulation.hpp"
#include "specimen/initial_state.hpp"
#include "specimen/specimen.hpp"
#include "tension_boundary.hpp"

namespace porodem {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Post-peak stress level that marks the "post_peak" snapshot, as a fraction of f_t.
constexpr double kPostPeakFraction = 0.7;
// Stress level of the "pre_peak" snapshot, as a fraction of f_t.
constexpr double kPrePeakFraction = 0.8;
// Rolling peak copy refreshed whenever the stress exceeds it by this factor (<= 1 % error).
constexpr double kPeakCopyStep = 1.005;
// Ladder of pre-peak copies: one per 4 % of stress rise, the last 8 kept.
constexpr double kLadderStep = 1.04;
constexpr std::size_t kLadderSize = 8;
// Band around mid-height for the "one macro-crack" check, as a fraction of H0.
constexpr double kMidBand = 0.1;

struct StateCopy {
  bool valid = false;
  double time = 0, strain = 0, stress = 0;
  std::vector<double> x, y, rotation, vx, vy;
  std::vector<std::uint8_t> bond_intact;
  // Force network (peak copy only).
  std::vector<std::int32_t> a, b;
  std::vector<double> fn, fs;
  std::vector<std::uint8_t> bonded;
  FluidSnapshot fluid;
  FluidTotals fluid_totals;
};

static_assert(kContact == static_cast<std::uint8_t>(InteractionState::contact) &&
              kBonded == static_cast<std::uint8_t>(InteractionState::bonded) &&
              kBroken == static_cast<std::uint8_t>(InteractionState::broken));

ParticleView particle_view(const ParticleState& p) {
  return {p.size(), p.x.data(), p.y.data(), p.radius.data(), p.vx.data(), p.vy.data()};
}

// Rebuilt before each use: the contact list may have been reallocated.
InteractionView interaction_view(const Interactions& c) {
  return {c.size(), c.a.data(), c.b.data(), c.fn.data(), c.state.data(), c.version};
}

// The fluid's state goes with every state copy.
void capture_fluid(StateCopy& c, const PoreFluid* fluid) {
  if (!fluid) return;
  c.fluid = fluid->snapshot();
  c.fluid_totals = fluid->totals();
}

void capture(StateCopy& c, const DemModel& dem, double time, double strain, double stress,
             bool with_network) {
  const ParticleState& p = dem.particles();
  const Interactions& it = dem.interactions();

  c.valid = true;
  c.time = time;
  c.strain = strain;
  c.stress = stress;
  c.x = p.x;
  c.y = p.y;
  c.rotation = p.rotation;
  c.vx = p.vx;
  c.vy = p.vy;
  c.bond_intact.resize(it.bonds);
  for (std::size_t k = 0; k < it.bonds; ++k) c.bond_intact[k] = it.state[k] == kBonded ? 1 : 0;
  if (!with_network) return;
  c.a.clear();
  c.b.clear();
  c.fn.clear();
  c.fs.clear();
  c.bonded.clear();
  for (std::size_t k = 0; k < it.size(); ++k) {
    const bool intact = it.state[k] == kBonded;
    if (!intact && it.fn[k] == 0.0) continue;
    c.a.push_back(it.a[k]);
    c.b.push_back(it.b[k]);
    c.fn.push_back(it.fn[k]);
    c.fs.push_back(it.fs[k]);
    c.bonded.push_back(intact ? 1 : 0);
  }
}

Snapshot to_snapshot(const StateCopy& c, const std::string& label, const Specimen& s) {
  Snapshot out;
  out.label = label;
  out.time = c.time;
  out.strain = c.strain;
  out.stress = c.stress;
  out.x = c.x;
  out.y = c.y;
  out.ux.resize(c.x.size());
  out.uy.resize(c.x.size());
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    out.ux[i] = c.x[i] - s.x[i];
    out.uy[i] = c.y[i] - s.y[i];
  }
  out.rotation = c.rotation;
  out.vx = c.vx;
  out.vy = c.vy;
  out.bond_intact = c.bond_intact;
  out.fluid = c.fluid;
  return out;
}

std::string strain_label(double strain) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "strain_%.4fpct", strain * 100.0);
  return buf;
}

// Least-squares slope of stress over strain [Pa].
double fitted_slope(const std::vector<CurvePoint>& pts) {
  const double n = static_cast<double>(pts.size());
  if (pts.size() < 2) return 0.0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& p : pts) {
    sx += p.strain;
    sy += p.stress;
    sxx += p.strain * p.strain;
    sxy += p.strain * p.stress;
  }
  const double den = n * sxx - sx * sx;
  return den > 0 ? (n * sxy - sx * sy) / den : 0.0;
}

// E from the initial linear part: the rising branch between 10 % and 40 % of f_t.
double elastic_modulus(const std::vector<CurvePoint>& curve, double peak, double peak_time) {
  std::vector<CurvePoint> part;
  for (const auto& p : curve)
    if (p.time <= peak_time && p.stress >= 0.1 * peak && p.stress <= 0.4 * peak) part.push_back(p);
  if (part.size() >= 3) return fitted_slope(part);
  // Too few recorded points in that band: secant from the origin to 40 % of the peak.
  for (const auto& p : curve)
    if (p.time <= peak_time && p.stress >= 0.4 * peak && p.strain > 0) return p.stress / p.strain;
  return 0.0;
}

}  // namespace

Summary run_tension_test(const Parameters& params, const Specimen* given, ResultSink& sink,
                         const RunControl& control) {
  const auto wall0 = Clock::now();
  const ModelParameters m = to_model(params);
  Specimen spec;
  SpecimenReport report;
  if (given) {
    spec = *given;
    if (spec.size() == 0) throw ParameterError("specimen", "the given specimen has no particles");
    if (spec.weak.size() != spec.size() || spec.role.size() != spec.size() ||
        spec.radius.size() != spec.size() || spec.y.size() != spec.size())
      throw ParameterError("specimen", "the given specimen's arrays differ in length");
    if (!(spec.width > 0) || !(spec.height > 0))
      throw ParameterError("specimen", "the given specimen needs a positive width and height");
  } else {
    spec = generate_specimen(m.specimen, &report);
  }
  const double porosity = given ? void_fraction(spec) : report.void_fraction;
  const double width = spec.width, height = spec.height, thickness = m.specimen.thickness;
  const double rate = m.loading.strain_rate;
  const double v_top = rate * height;
  const double dt = dem_time_step(make_particle_state(spec, m.contact.density), m.contact.modulus,
                                  m.loading.time_step_safety, m.loading.dt_cap);
  InitialStateReport initial =
      bond_specimen(spec, m.initial_state, m.contact, dt, m.loading.threads, control);
  const BondTable& bonds = spec.bonds;

  DemModel dem(spec, bonds, m.contact, m.loading.threads);
  ParticleState& p = dem.particles();
  const std::vector<std::int32_t> top = apply_tension_boundary(p, spec, v_top);
  if (top.empty()) throw ParameterError("specimen", "the specimen has no top-row particle (role 2)");
  const Interactions& it = dem.interactions();

  std::optional<PoreFluid> fluid;
  std::int64_t fluid_every = 1;  // m: DEM steps per fluid advance
  double dt_fluid = 0;
  auto choose_fluid_interval = [&] {
    const double stable = fluid->statistics().stable_time_step;
    fluid_every = stable > dt ? static_cast<std::int64_t>(std::floor(stable / dt)) : 1;
    dt_fluid = stable > dt ? static_cast<double>(fluid_every) * dt : stable;
  };
  if (m.fluid.enabled) {
    fluid.emplace(m.fluid, width, height, thickness, particle_view(p), interaction_view(it));
    fluid->set_threads(m.loading.threads);
    choose_fluid_interval();
  }
  const PoreFluid* fluid_ptr = fluid ? &*fluid : nullptr;

  // Bonds with nonzero strength (not in a notch): their breakage means real damage.
  std::vector<std::uint8_t> strong(bonds.size());
  std::size_t strong_count = 0;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    strong[k] = (it.tensile_limit[k] > 0 || it.shear_limit[k] > 0) && it.state[k] == kBonded;
    strong_count += strong[k];
  }

  RunHeader header;
  header.kind = "tension";
  header.parameters = to_json(params);
  header.code_version = code_version();
  header.x = spec.x;
  header.y = spec.y;
  header.radius = spec.radius;
  header.weak = spec.weak;
  header.role = spec.role;
  header.bond_a = bonds.a;
  header.bond_b = bonds.b;
  header.bond_u0 = bonds.u0;
  header.bond_tensile_limit.assign(it.tensile_limit.begin(), it.tensile_limit.begin() + bonds.size());
  header.bond_shear_limit.assign(it.shear_limit.begin(), it.shear_limit.begin() + bonds.size());
  header.width = width;
  header.height = height;
  header.thickness = thickness;
  header.dt = dt;
  header.dt_fluid = dt_fluid;
  sink.begin(header);
  const double dt_fluid_initial = dt_fluid;

  StateCopy now;
  capture(now, dem, 0.0, 0.0, 0.0, false);
  capture_fluid(now, fluid_ptr);
  sink.snapshot(to_snapshot(now, "initial", spec));

  std::vector<CurvePoint> curve;
  std::int64_t broken_tension = 0, broken_shear = 0, strong_broken = 0, strong_mid = 0;
  double damage_onset_strain = 0;  // strain of the first full-strength bond break
  double peak = -std::numeric_limits<double>::infinity(), peak_strain = 0, peak_time = 0;
  std::int64_t peak_broken = 0, peak_strong_broken = 0;
  StateCopy peak_copy, post_copy;
  std::deque<StateCopy> ladder;
  double ladder_level = 0;
  std::optional<CurvePoint> pending_peak_point;
  double last_point_time = -1;
  std::string stop_reason = "max_strain";
  double mean_pressure_max = 0, mean_pressure_min = 0, mean_speed_max = 0;
  bool have_fluid_totals = false;
  double time_fluid_calls = 0;
  std::int64_t next_fluid_advance = 0;
  FluidTotals initial_totals;
  if (fluid) initial_totals = fluid->totals();

  const double curve_step = m.loading.curve_interval_strain;
  const double snap_step = m.loading.snapshot_interval_strain;
  const double max_strain = m.loading.max_strain;
  const double stop_fraction = m.loading.stop_stress_fraction;
  double next_curve = 0, next_snap = 1;  // multiples of the intervals
  const double mid = 0.5 * height, band = kMidBand * height;

  auto make_point = [&](double time, double strain, double stress) {
    CurvePoint c;
    c.time = time;
    c.strain = strain;
    c.stress = stress;
    c.broken_tension = broken_tension;
    c.broken_shear = broken_shear;
    c.kinetic_energy = dem.kinetic_energy();
    if (fluid) {
      const FluidTotals ft = fluid->totals();
      c.mean_pressure = ft.mean_pressure;
      c.mean_fluid_speed = ft.mean_fluid_speed;
      c.max_fluid_speed = ft.max_fluid_speed;
      c.liquid_mass = ft.liquid_mass;
      c.gas_mass = ft.gas_mass;
      c.mean_liquid_fraction = ft.mean_liquid_fraction;
      c.vapour_mass = ft.vapour_mass;
      c.vapour_fraction = ft.vapour_fraction;
    }
    return c;
  };
  auto emit_point = [&](const CurvePoint& c) {
    if (c.time <= last_point_time) return;
    if (fluid) {
      mean_pressure_max = have_fluid_totals ? std::max(mean_pressure_max, c.mean_pressure) : c.mean_pressure;
      mean_pressure_min = have_fluid_totals ? std::min(mean_pressure_min, c.mean_pressure) : c.mean_pressure;
      mean_speed_max = std::max(mean_speed_max, c.mean_fluid_speed);
      have_fluid_totals = true;
    }
    sink.curve_point(c);
    curve.push_back(c);
    last_point_time = c.time;
  };

  auto last_report = Clock::now();
  std::int64_t step = 0;
  double time = 0, strain = 0, stress = 0;
  for (;; ++step) {
    time = static_cast<double>(step) * dt;
    strain = rate * time;
    dem.compute_forces(dt);
    if (step == 0) describe_initial_state(dem, spec, thickness, initial);
    if (fluid) {
      const auto t_fluid = Clock::now();
      const ParticleView pv = particle_view(p);
      if (step == next_fluid_advance) {
        fluid->advance(static_cast<double>(fluid_every) * dt, pv, interaction_view(it));
        next_fluid_advance = step + fluid_every;
        choose_fluid_interval();
      }
      fluid->add_forces(pv, p.fx, p.fy, p.torque);
      time_fluid_calls += seconds_since(t_fluid);
    }
    double fy_top = 0;
    for (std::int32_t i : top) fy_top += p.fy[i];
    stress = -fy_top / (width * thickness);

    for (std::int32_t k : dem.broken_now()) {
      BondBreak e;
      e.time = time;
      e.strain = strain;
      e.bond = k;
      e.particle_a = it.a[k];
      e.particle_b = it.b[k];
      const double dx = p.x[e.particle_b] - p.x[e.particle_a];
      const double dy = p.y[e.particle_b] - p.y[e.particle_a];
      const double d = std::sqrt(dx * dx + dy * dy);
      const double la = p.radius[e.particle_a] - 0.5 * (p.radius[e.particle_a] + p.radius[e.particle_b] - d);
      e.x = p.x[e.particle_a] + (d > 0 ? la * dx / d : 0.0);
      e.y = p.y[e.particle_a] + (d > 0 ? la * dy / d : 0.0);
      e.mode = static_cast<BreakMode>(it.broke[k]);
      (e.mode == BreakMode::tension ? broken_tension : broken_shear)++;
      if (strong[k]) {
        if (strong_broken == 0) damage_onset_strain = strain;
        ++strong_broken;
        if (std::fabs(e.y - mid) <= band) ++strong_mid;
      }
      sink.bond_break(e);
    }

    // Peak bookkeeping.
    if (stress > peak) {
      peak = stress;
      peak_strain = strain;
      peak_time = time;
      peak_broken = broken_tension + broken_shear;
      peak_strong_broken = strong_broken;
      pending_peak_point = make_point(time, strain, stress);
      post_copy.valid = false;
      if (stress > 0 && (!peak_copy.valid || stress > peak_copy.stress * kPeakCopyStep)) {
        capture(peak_copy, dem, time, strain, stress, true);
        capture_fluid(peak_copy, fluid_ptr);
      }
      if (stress > 0 && stress > ladder_level * kLadderStep) {
        ladder.emplace_back();
        capture(ladder.back(), dem, time, strain, stress, false);
        capture_fluid(ladder.back(), fluid_ptr);
        ladder_level = stress;
        if (ladder.size() > kLadderSize) ladder.pop_front();
      }
    } else if (!post_copy.valid && peak > 0 && stress < kPostPeakFraction * peak) {
      capture(post_copy, dem, time, strain, stress, false);
      capture_fluid(post_copy, fluid_ptr);
    }

    if (strain >= next_curve * curve_step) {
      if (pending_peak_point && pending_peak_point->time < time && pending_peak_point->stress > stress)
        emit_point(*pending_peak_point);
      pending_peak_point.reset();
      emit_point(make_point(time, strain, stress));
      while (next_curve * curve_step <= strain) next_curve += 1;
    }
    if (strain >= next_snap * snap_step) {
      capture(now, dem, time, strain, stress, false);
      capture_fluid(now, fluid_ptr);
      sink.snapshot(to_snapshot(now, strain_label(next_snap * snap_step), spec));
      while (next_snap * snap_step <= strain) next_snap += 1;
    }

    if (strain >= max_strain) break;
    if (stop_fraction > 0 && peak > 0 && strong_broken > 0 && strain > 1.1 * peak_strain &&
        stress < stop_fraction * peak) {
      stop_reason = "softened";
      break;
    }

    if ((step & 255) == 0) {
      if (control.cancelled()) throw RunCancelled();
      if (control.report && seconds_since(last_report) >= control.report_interval_s) {
        last_report = Clock::now();
        Progress pr;
        pr.fraction = std::min(1.0, strain / max_strain);
        pr.strain = strain;
        pr.stress = stress;
        pr.steps = step;
        const double elapsed = seconds_since(wall0);
        pr.steps_per_s = elapsed > 0 ? static_cast<double>(step) / elapsed : 0.0;
        pr.eta_s = pr.fraction > 0 ? elapsed * (1.0 - pr.fraction) / pr.fraction : 0.0;
        control.report(pr);
      }
    }
    dem.advance(dt);
  }

  // The run is over: the peak is known.
  if (pending_peak_point && pending_peak_point->time < time) emit_point(*pending_peak_point);
  emit_point(make_point(time, strain, stress));
  capture(now, dem, time, strain, stress, false);
  capture_fluid(now, fluid_ptr);
  if (peak_copy.valid) {
    const StateCopy* pre = nullptr;
    for (const auto& c : ladder)
      if (c.time < peak_copy.time &&
          (!pre || std::fabs(c.stress - kPrePeakFraction * peak) < std::fabs(pre->stress - kPrePeakFraction * peak)))
        pre = &c;
    if (pre) sink.snapshot(to_snapshot(*pre, "pre_peak", spec));
    sink.snapshot(to_snapshot(peak_copy, "peak", spec));
    ForceNetwork net;
    net.time = peak_copy.time;
    net.strain = peak_copy.strain;
    net.particle_a = peak_copy.a;
    net.particle_b = peak_copy.b;
    net.normal_force = peak_copy.fn;
    net.shear_force = peak_copy.fs;
    net.bonded = peak_copy.bonded;
    sink.force_network(net);
  }
  sink.snapshot(to_snapshot(post_copy.valid ? post_copy : now, "post_peak", spec));
  sink.snapshot(to_snapshot(now, "final", spec));

  Summary s;
  s.tensile_strength = std::max(0.0, peak);
  s.strain_at_peak = peak_strain;
  s.elastic_modulus = elastic_modulus(curve, peak, peak_time);
  s.broken_fraction_at_peak =
      bonds.size() ? static_cast<double>(peak_broken) / static_cast<double>(bonds.size()) : 0.0;
  s.particles = static_cast<std::int64_t>(spec.size());
  s.bonds = static_cast<std::int64_t>(bonds.size());
  s.steps = step;
  s.dt = dt;
  s.achieved_porosity = porosity;
  s.coordination_number =
      spec.size() ? 2.0 * static_cast<double>(bonds.size()) / static_cast<double>(spec.size()) : 0.0;
  s.stop_reason = stop_reason;
  s.extra["broken_fraction_at_peak_strong"] =
      strong_count ? static_cast<double>(peak_strong_broken) / static_cast<double>(strong_count) : 0.0;
  s.extra["weak_bonds"] = static_cast<std::int64_t>(bonds.size() - strong_count);
  s.extra["breaks_tension"] = broken_tension;
  s.extra["breaks_shear"] = broken_shear;
  s.extra["breaks_near_mid_height_fraction"] =
      strong_broken ? static_cast<double>(strong_mid) / static_cast<double>(strong_broken) : 0.0;
  s.extra["mid_height_band_mm"] = band * 1e3;
  s.extra["radius_scale"] = given ? 1.0 : report.radius_scale;
  s.extra["contact_list_builds"] = dem.contact_list_builds();
  const NotchCount notch = count_notch_particles(spec);
  s.extra["notch_particles_left"] = static_cast<std::int64_t>(notch.left);
  s.extra["notch_particles_right"] = static_cast<std::int64_t>(notch.right);
  s.extra["damage_onset_strain_percent"] = damage_onset_strain * 100.0;
  s.extra["initial_relaxation_steps"] = initial.relaxation_steps;
  s.extra["initial_broken_bonds"] = initial.broken_bonds;
  s.extra["initial_broken_strong_bonds"] = initial.broken_strong_bonds;
  s.extra["initial_mean_contact_stress_mpa"] = initial.mean_contact_stress * 1e-6;
  s.extra["initial_mean_compressive_contact_stress_mpa"] = initial.mean_compressive_stress * 1e-6;
  s.extra["initial_bonds_in_tension_fraction"] = initial.tension_fraction;
  s.extra["initial_max_tension_to_strength"] = initial.max_tension_to_strength;
  s.extra["initial_mean_stress_mpa"] = initial.mean_stress * 1e-6;
  s.wall_time = seconds_since(wall0);
  s.time_dem = s.wall_time - time_fluid_calls;
  if (fluid) {
    const FluidStatistics st = fluid->statistics();
    const FluidTotals end = fluid->totals();
    s.dt_fluid = dt_fluid_initial;
    s.mean_pressure_max = mean_pressure_max;
    s.mean_pressure_min = mean_pressure_min;
    s.mean_fluid_speed_max = mean_speed_max;
    s.max_fluid_speed_at_peak = peak_copy.fluid_totals.max_fluid_speed;
    const double water0 = initial_totals.water_mass;
    s.water_mass_drift_rel = water0 > 0 ? (end.water_mass - water0) / water0 : 0.0;
    s.liquid_mass_drift_rel = s.water_mass_drift_rel;
    s.cavitated_fraction_max = st.max_vapour_fraction;
    s.vapour_mass_max_rel = water0 > 0 ? st.max_vapour_mass / water0 : 0.0;
    s.gas_mass_drift_rel =
        initial_totals.gas_mass > 0 ? (end.gas_mass - initial_totals.gas_mass) / initial_totals.gas_mass : 0.0;
    s.remeshes = st.remeshes;
    s.time_fluid = st.time_fluid;
    s.time_remesh = st.time_remesh;
    s.extra["fluid_steps"] = st.fluid_steps;
    s.extra["min_pore_pressure_mpa"] = st.min_pressure * 1e-6;
    s.extra["remesh_pooled_cavities"] = st.pooled_cavities;
    s.extra["fluid_advance_every_dem_steps"] = fluid_every;
    s.extra["pores"] = st.pores;
    s.extra["channels"] = st.channels;
  }
  sink.finish(s);
  return s;
}

}  // namespace porodem
