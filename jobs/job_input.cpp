#include "job_input.hpp"

#include <cstdio>

namespace porodem {

void set_checked_field(Parameters& p, const std::string& name, const nlohmann::json& value,
                       const std::string& shown) {
  const FieldSpec* f = find_field(name);
  if (!f)
    throw InputError("unknown_field", shown,
                     "unknown parameter \"" + shown + "\" (GET /api/v1/parameters lists them)");
  const bool is_string = std::holds_alternative<std::string Parameters::*>(f->member);
  const bool type_ok = is_string ? value.is_string()
                                 : (value.is_number() && !value.is_boolean()) ||
                                       (f->nullable && value.is_null());
  if (!type_ok)
    throw InputError("wrong_type", shown,
                     shown + " must be a " + (is_string ? "string" : f->nullable ? "number or null" : "number") + ", got " +
                         value.dump());
  try {
    set_field(p, name, value);
  } catch (const ParameterError& e) {
    std::string message = e.what();
    if (shown != name) message = shown + message.substr(std::min(message.size(), name.size()));
    throw InputError("out_of_range", shown, message);
  }
}

void validate_checked(const Parameters& p, const std::string& prefix) {
  try {
    validate(p);
  } catch (const ParameterError& e) {
    const bool too_big = estimated_particle_count(p) > kMaxParticlesPerJob;
    throw InputError(too_big ? "too_many_particles" : "invalid_value",
                     e.field().empty() ? "" : prefix + e.field(), e.what());
  }
}

Parameters parse_parameters(const nlohmann::json& fields, const std::string& prefix) {
  if (!fields.is_object())
    throw InputError("wrong_type", prefix.empty() ? "" : prefix.substr(0, prefix.size() - 1),
                     "parameters must be a JSON object, got " + fields.dump().substr(0, 60));
  Parameters p;
  for (const auto& [key, value] : fields.items()) set_checked_field(p, key, value, prefix + key);
  validate_checked(p, prefix);
  return p;
}

std::string reuse_key(JobKind kind, const nlohmann::json& params, const std::string& code_version) {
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
  mix(code_version);
  mix(params.dump());  // keys sorted, numbers in shortest round-trip form: canonical
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace porodem
