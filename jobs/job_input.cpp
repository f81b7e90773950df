#include "jobs/job_input.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace porodem {

void set_checked_field(Parameters& p, const std::string& name, const nlohmann::json& value,
                       const std::string& shown) {
  try {
    set_field(p, name, value, shown);
  } catch (const ParameterError& e) {
    throw InputError(e);
  }
}

Parameters parse_parameters(const nlohmann::json& fields, const std::string& prefix) {
  try {
    return parameters_from_json(fields, prefix);
  } catch (const ParameterError& e) {
    throw InputError(e);
  }
}

std::string reuse_key(JobKind kind, const nlohmann::json& params) {
  std::uint64_t h = 14695981039346656037ull;
  auto mix = [&](std::string_view s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ull;
    }
    h ^= 0xff;  // separator, so that ("ab","c") and ("a","bc") differ
    h *= 1099511628211ull;
  };
  mix(to_string(kind));
  mix(params.dump());  // keys sorted, numbers in shortest round-trip form: canonical
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

double estimated_step_count(const Parameters& p) {
  const double dt = estimated_time_step(p);
  const double strain_per_step = p.strain_rate_per_s * dt;
  return strain_per_step > 0 ? 1e-2 * p.max_strain_percent / strain_per_step : 0;
}

double relative_run_cost(JobKind kind, const Parameters& p) {
  const double particles = estimated_particle_count(p);
  if (kind == JobKind::permeability) return particles;
  double fluid = 1.0;
  if (p.saturation >= 1.0) fluid = p.boundary == "drained" ? 4.5 : 2.2;
  else if (p.saturation > 0) fluid = 1.2;
  return particles * estimated_step_count(p) * fluid;
}

double default_time_limit_s(JobKind kind, const Parameters& p) {
  constexpr double kSetUp = 600;
  constexpr double kWeek = 7 * 24 * 3600.0;
  const double particles = estimated_particle_count(p);
  if (kind == JobKind::permeability) return std::min(kWeek, kSetUp + 10 * particles * 1e-3);
  // Measured: ~25-150 ns per particle and step dry, ~1 us saturated (bench/README.md).
  const double per_particle_step = p.saturation > 0 ? 2e-6 : 2e-7;
  return std::min(kWeek, kSetUp + 10 * particles * estimated_step_count(p) * per_particle_step);
}

}  // namespace porodem
