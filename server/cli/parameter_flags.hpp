// Command-line flags that mirror the JSON parameter fields: `--params FILE.json` first,
// then `--FIELD VALUE` overrides. Also the `--help` text listing every field.
#pragma once

#include <functional>
#include <map>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

#include "parameters.hpp"

namespace porodem::cli {

// A usage error (unknown flag, missing value): printed, exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ParsedFlags {
  Parameters params;
  std::map<std::string, std::string> options;  // command's own flags (e.g. "out" -> "a.h5")
  std::vector<std::string> switches;           // flags without value ("json")
  bool help = false;
  bool has(const std::string& s) const;
  std::optional<std::string> option(const std::string& name) const;
};

// `own_options` take a value, `own_switches` do not; all other `--name` must be parameter
// fields. Throws UsageError or ParameterError.
ParsedFlags parse_flags(const std::vector<std::string>& args,
                        const std::vector<std::string>& own_options,
                        const std::vector<std::string>& own_switches);

// Every parameter field with unit, default and range, grouped.
std::string parameter_help();

// Run `body`, turning UsageError / ParameterError into a message and exit status 2.
int guarded(const char* command, const std::function<int()>& body);

}  // namespace porodem::cli
