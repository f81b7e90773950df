// The records a tension run keeps as it goes (tension_simulation.cpp): the stress-strain
// curve (CurveRecorder: points in time order, the peak point, the fluid's extremes) and the
// bond breaks (BreakTally: each break reported with its contact point, counted by mode and
// by whether it lies near mid-height, and the crack clusters they form). Both are part of
// a checkpoint (describe()).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "crack_pattern.hpp"
#include "dem/dem_model.hpp"
#include "extensometer.hpp"
#include "flow/pore_fluid.hpp"
#include "interaction_state.hpp"
#include "lateral_gauge.hpp"
#include "result_sink.hpp"
#include "specimen/specimen.hpp"

namespace porodem {

// Band around mid-height for the "one macro-crack" check, as a fraction of H0.
inline constexpr double kMidBand = 0.1;

// The largest and the mean particle diameter of a specimen [m]: the crack measure's reach
// and link distance, its profile columns and the extensometer's band are scaled by them.
struct Diameters {
  double max = 0, mean = 0;
};
inline Diameters specimen_diameters(const Specimen& spec) {
  Diameters d;
  double sum = 0;
  for (double r : spec.radius) {
    d.max = std::max(d.max, 2 * r);
    sum += 2 * r;
  }
  d.mean = spec.size() ? sum / static_cast<double>(spec.size()) : 0.0;
  return d;
}

// The stress-strain curve as recorded: points in time order, with the peak point kept
// even when it falls between two recording strains, and the fluid's extremes over them.
class CurveRecorder {
 public:
  // bottom: the bottom row's particles; area: W0 t [m2]; sense: +1 tension, -1 compression
  // (the sign that makes the ends' stresses and the gauge strain positive in the test's
  // sense); mid, ends: the lateral gauges (lateral_gauge.hpp).
  CurveRecorder(ResultSink& sink, const DemModel& dem, const PoreFluid* fluid, Extensometer gauge,
                std::vector<std::int32_t> bottom, double area, double sense = 1.0,
                LateralGauge mid = {}, LateralGauge ends = {})
      : sink_(sink), dem_(dem), fluid_(fluid), gauge_(std::move(gauge)), bottom_(std::move(bottom)),
        area_(area), sense_(sense), mid_(std::move(mid)), ends_(std::move(ends)) {}

  // With the forces of the current step computed.
  CurvePoint make_point(double time, double strain, double stress, std::int64_t broken_tension,
                        std::int64_t broken_shear) const {
    CurvePoint c;
    c.time = time;
    c.strain = strain;
    c.stress = stress;
    double fy_bottom = 0;
    for (std::int32_t i : bottom_) fy_bottom += dem_.particles().fy[i];
    c.stress_bottom = sense_ * fy_bottom / area_;
    const double eps_g = gauge_strain(gauge_, dem_.particles().y.data());
    c.gauge_strain = sense_ * eps_g;
    c.lateral_strain = lateral_strain(mid_, dem_.particles().x.data());
    c.lateral_strain_ends = lateral_strain(ends_, dem_.particles().x.data());
    c.volumetric_strain = eps_g + c.lateral_strain;
    c.broken_tension = broken_tension;
    c.broken_shear = broken_shear;
    c.kinetic_energy = dem_.kinetic_energy();
    if (fluid_) {
      const FluidTotals ft = fluid_->totals();
      c.mean_pressure = ft.mean_pressure;
      c.mean_fluid_speed = ft.mean_fluid_speed;
      c.max_fluid_speed = ft.max_fluid_speed;
      c.liquid_mass = ft.liquid_mass;
      c.gas_mass = ft.gas_mass;
      c.mean_liquid_fraction = ft.mean_liquid_fraction;
      c.vapour_mass = ft.vapour_mass;
      c.vapour_fraction = ft.vapour_fraction;
      c.max_pressure = ft.max_pressure;
    }
    return c;
  }

  void emit(const CurvePoint& c) {
    if (c.time <= last_time_) return;
    if (fluid_) {
      mean_pressure_max_ = have_fluid_ ? std::max(mean_pressure_max_, c.mean_pressure) : c.mean_pressure;
      mean_pressure_min_ = have_fluid_ ? std::min(mean_pressure_min_, c.mean_pressure) : c.mean_pressure;
      mean_speed_max_ = std::max(mean_speed_max_, c.mean_fluid_speed);
      have_fluid_ = true;
    }
    sink_.curve_point(c);
    curve_.push_back(c);
    last_time_ = c.time;
  }

  // A new maximum of the stress: its point waits for the next recording strain.
  void hold_peak(const CurvePoint& c) { pending_peak_ = c; }
  void release_peak_before(double time, double stress) {
    if (pending_peak_ && pending_peak_->time < time && pending_peak_->stress > stress)
      emit(*pending_peak_);
    pending_peak_.reset();
  }
  void flush_peak_before(double time) {
    if (pending_peak_ && pending_peak_->time < time) emit(*pending_peak_);
  }

  const std::vector<CurvePoint>& curve() const { return curve_; }
  double mean_pressure_max() const { return mean_pressure_max_; }
  double mean_pressure_min() const { return mean_pressure_min_; }
  double mean_speed_max() const { return mean_speed_max_; }

  template <class Archive>
  void describe(Archive& a) {  // checkpoints
    a("curve", curve_), a("pending_peak", pending_peak_), a("last_time", last_time_);
    a("mean_pressure_max", mean_pressure_max_), a("mean_pressure_min", mean_pressure_min_);
    a("mean_speed_max", mean_speed_max_), a("have_fluid", have_fluid_);
  }

 private:
  ResultSink& sink_;
  const DemModel& dem_;
  const PoreFluid* fluid_;
  Extensometer gauge_;
  std::vector<std::int32_t> bottom_;  // the force they receive is the other end's stress
  double area_;
  double sense_;
  LateralGauge mid_, ends_;
  std::vector<CurvePoint> curve_;
  std::optional<CurvePoint> pending_peak_;
  double last_time_ = -1;
  double mean_pressure_max_ = 0, mean_pressure_min_ = 0, mean_speed_max_ = 0;
  bool have_fluid_ = false;
};

// Bond breaks: each one reported with its contact point, counted by mode, and for the
// full-strength bonds (not in a notch, intact at t = 0) by whether it lies near mid-height.
class BreakTally {
 public:
  BreakTally(const Interactions& it, double height) : mid_(0.5 * height), band_(kMidBand * height) {
    strong_.resize(it.bonds);
    for (std::size_t k = 0; k < it.bonds; ++k) {
      strong_[k] = (it.tensile_limit[k] > 0 || it.shear_limit[k] > 0) && it.state[k] == kBonded;
      strong_count_ += strong_[k];
    }
  }

  void record(const DemModel& dem, double time, double strain, ResultSink& sink) {
    const ParticleState& p = dem.particles();
    const Interactions& it = dem.interactions();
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
      breaks_.push_back(e);
      (e.mode == BreakMode::tension ? tension : shear)++;
      if (strong_[k]) {
        if (strong_broken == 0) onset_strain = strain;
        ++strong_broken;
        if (std::fabs(e.y - mid_) <= band_) ++strong_mid;
      }
      sink.bond_break(e);
    }
  }

  // The crack clusters over every break so far, with the particles where they are now.
  CrackPattern crack_pattern(const ParticleState& p, const Specimen& spec, bool prefer_spanning = true) const {
    std::vector<std::int32_t> bond, particle_a, particle_b;
    std::vector<double> x, y;
    for (const BondBreak& e : breaks_) {
      bond.push_back(e.bond);
      particle_a.push_back(e.particle_a);
      particle_b.push_back(e.particle_b);
      x.push_back(e.x);
      y.push_back(e.y);
    }
    CrackInput in;
    in.width = spec.width;
    in.x = p.x.data();
    in.radius = p.radius.data();
    in.weak = spec.weak.data();
    in.particles = p.size();
    in.bond = bond.data();
    in.particle_a = particle_a.data();
    in.particle_b = particle_b.data();
    in.break_x = x.data();
    in.break_y = y.data();
    in.breaks = bond.size();
    const Diameters d = specimen_diameters(spec);
    in.edge_reach = d.max;
    in.link_distance = d.max;
    in.column_width = 2 * d.mean;
    in.prefer_spanning = prefer_spanning;
    return find_crack_pattern(in);
  }

  std::int64_t all() const { return tension + shear; }
  std::size_t strong_count() const { return strong_count_; }
  double band() const { return band_; }
  const std::vector<BondBreak>& breaks() const { return breaks_; }

  template <class Archive>
  void describe(Archive& a) {  // checkpoints
    a("strong", strong_), a("strong_count", strong_count_), a("breaks", breaks_);
    a("tension", tension), a("shear", shear), a("strong_broken", strong_broken), a("strong_mid", strong_mid);
    a("onset_strain", onset_strain);
  }

  std::int64_t tension = 0, shear = 0, strong_broken = 0, strong_mid = 0;
  double onset_strain = 0;  // strain of the first full-strength bond break

 private:
  double mid_, band_;
  std::vector<std::uint8_t> strong_;
  std::size_t strong_count_ = 0;
  std::vector<BondBreak> breaks_;  // every break, in order
};

}  // namespace porodem
