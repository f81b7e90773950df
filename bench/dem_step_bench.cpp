// DEM step cost (issue 2 benchmark; run through bench/dem.sh).
//
//   dem_step_bench run SPECIMEN.csv WIDTH_MM HEIGHT_MM [REPEATS]
//       the full dry dynamic tension test (strain rate 1.0 1/s) of that specimen on one
//       thread, REPEATS times: microseconds per step and nanoseconds per particle-step
//       (median), with the whole run's wall time (set-up, output bookkeeping included).
//   dem_step_bench steps SPECIMEN.csv WIDTH_MM HEIGHT_MM THREADS [REPEATS]
//       bare DEM steps of that specimen under the tension boundary (top row at 1.0 1/s):
//       median over REPEATS timings of a fixed number of steps.
// Prints one JSON object per line.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/dem_model.hpp"
#include "dem/time_step.hpp"
#include "model_parameters.hpp"
#include "parameters.hpp"
#include "simulation.hpp"
#include "specimen/specimen_csv.hpp"
#include "tension_boundary.hpp"

using namespace porodem;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Specimen load(const std::string& path, double width_mm, double height_mm) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return read_specimen_csv(in, width_mm * 1e-3, height_mm * 1e-3);
}

int full_run(const Specimen& s, const Parameters& prm, int repeats) {
  std::vector<double> per_step, walls;
  Summary last;
  for (int r = 0; r < repeats; ++r) {
    NullResultSink sink;
    const auto t0 = Clock::now();
    last = run_tension_test(prm, &s, sink, RunControl{});
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    walls.push_back(wall);
    per_step.push_back(wall / static_cast<double>(last.steps));
  }
  const double us = median(per_step) * 1e6;
  nlohmann::json j = {{"mode", "run"},
                      {"particles", last.particles},
                      {"bonds", last.bonds},
                      {"steps", last.steps},
                      {"threads", prm.threads},
                      {"repeats", repeats},
                      {"us_per_step", us},
                      {"ns_per_particle_step", us * 1e3 / static_cast<double>(last.particles)},
                      {"wall_s_median", median(walls)},
                      {"tensile_strength_mpa", last.tensile_strength * 1e-6}};
  std::cout << j.dump() << std::endl;
  return 0;
}

int bare_steps(const Specimen& s, const Parameters& prm, int repeats) {
  const ModelParameters m = to_model(prm);
  const double n = static_cast<double>(s.size());
  const int steps = static_cast<int>(std::clamp(4.0e6 / n, 40.0, 5000.0));
  std::vector<double> per_step;
  std::int64_t interactions = 0;
  for (int r = 0; r < repeats; ++r) {
    DemModel dem(s, find_bonds(s), m.contact, m.loading.threads);
    apply_tension_boundary(dem.particles(), s, m.loading.strain_rate * s.height);
    const double dt = dem_time_step(dem.particles(), m.contact.modulus, m.loading.time_step_safety, 0.0);
    for (int k = 0; k < 20; ++k) dem.step(dt);  // warm caches and threads
    const auto t0 = Clock::now();
    for (int k = 0; k < steps; ++k) dem.step(dt);
    per_step.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / steps);
    interactions = static_cast<std::int64_t>(dem.interactions().size());
  }
  const double us = median(per_step) * 1e6;
  nlohmann::json j = {{"mode", "steps"},
                      {"particles", s.size()},
                      {"interactions", interactions},
                      {"threads", prm.threads},
                      {"steps", steps},
                      {"repeats", repeats},
                      {"us_per_step", us},
                      {"ns_per_particle_step", us * 1e3 / n}};
  std::cout << j.dump() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> a(argv + 1, argv + argc);
    if (a.size() < 4) {
      std::cerr << "usage: dem_step_bench run SPECIMEN.csv WIDTH_MM HEIGHT_MM [REPEATS]\n"
                   "       dem_step_bench steps SPECIMEN.csv WIDTH_MM HEIGHT_MM THREADS [REPEATS]\n";
      return 2;
    }
    Parameters prm;
    prm.width_mm = std::stod(a[2]);
    prm.height_mm = std::stod(a[3]);
    prm.strain_rate_per_s = 1.0;
    const Specimen s = load(a[1], prm.width_mm, prm.height_mm);
    if (a[0] == "run") {
      return full_run(s, prm, a.size() > 4 ? std::stoi(a[4]) : 5);
    }
    if (a[0] == "steps" && a.size() >= 5) {
      prm.threads = std::stoi(a[4]);
      return bare_steps(s, prm, a.size() > 5 ? std::stoi(a[5]) : 5);
    }
    std::cerr << "dem_step_bench: unknown mode \"" << a[0] << "\"\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dem_step_bench: " << e.what() << "\n";
    return 1;
  }
}
