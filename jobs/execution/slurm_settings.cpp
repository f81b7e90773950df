#include "jobs/execution/slurm_settings.hpp"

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
      {"slurm-signal-grace", "PORODEM_SLURM_SIGNAL_GRACE",
       "seconds before the time limit to checkpoint and requeue (default 120; 0: off)"},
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
  // Slurm's own bound for --signal's time.
  else if (flag == "slurm-signal-grace") s.signal_grace_s = whole_number(0, 65535);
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

std::optional<long> slurm_time_limit_s(const std::string& time) {
  if (time.empty() || time == "INFINITE" || time == "UNLIMITED" || time == "infinite" || time == "unlimited")
    return std::nullopt;
  // Whole numbers separated by ':' -> their values; nullopt when anything else is there.
  auto numbers = [](const std::string& text) -> std::optional<std::vector<long>> {
    std::vector<long> out;
    std::size_t from = 0;
    for (;;) {
      const std::size_t to = text.find(':', from);
      const std::string part = text.substr(from, to == std::string::npos ? std::string::npos : to - from);
      if (part.empty() || part.size() > 9 || part.find_first_not_of("0123456789") != std::string::npos)
        return std::nullopt;
      out.push_back(std::stol(part));
      if (to == std::string::npos) return out;
      from = to + 1;
    }
  };
  if (const auto dash = time.find('-'); dash != std::string::npos) {
    // days-hours, days-hours:minutes, days-hours:minutes:seconds
    const auto days = numbers(time.substr(0, dash));
    const auto rest = numbers(time.substr(dash + 1));
    if (!days || days->size() != 1 || !rest || rest->size() > 3) return std::nullopt;
    const long m = rest->size() > 1 ? (*rest)[1] : 0, sec = rest->size() > 2 ? (*rest)[2] : 0;
    return (*days)[0] * 86400 + (*rest)[0] * 3600 + m * 60 + sec;
  }
  // minutes, minutes:seconds, hours:minutes:seconds
  const auto n = numbers(time);
  if (!n || n->size() > 3) return std::nullopt;
  if (n->size() == 1) return (*n)[0] * 60;
  if (n->size() == 2) return (*n)[0] * 60 + (*n)[1];
  return (*n)[0] * 3600 + (*n)[1] * 60 + (*n)[2];
}

void check_slurm_settings(const SlurmSettings& s) {
  if (s.signal_grace_s <= 0) return;
  const auto limit = slurm_time_limit_s(s.time_limit);
  if (!limit) return;  // the partition's limit: not known here
  // Slurm may send the signal up to a minute early, and a run segment should get a minute
  // of work done; below that every segment would be requeued on arrival.
  const long needed = s.signal_grace_s + 120;
  if (*limit < needed)
    throw std::invalid_argument(
        "--slurm-signal-grace " + std::to_string(s.signal_grace_s) + " s needs a --slurm-time of at least " +
        std::to_string(needed) + " s (the grace, the minute Slurm may signal early and a minute of work), got \"" +
        s.time_limit + "\" (" + std::to_string(*limit) + " s): lower --slurm-signal-grace, or 0 to turn it off");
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
