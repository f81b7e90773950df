#include "cli/parameter_flags.hpp"

#include <algorithm>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <vector>

namespace porodem::cli {

bool ParsedFlags::has(const std::string& s) const {
  for (const auto& w : switches)
    if (w == s) return true;
  return false;
}

std::optional<std::string> ParsedFlags::option(const std::string& name) const {
  auto it = options.find(name);
  if (it == options.end()) return std::nullopt;
  return it->second;
}

namespace {
bool contains(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x == s) return true;
  return false;
}
}  // namespace

ParsedFlags parse_flags(const std::vector<std::string>& args,
                        const std::vector<std::string>& own_options,
                        const std::vector<std::string>& own_switches) {
  ParsedFlags out;
  // --params first, so that --FIELD flags override the file whatever their order.
  std::vector<std::pair<std::string, std::string>> overrides;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      out.help = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument \"" + a + "\"");
    std::string name = a.substr(2), value;
    bool inline_value = false;
    if (auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    if (contains(own_switches, name)) {
      out.switches.push_back(name);
      continue;
    }
    const bool is_field = find_field(name) != nullptr;
    if (!is_field && name != "params" && !contains(own_options, name))
      throw UsageError("unknown flag --" + name + " (see --help)");
    if (!inline_value) {
      if (i + 1 >= args.size()) throw UsageError("flag --" + name + " needs a value");
      value = args[++i];
    }
    if (name == "params") {
      std::ifstream in(value);
      if (!in) throw UsageError("cannot read --params file \"" + value + "\"");
      nlohmann::json j;
      try {
        in >> j;
      } catch (const std::exception& e) {
        throw UsageError("--params file \"" + value + "\" is not valid JSON: " + e.what());
      }
      if (!j.is_object()) throw UsageError("--params file \"" + value + "\" must hold a JSON object");
      set_fields(out.params, j);
    } else if (is_field) {
      overrides.emplace_back(name, value);
    } else {
      out.options[name] = value;
    }
  }
  // notch_particles last: a --notch_depth_mm resets it (solver/parameters.cpp set_number).
  std::stable_partition(overrides.begin(), overrides.end(),
                        [](const auto& kv) { return kv.first != "notch_particles"; });
  for (const auto& [k, v] : overrides) set_field_from_string(out.params, k, v);
  validate(out.params);
  return out;
}

std::string parameter_help() {
  std::ostringstream s;
  const Parameters defaults;
  // Each group once, in the order the field table first names it (threads sits after the
  // output fields in the table but belongs to loading).
  std::vector<std::string_view> groups;
  for (const auto& f : parameter_fields())
    if (std::find(groups.begin(), groups.end(), f.group) == groups.end()) groups.push_back(f.group);
  for (const auto group : groups) {
    s << "\n  " << group << ":\n";
    for (const auto& f : parameter_fields()) {
      if (f.group != group) continue;
      std::ostringstream def;
      if (f.nullable && field_value(defaults, f).is_null()) def << "null (" << f.unset << ")";
      else std::visit([&](auto m) { def << defaults.*m; }, f.member);
      std::ostringstream range;
      if (!f.choices.empty()) {
        for (std::size_t i = 0; i < f.choices.size(); ++i) range << (i ? "|" : "") << f.choices[i];
      } else {
        range << "[" << f.min << ", " << f.max << "]" << (f.nullable ? " or null" : "");
      }
      std::string unit = (f.unit.empty() || f.unit == "-") ? "" : std::string(" ").append(f.unit);
      s << "    --" << f.name << " VALUE" << std::string(f.name.size() < 30 ? 30 - f.name.size() : 1, ' ')
        << f.description << "\n"
        << std::string(42, ' ') << "default " << def.str() << unit << ", range " << range.str()
        << "\n";
    }
  }
  return s.str();
}

int guarded(const char* command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << "porodem " << command << ": " << e.what() << "\n";
    return 2;
  } catch (const ParameterError& e) {
    std::cerr << "porodem " << command << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "porodem " << command << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace porodem::cli
