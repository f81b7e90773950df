// A stand-in for the solver in service tests: a JobRunner that plays a small, valid dry run
// (12 particles in a row, a curve, two breaks, three snapshots, a force network) through the
// sink, reports progress, honours cancellation, and takes about `steps * step_ms`.
// Its figures are simple functions of the parameters, so summaries can be checked:
//   f_t = (2 + saturation) MPa + seed x 0.01 MPa, strain at peak = 0.01 %, E = 30 GPa.
// damping = 0.99 makes it fail with "fake solver: diverged".
#pragma once

#include <chrono>
#include <thread>

#include "jobs/execution/executor.hpp"
#include "solver/result_sink.hpp"
#include "solver/run_control.hpp"

namespace porodem::testing {

inline double fake_tensile_strength_mpa(double saturation, std::int64_t seed) {
  return 2.0 + saturation + 0.01 * static_cast<double>(seed);
}

inline JobRunner fake_runner(int steps = 20, int step_ms = 5) {
  return [steps, step_ms](const JobSpec& job, ResultSink& sink, const RunControl& control) {
    const Parameters& p = job.params;
    if (p.damping == 0.99) throw std::runtime_error("fake solver: diverged");
    RunHeader h;
    h.kind = "tension";
    h.parameters = to_json(p);
    h.code_version = "test";
    const int n = 12;
    for (int i = 0; i < n; ++i) {
      h.x.push_back(1e-3 * i);
      h.y.push_back(1e-3);
      h.radius.push_back(6e-4);
      h.weak.push_back(0);
      h.role.push_back(static_cast<std::uint8_t>(i == 0 ? 1 : i == n - 1 ? 2 : 0));
    }
    for (int i = 0; i + 1 < n; ++i) {
      h.bond_a.push_back(i);
      h.bond_b.push_back(i + 1);
      h.bond_u0.push_back(2e-4);
      h.bond_tensile_limit.push_back(10.0);
      h.bond_shear_limit.push_back(50.0);
    }
    h.width = 0.012;
    h.height = 0.002;
    h.thickness = 1.4e-3;
    h.dt = 1e-8;
    sink.begin(h);
    const double ft = fake_tensile_strength_mpa(p.saturation, p.seed) * 1e6;
    const double max_strain = p.max_strain_percent * 1e-2;
    auto snapshot = [&](const std::string& label, double strain, double stress, int broken) {
      Snapshot s;
      s.label = label;
      s.strain = strain;
      s.stress = stress;
      s.time = strain / p.strain_rate_per_s;
      s.x = h.x;
      s.y = h.y;
      s.ux.assign(n, strain * 1e-3);
      s.uy.assign(n, 0.0);
      s.rotation.assign(n, 0.0);
      s.vx.assign(n, 0.0);
      s.vy.assign(n, 0.0);
      s.bond_intact.assign(n - 1, 1);
      for (int b = 0; b < broken; ++b) s.bond_intact[b] = 0;
      sink.snapshot(s);
    };
    snapshot("initial", 0, 0, 0);
    const auto start = std::chrono::steady_clock::now();
    int broken = 0;
    for (int i = 1; i <= steps; ++i) {
      if (control.cancelled()) throw RunCancelled();
      std::this_thread::sleep_for(std::chrono::milliseconds(step_ms));
      const double strain = max_strain * i / steps;
      const double peak_at = 0.5 * max_strain;
      const double stress = strain <= peak_at ? ft * strain / peak_at : ft * (1.5 - strain / max_strain);
      CurvePoint c;
      c.strain = strain;
      c.stress = stress;
      c.time = strain / p.strain_rate_per_s;
      c.broken_tension = broken;
      sink.curve_point(c);
      if (i == steps / 2 || i == steps) {
        BondBreak b;
        b.strain = strain;
        b.time = c.time;
        b.bond = broken;
        b.particle_a = broken;
        b.particle_b = broken + 1;
        b.x = 1e-3 * broken + 5e-4;
        b.y = 1e-3;
        sink.bond_break(b);
        ++broken;
        if (i == steps / 2) snapshot("peak", strain, stress, broken);
      }
      if (control.report) {
        Progress pr;
        pr.fraction = static_cast<double>(i) / steps;
        pr.strain = strain;
        pr.stress = stress;
        pr.steps = i * 1000;
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        pr.steps_per_s = elapsed > 0 ? static_cast<double>(pr.steps) / elapsed : 0;
        pr.eta_s = elapsed * (steps - i) / i;
        control.report(pr);
      }
    }
    snapshot("final", max_strain, ft, broken);
    ForceNetwork f;
    f.strain = 0.5 * max_strain;
    for (int i = 0; i + 1 < n; ++i) {
      f.particle_a.push_back(i);
      f.particle_b.push_back(i + 1);
      f.normal_force.push_back(-1.0 * i);
      f.shear_force.push_back(0.1 * i);
      f.bonded.push_back(1);
    }
    sink.force_network(f);
    Summary s;
    s.tensile_strength = ft;
    s.strain_at_peak = 0.5 * max_strain;
    s.elastic_modulus = 30e9;
    s.particles = n;
    s.bonds = n - 1;
    s.steps = steps * 1000;
    s.dt = 1e-8;
    s.stop_reason = "max_strain";
    sink.finish(s);
    return summary_to_json(s);
  };
}

// A run that hangs: one progress report, then nothing more until it is cancelled (as a run
// stuck inside a fluid step does; it still honours the cancel flag).
inline JobRunner stalling_runner() {
  return [](const JobSpec&, ResultSink&, const RunControl& control) -> nlohmann::json {
    if (control.report) {
      Progress p;
      p.fraction = 0.1;
      p.steps = 1000;
      control.report(p);
    }
    while (!control.cancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    throw RunCancelled();
  };
}

}  // namespace porodem::testing
