// A hand-made run for the result-file tests: a chain of bonded particles on a grid, a curve
// long enough to cross the writer's row buffers, breaks of both modes, a dry snapshot and
// two wet ones (the peak with vapour in some pores; the last as a fluid model without
// cavitation writes it, vapour_fraction empty), a force network and a summary. Values are
// simple functions of the index so that a reader's output can be checked element by element.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "solver/result_sink.hpp"

namespace porodem::testing {

struct SyntheticRun {
  RunHeader header;
  std::vector<CurvePoint> curve;
  std::vector<BondBreak> breaks;
  std::vector<Snapshot> snapshots;
  ForceNetwork network;
  Summary summary;

  // Feeds everything but finish() to `sink`.
  void play(ResultSink& sink) const {
    sink.begin(header);
    size_t next_break = 0, next_snap = 0;
    for (size_t i = 0; i < curve.size(); ++i) {
      sink.curve_point(curve[i]);
      while (next_break < breaks.size() && breaks[next_break].strain <= curve[i].strain)
        sink.bond_break(breaks[next_break++]);
      while (next_snap < snapshots.size() && snapshots[next_snap].strain <= curve[i].strain)
        sink.snapshot(snapshots[next_snap++]);
    }
    while (next_break < breaks.size()) sink.bond_break(breaks[next_break++]);
    while (next_snap < snapshots.size()) sink.snapshot(snapshots[next_snap++]);
    sink.force_network(network);
  }
};

// Snapshot `label` at curve row `row`: displacements growing with the row; `wet` adds the
// fluid (with vapour fractions when `vapour`) on the first 400 particles.
inline Snapshot synthetic_snapshot(const RunHeader& h, const std::vector<CurvePoint>& curve, const std::string& label,
                                   size_t row, bool wet, bool vapour) {
  const size_t n = h.x.size();
  Snapshot s;
  s.label = label;
  s.time = curve[row].time;
  s.strain = curve[row].strain;
  s.stress = curve[row].stress;
  for (size_t i = 0; i < n; ++i) {
    const double d = 1e-9 * static_cast<double>(i) * static_cast<double>(row + 1);
    s.ux.push_back(d);
    s.uy.push_back(2 * d);
    s.x.push_back(h.x[i] + d);
    s.y.push_back(h.y[i] + 2 * d);
    s.rotation.push_back(1e-4 * static_cast<double>(i % 17));
    s.vx.push_back(1e-3 * static_cast<double>(i % 11));
    s.vy.push_back(-1e-3 * static_cast<double>(i % 9));
  }
  for (size_t b = 0; b + 1 < n; ++b)
    s.bond_intact.push_back(static_cast<std::uint8_t>(b >= row / 2));
  if (wet) {
    FluidSnapshot& f = s.fluid;
    for (size_t p = 0; p + 2 < std::min<size_t>(n, 400); ++p) {
      f.pore_a.push_back(static_cast<std::int32_t>(p));
      f.pore_b.push_back(static_cast<std::int32_t>(p + 1));
      f.pore_c.push_back(static_cast<std::int32_t>(p + 2));
      f.pore_x.push_back(h.x[p] + 3e-4);
      f.pore_y.push_back(h.y[p] + 3e-4);
      f.pressure.push_back(1e5 + 10.0 * static_cast<double>(p));
      f.liquid_fraction.push_back(0.3 + 1e-3 * static_cast<double>(p % 100));
      if (vapour)
        f.vapour_fraction.push_back(p % 5 == 0 ? 1e-2 * static_cast<double>(p % 50) : 0.0);
      f.velocity_x.push_back(1e-5 * static_cast<double>(p));
      f.velocity_y.push_back(-1e-5 * static_cast<double>(p));
      f.volume.push_back(1e-10 * static_cast<double>(p + 1));
    }
    for (size_t c = 0; c + 1 < f.pore_a.size(); ++c) {
      f.channel_pore_a.push_back(static_cast<std::int32_t>(c));
      f.channel_pore_b.push_back(static_cast<std::int32_t>(c + 1));
      f.channel_aperture.push_back(4.5e-7 + 1e-9 * static_cast<double>(c));
      f.channel_type.push_back(static_cast<std::uint8_t>(1 + c % 3));
    }
  }
  return s;
}

// `particles` >= 8; `curve_points` rows of the curve.
inline SyntheticRun make_synthetic_run(size_t particles = 5000, size_t curve_points = 9000) {
  SyntheticRun r;
  RunHeader& h = r.header;
  h.kind = "tension";
  h.code_version = "0.1.0+test";
  h.parameters = {{"seed", 7},           {"width_mm", 50.0},  {"height_mm", 50.0},
                  {"porosity", 0.05},    {"boundary", "sealed"}, {"threads", 1},
                  {"saturation", 0.3}};
  const size_t n = particles;
  for (size_t i = 0; i < n; ++i) {
    h.x.push_back(1e-3 * static_cast<double>(i % 100) + 1.234567891e-7);
    h.y.push_back(1e-3 * static_cast<double>(i / 100));
    h.radius.push_back(5e-4 + 1e-7 * static_cast<double>(i % 13));
    h.weak.push_back(static_cast<std::uint8_t>(i % 7 == 0));
    h.role.push_back(static_cast<std::uint8_t>(i % 4));
  }
  for (size_t i = 0; i + 1 < n; ++i) {
    h.bond_a.push_back(static_cast<std::int32_t>(i));
    h.bond_b.push_back(static_cast<std::int32_t>(i + 1));
    h.bond_u0.push_back(1e-8 * static_cast<double>(i % 5));
    h.bond_tensile_limit.push_back(6.0 + 1e-3 * static_cast<double>(i));
    h.bond_shear_limit.push_back(30.0 + 1e-3 * static_cast<double>(i));
  }
  h.width = 0.05;
  h.height = 0.05;
  h.thickness = 1.4e-3;
  h.dt = 2.5e-8;
  h.dt_fluid = 1e-7;

  for (size_t i = 0; i < curve_points; ++i) {
    CurvePoint p;
    const double k = static_cast<double>(i);
    p.time = 1e-6 * k;
    p.strain = 1e-8 * k;
    p.stress = 1e6 * std::sin(k * 1e-3);
    p.broken_tension = static_cast<std::int64_t>(i / 10);
    p.broken_shear = static_cast<std::int64_t>(i / 30);
    p.kinetic_energy = 1e-9 * k;
    p.mean_pressure = 1e5 + k;
    p.mean_fluid_speed = 1e-4 * k;
    p.max_fluid_speed = 2e-4 * k;
    p.liquid_mass = 1e-6 + 1e-12 * k;
    p.gas_mass = 2e-9;
    p.mean_liquid_fraction = 0.3;
    p.vapour_mass = 1e-15 * k;
    p.vapour_fraction = 1e-6 * static_cast<double>(i % 1000);
    r.curve.push_back(p);
  }

  for (size_t i = 0; i < std::min<size_t>(4500, n - 1); ++i) {
    BondBreak b;
    b.strain = 1e-8 * static_cast<double>(2 * i);
    b.time = 1e-6 * static_cast<double>(2 * i);
    b.bond = static_cast<std::int32_t>(i);
    b.particle_a = static_cast<std::int32_t>(i);
    b.particle_b = static_cast<std::int32_t>(i + 1);
    b.x = 1e-3 * static_cast<double>(i % 100) + 5e-4;
    b.y = 0.025;
    b.mode = i % 3 == 0 ? BreakMode::shear : BreakMode::tension;
    r.breaks.push_back(b);
  }

  r.snapshots.push_back(synthetic_snapshot(h, r.curve, "initial", 0, false, false));
  r.snapshots.push_back(synthetic_snapshot(h, r.curve, "peak", curve_points / 2, true, true));
  r.snapshots.push_back(synthetic_snapshot(h, r.curve, "strain_0.0050pct", curve_points - 1, true, false));

  ForceNetwork& fn = r.network;
  fn.time = r.curve[curve_points / 2].time;
  fn.strain = r.curve[curve_points / 2].strain;
  for (size_t i = 0; i + 1 < n; ++i) {
    fn.particle_a.push_back(static_cast<std::int32_t>(i));
    fn.particle_b.push_back(static_cast<std::int32_t>(i + 1));
    fn.normal_force.push_back(-1.5 + 1e-3 * static_cast<double>(i));
    fn.shear_force.push_back(0.25 * std::cos(static_cast<double>(i)));
    fn.bonded.push_back(static_cast<std::uint8_t>(i % 2));
  }

  Summary& s = r.summary;
  s.tensile_strength = 2.7e6;
  s.strain_at_peak = 2e-4;
  s.elastic_modulus = 16e9;
  s.broken_fraction_at_peak = 0.006;
  s.particles = static_cast<std::int64_t>(n);
  s.bonds = static_cast<std::int64_t>(n - 1);
  s.steps = 123456;
  s.dt = h.dt;
  s.dt_fluid = h.dt_fluid;
  s.wall_time = 12.5;
  s.achieved_porosity = 0.051;
  s.coordination_number = 3.9;
  s.stop_reason = "softened";
  s.gas_mass_drift_rel = 1.25e-6;
  s.water_mass_drift_rel = -2.5e-7;
  s.cavitated_fraction_max = 0.075;
  s.vapour_mass_max_rel = 3.5e-9;
  s.remeshes = 4;
  s.extra = {{"note", "synthetic"}, {"series", {1, 2, 3}}};
  return r;
}

// A fresh folder for a test suite's shared file. CTest runs each test of a suite as its own
// process, possibly at the same time, so the name carries the process id.
inline std::filesystem::path fresh_suite_folder(const std::string& suite) {
  const std::filesystem::path dir = std::filesystem::path(PORODEM_TEST_OUTPUT) / "jobs" /
                                    (suite + "." + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A fresh, empty folder under the test output folder, named after the running test.
inline std::filesystem::path fresh_test_folder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(PORODEM_TEST_OUTPUT) / "jobs" /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace porodem::testing
