// How the service submits to Slurm (SlurmSettings), and the one table of its settings as
// `porodem serve` flags and environment variables: the flags, the variables, their limits
// and `serve --help` come from here, so that they cannot drift apart (docs/CLUSTER.md).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace porodem {

struct SlurmSettings {
  std::string partition;            // empty: the cluster's default partition
  std::string account;              // empty: the user's default account
  std::string time_limit;           // sbatch --time ("30", "2:00:00", "1-0"); empty: partition's
  int cpus_per_task = 1;
  int array_throttle = 0;           // at most this many tasks of one array at once; 0: no limit
  std::filesystem::path results_dir;  // shared between the service and every compute node
  std::string porodem_binary;       // the binary tasks run; empty: this process's executable
  std::vector<std::string> extra_sbatch_args;  // e.g. "--qos=short", "--mem=2G"
  double poll_interval_s = 1.0;
  double command_timeout_s = 60.0;  // a Slurm command taking longer counts as failed
  // sbatch --signal=B:USR1@<this>: seconds before its time limit a task is told to write its
  // checkpoint and be requeued (docs/CLUSTER.md, "Checkpoints, time limits and preemption");
  // 0: no warning (a task at its limit then ends TIMEOUT and fails).
  int signal_grace_s = 120;

  // Every field of slurm_setting_fields() whose environment variable is set, over these
  // defaults. Throws std::invalid_argument for a bad value, naming the variable.
  static SlurmSettings from_environment(SlurmSettings defaults);
};

struct SlurmSettingField {
  std::string_view flag;  // without "--": "slurm-partition"
  std::string_view env;   // "PORODEM_SLURM_PARTITION"
  std::string_view help;
};
const std::vector<SlurmSettingField>& slurm_setting_fields();
bool is_slurm_setting_flag(std::string_view flag);
// Sets the field named by `flag` (as in the table), within its limits (cpus per task
// [1, 1024], throttle [0, 100000], signal grace [0, 65535] s, poll interval above 0). Throws std::invalid_argument
// for an unknown flag or a bad value.
void set_slurm_setting(SlurmSettings& s, std::string_view flag, const std::string& value);
// What no single setting can check: a signal grace that leaves a task too little of its
// time limit to get anywhere (it would be requeued at once, again and again). Throws
// std::invalid_argument naming both settings.
void check_slurm_settings(const SlurmSettings& s);
// An sbatch --time value in seconds ("30" minutes, "2:00:00", "1-12", "1-0:30:00");
// nullopt for "INFINITE", "UNLIMITED", empty or what it cannot read (sbatch judges those).
std::optional<long> slurm_time_limit_s(const std::string& time);
// The settings' lines for `porodem serve --help`.
std::string slurm_settings_help();

}  // namespace porodem
