// `porodem fields --markdown`: the field table (solver/parameters.cpp) as docs/MODEL.md
// section 1 shows it: each field's unit, default, allowed range and where the default comes
// from. The document's table is this output, checked by tests/docs/model_field_table.sh, so
// the two cannot drift.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/parameter_flags.hpp"
#include "solver/parameters.hpp"

namespace porodem::cli {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string default_text(const FieldSpec& f) {
  const auto v = field_value(Parameters{}, f);
  if (v.is_string()) {
    // Built piece by piece: GCC 12 -O3 warns falsely (-Wrestrict) on "`" + std::string&&.
    std::string quoted = "`";
    quoted += v.get<std::string>();
    quoted += "`";
    return quoted;
  }
  if (v.is_null()) return "unset";
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number()) return number(v.get<double>());
  return v.dump();
}

std::string range_text(const FieldSpec& f) {
  std::string r;
  if (!f.choices.empty()) {
    for (const auto& c : f.choices) r += (r.empty() ? "`" : ", `") + std::string(c) + "`";
    return r;
  }
  r = number(f.min) + " - " + number(f.max);
  if (!f.keyword.empty()) r += " or `" + std::string(f.keyword) + "`";
  if (f.nullable) r += "; unset: " + std::string(f.unset);
  return r;
}

std::string markdown_table() {
  std::string out = "| field | unit | default | range | source of the default |\n| --- | --- | --- | --- | --- |\n";
  std::vector<std::string_view> groups;
  for (const auto& f : parameter_fields())
    if (std::find(groups.begin(), groups.end(), f.group) == groups.end()) groups.push_back(f.group);
  for (const auto group : groups) {
    out += "| **" + std::string(group) + "** | | | | |\n";
    for (const auto& f : parameter_fields()) {
      if (f.group != group) continue;
      out += "| `" + std::string(f.name) + "` | " + (f.unit.empty() ? "-" : std::string(f.unit)) + " | " +
             default_text(f) + " | " + range_text(f) + " | " + std::string(f.source) + " |\n";
    }
  }
  return out;
}

}  // namespace

int fields_command(const Args& args) {
  return guarded("fields", [&]() -> int {
    if (args.size() != 1 || args[0] != "--markdown") {
      const bool help = !args.empty() && (args[0] == "--help" || args[0] == "-h");
      std::cout << "usage: porodem fields --markdown\n  prints the parameter field table (unit, default, "
                   "range, source of the default)\n  as a Markdown table: docs/MODEL.md section 1\n";
      return help ? 0 : 2;
    }
    std::cout << markdown_table();
    return 0;
  });
}

}  // namespace porodem::cli
