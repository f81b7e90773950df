#include "slurm_settings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace porodem {

const std::vector<SlurmSettingField>& slurm_setting_fields() {
  static const std::vector<SlurmSettingField> fields = {
      {"slurm-partition", "PORODEM_SLURM_PARTITION", "sbatch --partition (default: the cluster's)"},
      {"slurm-account", "PORODEM_SLURM_ACCOUNT", "sbatch --account (default: the user's)"},
      {"slurm-time", "PORODEM_SLURM_TIME", "time limit per task, as sbatch --time (30, 2:00:00, 1-0)"},
      {"slurm-cpus-per-task", "PORODEM_SLURM_CPUS_PER_TASK", "CPUs per task, 1-1024 (default 1)"},
      {"slurm-throttle", "PORODEM_SLURM_THROTTLE", "tasks of one array at once, %N (default 0: no limit)"},
      {"slurm-results", "PORODEM_SLURM_RESULTS", "folder shared with the nodes (default <data>/results/slurm)"},
      {"slurm-binary", "PORODEM_SLURM_BINARY", "the binary tasks run (default: this one)"},
      {"slurm-sbatch-args", "PORODEM_SLURM_SBATCH_ARGS", "more sbatch arguments, space-separated"},
      {"slurm-poll", "PORODEM_SLURM_POLL_S", "seconds between looks at the cluster (default 1)"},
  };
  return fields;
}

bool is_slurm_setting_flag(std::string_view flag) {
  const auto& f = slurm_setting_fields();
  return std::any_of(f.begin(), f.end(), [&](const SlurmSettingField& x) { return x.flag == flag; });
}

void set_slurm_setting(SlurmSettings& s, std::string_view flag, const std::string& value) {
  const std::string name = "--" + std::string(flag);
  auto whole_number = [&](long lo, long hi) {
    char* end = nullptr;
    const long v = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || v < lo || v > hi)
      throw std::invalid_argument(name + " must be a whole number in [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "], got \"" + value + "\"");
    return static_cast<int>(v);
  };
  if (flag == "slurm-partition") s.partition = value;
  else if (flag == "slurm-account") s.account = value;
  else if (flag == "slurm-time") s.time_limit = value;
  else if (flag == "slurm-cpus-per-task") s.cpus_per_task = whole_number(1, 1024);
  else if (flag == "slurm-throttle") s.array_throttle = whole_number(0, 100000);
  else if (flag == "slurm-results") s.results_dir = value;
  else if (flag == "slurm-binary") s.porodem_binary = value;
  else if (flag == "slurm-sbatch-args") {
    s.extra_sbatch_args.clear();
    std::istringstream in(value);
    for (std::string a; in >> a;) s.extra_sbatch_args.push_back(a);
  } else if (flag == "slurm-poll") {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(name + " must be a positive number of seconds, got \"" + value + "\"");
    s.poll_interval_s = v;
  } else {
    throw std::invalid_argument("unknown Slurm setting " + name);
  }
}

std::string slurm_settings_help() {
  std::string out;
  for (const auto& f : slurm_setting_fields()) {
    std::string line = "  --" + std::string(f.flag) + " V";
    line.resize(26, ' ');
    line += std::string(f.help);
    const std::string env = " (env " + std::string(f.env) + ")";
    out += line.size() + env.size() <= 90 ? line + env + "\n"
                                           : line + "\n" + std::string(26, ' ') + env.substr(1) + "\n";
  }
  return out;
}

SlurmSettings SlurmSettings::from_environment(SlurmSettings s) {
  for (const auto& f : slurm_setting_fields()) {
    const char* v = std::getenv(std::string(f.env).c_str());
    if (v == nullptr || *v == '\0') continue;
    try {
      set_slurm_setting(s, f.flag, v);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(f.env) + ": " + e.what());
    }
  }
  return s;
}

}  // namespace porodem
