#include "slurm_executor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

extern char** environ;

namespace porodem {
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------- processes

struct Pipe {
  int fd[2] = {-1, -1};
  Pipe() {
    if (pipe2(fd, O_CLOEXEC) != 0) throw std::system_error(errno, std::generic_category(), "pipe2");
  }
  ~Pipe() {
    for (int f : fd)
      if (f >= 0) close(f);
  }
  void close_end(int i) {
    if (fd[i] >= 0) close(fd[i]);
    fd[i] = -1;
  }
};

// ---------------------------------------------------------------- small files

std::optional<std::string> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Written beside and renamed, so that a reader never sees half a file.
void write_file_atomic(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw SlurmError("cannot write " + tmp.string());
    out << text;
    out.flush();
    if (!out) throw SlurmError("cannot write " + tmp.string());
  }
  fs::rename(tmp, p);
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!s.empty() && s.back() == sep) parts.emplace_back();
  return parts;
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  for (auto& l : split(s, '\n'))
    if (!trim(l).empty()) out.push_back(trim(l));
  return out;
}

// Quoted for bash: single quotes, with embedded ones closed and escaped.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

std::string last_lines(const std::string& text, std::size_t count, std::size_t max_chars) {
  std::vector<std::string> all = split(text, '\n');
  while (!all.empty() && trim(all.back()).empty()) all.pop_back();
  const std::size_t from = all.size() > count ? all.size() - count : 0;
  std::string out = join(std::vector<std::string>(all.begin() + static_cast<long>(from), all.end()), "\n");
  if (out.size() > max_chars) out = "..." + out.substr(out.size() - max_chars);
  return out;
}

std::string random_token() {
  std::random_device rd;
  std::mt19937_64 gen((static_cast<std::uint64_t>(rd()) << 32) ^ rd());
  static const char* digits = "0123456789abcdefghijklmnopqrstuvwxyz";
  std::string t;
  for (int i = 0; i < 8; ++i) t += digits[gen() % 36];
  return t;
}

std::string this_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("porodem") : p.string();
}

// "123_4" -> "123"
std::string array_of(const std::string& slurm_id) { return slurm_id.substr(0, slurm_id.find('_')); }

bool is_final_slurm_state(const std::string& s) {
  static const std::set<std::string> final = {
      "COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY",
      "BOOT_FAIL", "DEADLINE", "PREEMPTED", "SPECIAL_EXIT", "REVOKED"};
  return final.count(s) > 0;
}

bool is_pending_slurm_state(const std::string& s) {
  return s == "PENDING" || s == "REQUEUED" || s == "REQUEUE_HOLD" || s == "REQUEUE_FED" ||
         s == "RESV_DEL_HOLD" || s == "CONFIGURING";
}

// What a final Slurm state means to a user, beyond its name.
std::string explain_slurm_state(const std::string& state) {
  if (state == "TIMEOUT") return "the task ran past its time limit";
  if (state == "OUT_OF_MEMORY") return "the task ran out of memory";
  if (state == "NODE_FAIL") return "its node failed";
  if (state == "PREEMPTED") return "the task was preempted";
  if (state == "CANCELLED") return "cancelled on the cluster, not through the service";
  if (state == "BOOT_FAIL") return "its node failed to boot";
  if (state == "DEADLINE") return "the task missed its deadline";
  if (state == "COMPLETED") return "the task ended without leaving a result";
  return "";
}

std::string signal_text(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return "signal " + std::to_string(sig) + (abbrev ? std::string(" (SIG") + abbrev + ")" : "");
}

// "3:0" (sacct, scontrol) or a raw wait status "768" (squeue) -> "exit code 3" / "signal 9".
std::string describe_exit(const std::string& code) {
  int status = 0, sig = 0;
  if (code.empty()) return "";
  if (const auto colon = code.find(':'); colon != std::string::npos) {
    status = std::atoi(code.substr(0, colon).c_str());
    sig = std::atoi(code.substr(colon + 1).c_str());
  } else {
    const int raw = std::atoi(code.c_str());
    status = (raw >> 8) & 0xff;
    sig = raw & 0x7f;
  }
  if (sig != 0) return "killed by " + signal_text(sig);
  if (status != 0) return "exit code " + std::to_string(status);
  return "";
}

std::optional<JobProgress> parse_progress(const std::string& text) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) return std::nullopt;
  JobProgress p;
  p.fraction = j.value("fraction", 0.0);
  p.strain_percent = j.value("strain_percent", 0.0);
  p.stress_mpa = j.value("stress_mpa", 0.0);
  p.steps = j.value("steps", std::int64_t{0});
  p.steps_per_s = j.value("steps_per_s", 0.0);
  p.eta_s = j.value("eta_s", 0.0);
  return p;
}

// The last `bytes` of a file that may be long (a log).
std::optional<std::string> read_tail(const fs::path& p, std::size_t bytes) {
  std::ifstream in(p, std::ios::binary | std::ios::ate);
  if (!in) return std::nullopt;
  const auto size = static_cast<std::size_t>(in.tellg());
  const std::size_t from = size > bytes ? size - bytes : 0;
  in.seekg(static_cast<std::streamoff>(from));
  std::string text(size - from, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

// A log as a terminal shows it: of a line rewritten with carriage returns (the progress
// line of `porodem run`), only the last version.
std::string as_shown(const std::string& text) {
  std::string out;
  for (const auto& line : split(text, '\n')) {
    std::string shown = line;
    for (auto cr = shown.find_last_of('\r'); cr != std::string::npos; cr = shown.find_last_of('\r')) {
      const std::string after = shown.substr(cr + 1);
      if (!trim(after).empty()) {
        shown = after;
        break;
      }
      shown.erase(cr);
    }
    out += trim(shown).empty() ? "" : shown + "\n";
  }
  return out;
}

// The latest complete progress line `porodem run` wrote to stderr:
// "strain 0.01234 %  stress 2.345 MPa  12345 steps/s  ETA 12 s". The fraction is the
// strain over the run's maximum strain (a run that softens early ends sooner).
std::optional<JobProgress> progress_from_log(const std::string& tail, double max_strain_percent) {
  std::vector<std::string> records;
  for (const auto& line : split(tail, '\n'))
    for (const auto& r : split(line, '\r')) records.push_back(r);
  for (auto it = records.rbegin(); it != records.rend(); ++it) {
    const std::string r = trim(*it);
    if (r.rfind("strain ", 0) != 0 || !r.ends_with(" s")) continue;  // partly written
    JobProgress p;
    if (std::sscanf(r.c_str(), "strain %lf %% stress %lf MPa %lf steps/s ETA %lf s",
                    &p.strain_percent, &p.stress_mpa, &p.steps_per_s, &p.eta_s) != 4)
      continue;
    if (max_strain_percent > 0)
      p.fraction = std::clamp(p.strain_percent / max_strain_percent, 0.0, 1.0);
    return p;
  }
  return std::nullopt;
}

// The summary object `porodem run --json` printed: the whole output, or its last JSON line.
nlohmann::json parse_summary(const std::string& out) {
  auto j = nlohmann::json::parse(out, nullptr, false);
  if (j.is_object()) return j.contains("summary") && j["summary"].is_object() ? j["summary"] : j;
  auto ls = lines(out);
  for (auto it = ls.rbegin(); it != ls.rend(); ++it) {
    j = nlohmann::json::parse(*it, nullptr, false);
    if (j.is_object()) return j.contains("summary") && j["summary"].is_object() ? j["summary"] : j;
  }
  return nullptr;
}

}  // namespace

// ---------------------------------------------------------------- run_process

ProcessResult run_process(const std::vector<std::string>& argv, double timeout_s) {
  ProcessResult r;
  if (argv.empty()) return r;
  Pipe out, err;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out.fd[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err.fd[1], 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    r.err = argv[0] + ": " + std::strerror(rc);
    return r;
  }
  out.close_end(1);
  err.close_end(1);

  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000));
  std::array<pollfd, 2> fds = {pollfd{out.fd[0], POLLIN, 0}, pollfd{err.fd[0], POLLIN, 0}};
  std::array<std::string*, 2> sinks = {&r.out, &r.err};
  int open_fds = 2;
  char buf[8192];
  while (open_fds > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      r.timed_out = true;
      kill(pid, SIGKILL);
      break;
    }
    const int n = poll(fds.data(), fds.size(), static_cast<int>(std::min<long long>(left, 1000)));
    if (n < 0 && errno != EINTR) break;
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t got = read(fds[i].fd, buf, sizeof buf);
      if (got > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(got));
      } else if (got == 0 || errno != EINTR) {
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

// ---------------------------------------------------------------- settings

const std::vector<SlurmSettingField>& slurm_setting_fields() {
  static const std::vector<SlurmSettingField> fields = {
      {"slurm-partition", "PORODEM_SLURM_PARTITION", "sbatch --partition (default: the cluster's)"},
      {"slurm-account", "PORODEM_SLURM_ACCOUNT", "sbatch --account (default: the user's)"},
      {"slurm-time", "PORODEM_SLURM_TIME", "time limit per task, as sbatch --time (30, 2:00:00, 1-0)"},
      {"slurm-cpus-per-task", "PORODEM_SLURM_CPUS_PER_TASK", "CPUs per task (default 1)"},
      {"slurm-throttle", "PORODEM_SLURM_THROTTLE", "tasks of one array at once, %N (default 0: no limit)"},
      {"slurm-results", "PORODEM_SLURM_RESULTS", "folder shared with the nodes (default <data>/results/slurm)"},
      {"slurm-binary", "PORODEM_SLURM_BINARY", "the binary tasks run (default: this one)"},
      {"slurm-sbatch-args", "PORODEM_SLURM_SBATCH_ARGS", "more sbatch arguments, space-separated"},
      {"slurm-poll", "PORODEM_SLURM_POLL_S", "seconds between looks at the cluster (default 1)"},
  };
  return fields;
}

void set_slurm_setting(SlurmSettings& s, std::string_view flag, const std::string& value) {
  auto number = [&](double min) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != value.size() || v < min)
      throw std::invalid_argument("--" + std::string(flag) + ": expected a number of at least " +
                                  std::to_string(static_cast<int>(min)) + ", got \"" + value + "\"");
    return v;
  };
  auto integer = [&](int min) {
    const double v = number(min);
    if (v != static_cast<double>(static_cast<int>(v)))
      throw std::invalid_argument("--" + std::string(flag) + ": expected a whole number, got \"" +
                                  value + "\"");
    return static_cast<int>(v);
  };
  if (flag == "slurm-partition") s.partition = value;
  else if (flag == "slurm-account") s.account = value;
  else if (flag == "slurm-time") s.time_limit = value;
  else if (flag == "slurm-cpus-per-task") s.cpus_per_task = integer(1);
  else if (flag == "slurm-throttle") s.array_throttle = integer(0);
  else if (flag == "slurm-results") s.results_dir = value;
  else if (flag == "slurm-binary") s.porodem_binary = value;
  else if (flag == "slurm-sbatch-args") {
    s.extra_sbatch_args.clear();
    std::istringstream in(value);
    for (std::string a; in >> a;) s.extra_sbatch_args.push_back(a);
  } else if (flag == "slurm-poll") {
    s.poll_interval_s = number(0);
    if (s.poll_interval_s <= 0) throw std::invalid_argument("--slurm-poll: above 0");
  } else {
    throw std::invalid_argument("unknown Slurm setting --" + std::string(flag));
  }
}

bool is_slurm_setting_flag(std::string_view flag) {
  const auto& f = slurm_setting_fields();
  return std::any_of(f.begin(), f.end(), [&](const SlurmSettingField& x) { return x.flag == flag; });
}

SlurmSettings slurm_settings_for_serve(const std::map<std::string, std::string>& flags,
                                       const std::string& data_dir) {
  SlurmSettings s;
  s.results_dir = fs::path(data_dir) / "results" / "slurm";
  s = SlurmSettings::from_environment(s);
  for (const auto& [name, value] : flags)
    if (is_slurm_setting_flag(name)) set_slurm_setting(s, name, value);
  return s;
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

std::string_view to_string(SlurmTaskState::Phase phase) {
  switch (phase) {
    case SlurmTaskState::Phase::pending: return "pending";
    case SlurmTaskState::Phase::running: return "running";
    case SlurmTaskState::Phase::succeeded: return "succeeded";
    case SlurmTaskState::Phase::failed: return "failed";
    case SlurmTaskState::Phase::cancelled: return "cancelled";
    case SlurmTaskState::Phase::unknown: return "unknown";
  }
  return "unknown";
}

// ---------------------------------------------------------------- SlurmCluster

SlurmCluster::SlurmCluster(SlurmSettings settings) : settings_(std::move(settings)) {
  if (settings_.results_dir.empty()) throw std::invalid_argument("Slurm executor: no results folder");
  fs::create_directories(settings_.results_dir);
  settings_.results_dir = fs::canonical(settings_.results_dir);
  if (settings_.porodem_binary.empty()) settings_.porodem_binary = this_executable();
}

fs::path SlurmCluster::job_dir(std::int64_t job_id) const {
  return settings_.results_dir / ("job-" + std::to_string(job_id));
}

fs::path SlurmCluster::result_path(std::int64_t job_id) const {
  return job_dir(job_id) / "result.h5";
}

std::vector<std::string> SlurmCluster::submit(const std::vector<SlurmJob>& jobs,
                                              const std::string& label) {
  if (jobs.empty()) return {};
  const std::string token = random_token();
  const fs::path batch = settings_.results_dir / "batches" / token;
  fs::create_directories(batch);

  std::string index;
  for (const auto& job : jobs) {
    const fs::path dir = job_dir(job.job_id);
    // A job submitted again (after a failed sbatch, or a folder left by another database)
    // starts from an empty folder, so that nothing of an older run can be taken for its own.
    fs::remove_all(dir);
    fs::create_directories(dir);
    write_file_atomic(dir / "params.json", job.params.dump(2) + "\n");
    write_file_atomic(dir / "kind", std::string(to_string(job.kind)) + "\n");
    write_file_atomic(dir / "batch", token + "\n");
    index += std::to_string(job.job_id) + "\n";
  }
  write_file_atomic(batch / "jobs.txt", index);

  // The task: look up its job, record where it runs, run porodem, record how it ended.
  // Its own files are what the service trusts first; Slurm's states fill in what a task
  // killed from outside could not write.
  std::ostringstream script;
  script << "#!/bin/bash\n"
         << "# One task of a PoroDEM job array (written by the service's Slurm executor).\n"
         << "set -u\n"
         << "job=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << shell_quote((batch / "jobs.txt").string()) << ")\n"
         << "[ -n \"$job\" ] || { echo \"no job for task $SLURM_ARRAY_TASK_ID\" >&2; exit 2; }\n"
         << "cd " << shell_quote(settings_.results_dir.string()) << "/job-\"$job\" || exit 2\n"
         << "rm -f exit summary.json progress.json\n"
         << "echo \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID} ${SLURM_JOB_ID} $(hostname) $$\" > started.tmp"
         << " && mv -f started.tmp started\n"
         << "export OMP_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n"
         << "bin=" << shell_quote(settings_.porodem_binary) << "\n"
         << "if [ \"$(cat kind)\" = permeability ]; then\n"
         << "  \"$bin\" permeability --params params.json --json > summary.json.tmp 2> task.log\n"
         << "else\n"
         << "  progress=()\n"
         << "  \"$bin\" run --help 2>&1 | grep -q -- --progress-file && progress=(--progress-file progress.json)\n"
         << "  \"$bin\" run --params params.json --out result.h5 --json \"${progress[@]}\""
         << " > summary.json.tmp 2> task.log\n"
         << "fi\n"
         << "rc=$?\n"
         << "[ $rc -eq 0 ] && mv -f summary.json.tmp summary.json\n"
         << "echo $rc > exit.tmp && mv -f exit.tmp exit\n"
         << "exit $rc\n";
  write_file_atomic(batch / "task.sh", script.str());
  fs::permissions(batch / "task.sh", fs::perms::owner_all | fs::perms::group_read |
                                         fs::perms::group_exec | fs::perms::others_read |
                                         fs::perms::others_exec);

  std::string array = "--array=0-" + std::to_string(jobs.size() - 1);
  if (settings_.array_throttle > 0) array += "%" + std::to_string(settings_.array_throttle);
  std::vector<std::string> argv = {
      "sbatch", "--parsable", array, "--job-name=porodem-" + label + "-" + token,
      "--cpus-per-task=" + std::to_string(settings_.cpus_per_task),
      "--output=" + (batch / "task-%a.out").string(), "--chdir=" + settings_.results_dir.string()};
  if (!settings_.partition.empty()) argv.push_back("--partition=" + settings_.partition);
  if (!settings_.account.empty()) argv.push_back("--account=" + settings_.account);
  if (!settings_.time_limit.empty()) argv.push_back("--time=" + settings_.time_limit);
  argv.insert(argv.end(), settings_.extra_sbatch_args.begin(), settings_.extra_sbatch_args.end());
  argv.push_back((batch / "task.sh").string());

  const ProcessResult r = run_process(argv, settings_.command_timeout_s);
  const std::string array_id = trim(split(trim(r.out), ';').empty() ? "" : split(trim(r.out), ';')[0]);
  if (r.exit_status != 0 || array_id.empty() ||
      array_id.find_first_not_of("0123456789") != std::string::npos) {
    const std::string message = trim(r.err.empty() ? r.out : r.err);
    const bool unreachable = r.timed_out || message.find("Unable to contact") != std::string::npos ||
                             message.find("Socket timed out") != std::string::npos ||
                             message.find("temporarily unavailable") != std::string::npos ||
                             message.find("connect failure") != std::string::npos;
    throw SlurmError("sbatch failed" + std::string(r.timed_out ? " (timed out)" : "") + ": " + message,
                     unreachable);
  }
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    ids.push_back(array_id + "_" + std::to_string(i));
    write_file_atomic(job_dir(jobs[i].job_id) / "slurm_id", ids.back() + "\n");
  }
  return ids;
}

std::map<std::string, SlurmCluster::ClusterRow> SlurmCluster::query_cluster(
    const std::vector<std::string>& slurm_ids, const std::map<std::string, std::string>& raw_ids) {
  std::map<std::string, ClusterRow> rows;
  if (slurm_ids.empty()) return rows;
  std::set<std::string> arrays;
  for (const auto& id : slurm_ids) arrays.insert(array_of(id));

  // squeue: every task of these arrays, finished ones included while the controller keeps
  // them (MinJobAge). An array it no longer knows makes it fail only when it knows none.
  const ProcessResult q = run_process(
      {"squeue", "--noheader", "--array", "--states=all",
       "--jobs=" + join(std::vector<std::string>(arrays.begin(), arrays.end()), ","),
       "--Format=JobArrayID:|,State:|,Reason:|,JobID:|,exit_code:|"},
      settings_.command_timeout_s);
  if (q.exit_status != 0 && q.err.find("Invalid job id") == std::string::npos)
    throw SlurmError("squeue failed: " + trim(q.err));
  for (const auto& line : lines(q.out)) {
    const auto f = split(line, '|');
    if (f.size() < 5) continue;
    rows[trim(f[0])] = ClusterRow{trim(f[1]), trim(f[2]), trim(f[3]), trim(f[4])};
  }

  std::vector<std::string> missing;
  for (const auto& id : slurm_ids)
    if (!rows.count(id)) missing.push_back(id);
  if (missing.empty()) return rows;

  // Forgotten by the controller: accounting (slurmdbd) knows array task ids ...
  const ProcessResult a = run_process(
      {"sacct", "--noheader", "--parsable2", "--allocations", "--format=JobID,State,ExitCode,Reason",
       "--jobs=" + join(missing, ",")},
      settings_.command_timeout_s);
  if (a.exit_status == 0) {
    for (const auto& line : lines(a.out)) {
      const auto f = split(line, '|');
      if (f.size() < 3) continue;
      // "CANCELLED by 0" -> "CANCELLED"
      const std::string state = trim(f[1]).substr(0, trim(f[1]).find(' '));
      rows[trim(f[0])] = ClusterRow{state, f.size() > 3 ? trim(f[3]) : "", "", trim(f[2])};
    }
    return rows;
  }
  // ... and without slurmdbd, the job completion file (jobcomp/filetxt) knows raw job ids.
  std::map<std::string, std::string> by_raw;
  for (const auto& id : missing)
    if (auto it = raw_ids.find(id); it != raw_ids.end() && !it->second.empty()) by_raw[it->second] = id;
  if (by_raw.empty()) return rows;
  std::vector<std::string> raws;
  for (const auto& [raw, id] : by_raw) raws.push_back(raw);
  const ProcessResult c = run_process(
      {"sacct", "--completion", "--noheader", "--parsable2", "--format=JobID,State,ExitCode",
       "--jobs=" + join(raws, ",")},
      settings_.command_timeout_s);
  if (c.exit_status != 0) return rows;
  for (const auto& line : lines(c.out)) {
    const auto f = split(line, '|');
    if (f.size() < 3) continue;
    if (auto it = by_raw.find(trim(f[0])); it != by_raw.end())
      rows[it->second] = ClusterRow{trim(f[1]).substr(0, trim(f[1]).find(' ')), "", trim(f[0]), trim(f[2])};
  }
  return rows;
}

std::string SlurmCluster::log_tail(std::int64_t job_id, const std::string& slurm_id) const {
  std::string tail;
  if (auto log = read_tail(job_dir(job_id) / "task.log", 64 * 1024); log && !trim(as_shown(*log)).empty())
    tail = last_lines(as_shown(*log), 20, 2000);
  // The batch output holds what went wrong before porodem ran (and Slurm's own messages,
  // such as "DUE TO TIME LIMIT").
  if (auto token = read_file(job_dir(job_id) / "batch")) {
    const std::string index = slurm_id.substr(slurm_id.find('_') + 1);
    const fs::path out =
        settings_.results_dir / "batches" / trim(*token) / ("task-" + index + ".out");
    if (auto text = read_tail(out, 16 * 1024); text && !trim(*text).empty())
      tail += (tail.empty() ? "" : "\n") + last_lines(as_shown(*text), 10, 1000);
  }
  return tail;
}

SlurmTaskState SlurmCluster::from_files(std::int64_t job_id, const std::string& slurm_id) {
  SlurmTaskState s;
  const fs::path dir = job_dir(job_id);
  s.result_path = result_path(job_id).string();
  if (auto p = read_file(dir / "progress.json")) {
    s.progress = parse_progress(*p);
  } else if (auto tail = read_tail(dir / "task.log", 4096)) {
    double max_strain = 0;
    if (auto params = read_file(dir / "params.json")) {
      const auto j = nlohmann::json::parse(*params, nullptr, false);
      if (j.is_object()) max_strain = j.value("max_strain_percent", 0.0);
    }
    s.progress = progress_from_log(*tail, max_strain);
  }
  const auto exit_text = read_file(dir / "exit");
  if (!exit_text) return s;
  const int rc = std::atoi(trim(*exit_text).c_str());
  if (rc == 0) {
    const auto out = read_file(dir / "summary.json");
    nlohmann::json summary = out ? parse_summary(*out) : nlohmann::json();
    const auto kind = read_file(dir / "kind");
    const bool writes_file = !kind || trim(*kind) != "permeability";
    if (!writes_file) s.result_path.clear();
    if (summary.is_object() && (!writes_file || fs::exists(result_path(job_id)))) {
      s.phase = SlurmTaskState::Phase::succeeded;
      s.summary = std::move(summary);
      return s;
    }
    s.phase = SlurmTaskState::Phase::failed;
    s.error = "porodem run ended without a summary or result file";
  } else {
    s.phase = SlurmTaskState::Phase::failed;
    s.error = "porodem run " + (rc > 128 ? "was killed by " + signal_text(rc - 128)
                                         : "exited with status " + std::to_string(rc));
  }
  s.error += " (Slurm task " + slurm_id + ")";
  if (auto tail = log_tail(job_id, slurm_id); !tail.empty()) s.error += ":\n" + tail;
  return s;
}

std::map<std::int64_t, SlurmTaskState> SlurmCluster::observe(
    const std::map<std::int64_t, std::string>& slurm_ids) {
  std::map<std::int64_t, SlurmTaskState> states;
  std::vector<std::string> ask;
  std::map<std::string, std::string> raw_ids;
  for (const auto& [job, id] : slurm_ids) {
    SlurmTaskState s = from_files(job, id);
    if (s.phase == SlurmTaskState::Phase::succeeded || s.phase == SlurmTaskState::Phase::failed) {
      waiting_for_files_.erase(job);
      states[job] = std::move(s);
      continue;
    }
    if (auto started = read_file(job_dir(job) / "started")) {
      std::istringstream in(*started);
      std::string array_task, raw;
      in >> array_task >> raw;
      raw_ids[id] = raw;
    }
    states[job] = std::move(s);
    ask.push_back(id);
  }
  if (ask.empty()) return states;

  const auto rows = query_cluster(ask, raw_ids);
  for (const auto& [job, id] : slurm_ids) {
    SlurmTaskState& s = states[job];
    if (s.phase != SlurmTaskState::Phase::unknown) continue;
    const auto row = rows.find(id);
    if (row == rows.end()) continue;  // unknown: the caller decides how long to wait
    s.slurm_state = row->second.state;
    if (is_pending_slurm_state(s.slurm_state)) {
      s.phase = SlurmTaskState::Phase::pending;
    } else if (!is_final_slurm_state(s.slurm_state)) {
      s.phase = SlurmTaskState::Phase::running;
    } else if (++waiting_for_files_[job] <= 3 && s.slurm_state == "COMPLETED") {
      // Ended cleanly by Slurm's account, but the exit file is not visible yet: report
      // running until it is (or until three polls have passed).
      s.phase = SlurmTaskState::Phase::running;
    } else {
      waiting_for_files_.erase(job);
      s.phase = s.slurm_state == "CANCELLED" ? SlurmTaskState::Phase::cancelled
                                             : SlurmTaskState::Phase::failed;
      std::string why = "Slurm task " + id + " ended " + s.slurm_state;
      if (auto what = describe_exit(row->second.exit_code); !what.empty()) why += ", " + what;
      if (auto meaning = explain_slurm_state(s.slurm_state); !meaning.empty()) why += ": " + meaning;
      const std::string& reason = row->second.reason;
      // Slurm gives a batch script killed by a signal the reason JobLaunchFailure even when
      // it ran for hours; the started file says whether it did.
      const bool launched = fs::exists(job_dir(job) / "started");
      if (!reason.empty() && reason != "None" && reason != "NonZeroExitCode" &&
          !(launched && reason == "JobLaunchFailure"))
        why += " (reason " + reason + ")";
      if (auto tail = log_tail(job, id); !tail.empty()) why += ":\n" + tail;
      s.error = why;
    }
  }
  return states;
}

void SlurmCluster::cancel(const std::vector<std::string>& slurm_ids) {
  if (slurm_ids.empty()) return;
  std::vector<std::string> argv = {"scancel"};
  argv.insert(argv.end(), slurm_ids.begin(), slurm_ids.end());
  const ProcessResult r = run_process(argv, settings_.command_timeout_s);
  // scancel reports a task that has already ended as an error; that is not one here.
  if (r.exit_status != 0 && r.err.find("already completing or completed") == std::string::npos &&
      r.err.find("Invalid job id") == std::string::npos)
    throw SlurmError("scancel failed: " + trim(r.err));
}

std::optional<std::string> SlurmCluster::recover_slurm_id(std::int64_t job_id,
                                                          const nlohmann::json& params) {
  const fs::path dir = job_dir(job_id);
  const auto stored = read_file(dir / "params.json");
  if (!stored || nlohmann::json::parse(*stored, nullptr, false) != params) return std::nullopt;
  if (auto id = read_file(dir / "slurm_id"); id && !trim(*id).empty()) return trim(*id);
  if (auto started = read_file(dir / "started")) {
    std::istringstream in(*started);
    std::string id;
    if (in >> id) return id;
  }
  // Stopped between sbatch and writing slurm_id: the array carries the batch token in its
  // name, and its index file gives the task.
  const auto token = read_file(dir / "batch");
  if (!token) return std::nullopt;
  const auto index = read_file(settings_.results_dir / "batches" / trim(*token) / "jobs.txt");
  if (!index) return std::nullopt;
  const auto ids = lines(*index);
  const auto at = std::find(ids.begin(), ids.end(), std::to_string(job_id));
  if (at == ids.end()) return std::nullopt;
  const ProcessResult q = run_process(
      {"squeue", "--noheader", "--states=all", "--format=%F|%j"}, settings_.command_timeout_s);
  for (const auto& line : lines(q.out)) {
    const auto f = split(line, '|');
    if (f.size() == 2 && trim(f[1]).size() > trim(*token).size() &&
        trim(f[1]).ends_with("-" + trim(*token)))
      return trim(f[0]) + "_" + std::to_string(at - ids.begin());
  }
  return std::nullopt;
}

// ---------------------------------------------------------------- SlurmExecutor

namespace {
// A batch is sent once no job has been added for this long, so that the jobs of a study
// (submitted one after another in a tight loop) become one array.
constexpr auto kBatchQuiet = std::chrono::milliseconds(300);
// Polls without any record of a task before it counts as lost.
constexpr int kUnknownPolls = 10;
// sbatch tries while the controller cannot be reached, 1, 2, 4 ... 60 s apart (about 5
// minutes in all, a controller's restart or fail-over); a refusal fails the jobs at once.
constexpr int kSubmitTries = 9;
// Slurm refuses arrays above MaxArraySize (1001 by default): a restart that hands back
// thousands of queued jobs submits them as several arrays.
constexpr std::size_t kMaxArrayTasks = 1000;

void log_line(const std::string& text) { std::fprintf(stderr, "slurm executor: %s\n", text.c_str()); }

Progress to_progress(const JobProgress& p) {
  Progress out;
  out.fraction = p.fraction;
  out.strain = p.strain_percent / 100.0;
  out.stress = p.stress_mpa * 1e6;
  out.steps = p.steps;
  out.steps_per_s = p.steps_per_s;
  out.eta_s = p.eta_s;
  return out;
}
}  // namespace

SlurmExecutor::SlurmExecutor(SlurmSettings settings) : cluster_(std::move(settings)) {}

SlurmExecutor::~SlurmExecutor() { stop(); }

void SlurmExecutor::start(ExecutionListener& listener) {
  std::lock_guard lock(mutex_);
  if (thread_.joinable()) return;
  listener_ = &listener;
  stopping_ = false;
  thread_ = std::thread([this] { loop(); });
}

void SlurmExecutor::submit(JobSpec job) {
  {
    std::lock_guard lock(mutex_);
    Task t;
    t.params_json = to_json(job.params);
    t.spec = std::move(job);
    const std::int64_t id = t.spec.id;
    tasks_[id] = std::move(t);
    last_submit_ = std::chrono::steady_clock::now();
  }
  wake_.notify_all();
}

bool SlurmExecutor::cancel(std::int64_t id) {
  std::string slurm_id;
  {
    std::lock_guard lock(mutex_);
    auto it = tasks_.find(id);
    if (it == tasks_.end()) return false;
    if (it->second.stage == Stage::waiting) {
      tasks_.erase(it);
      return true;
    }
    it->second.cancel_requested = true;
    slurm_id = it->second.slurm_id;  // empty while sbatch runs: it is cancelled right after
  }
  if (!slurm_id.empty()) {
    try {
      cluster_.cancel({slurm_id});
    } catch (const SlurmError& e) {
      log_line(e.what());
    }
  }
  wake_.notify_all();
  return true;
}

void SlurmExecutor::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  // Tasks on the cluster go on; jobs not yet submitted stay queued in the store. The next
  // start hands all of them back, and submit() tells the two apart.
  tasks_.clear();
}

std::size_t SlurmExecutor::queued() const {
  std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(std::count_if(tasks_.begin(), tasks_.end(), [](const auto& t) {
    return t.second.stage != Stage::running;
  }));
}

std::size_t SlurmExecutor::running() const {
  std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(std::count_if(tasks_.begin(), tasks_.end(), [](const auto& t) {
    return t.second.stage == Stage::running;
  }));
}

std::size_t SlurmExecutor::workers() const {
  return static_cast<std::size_t>(cluster_.settings().array_throttle);
}

std::string SlurmExecutor::slurm_id(std::int64_t id) const {
  std::lock_guard lock(mutex_);
  auto it = tasks_.find(id);
  return it == tasks_.end() ? std::string() : it->second.slurm_id;
}

void SlurmExecutor::loop() {
  const auto poll = std::chrono::milliseconds(
      static_cast<long long>(cluster_.settings().poll_interval_s * 1000));
  auto next_poll = std::chrono::steady_clock::now();
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      for (;;) {
        if (stopping_) return;
        const auto now = std::chrono::steady_clock::now();
        const bool waiting = std::any_of(tasks_.begin(), tasks_.end(), [](const auto& t) {
          return t.second.stage == Stage::waiting;
        });
        const auto submit_at = std::max(last_submit_ + kBatchQuiet, retry_submit_at_);
        if (waiting && now >= submit_at) break;
        if (now >= next_poll) break;
        auto until = next_poll;
        if (waiting) until = std::min(until, submit_at);
        wake_.wait_until(lock, until);
      }
    }
    submit_waiting();
    if (std::chrono::steady_clock::now() >= next_poll) {
      poll_cluster();
      next_poll = std::chrono::steady_clock::now() + poll;
    }
  }
}

void SlurmExecutor::submit_waiting() {
  std::vector<JobSpec> specs;
  std::vector<nlohmann::json> params;
  {
    std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_submit_ < kBatchQuiet || now < retry_submit_at_) return;
    for (auto& [id, t] : tasks_) {
      if (t.stage != Stage::waiting) continue;
      t.stage = Stage::submitting;
      specs.push_back(t.spec);
      params.push_back(t.params_json);
    }
  }
  if (specs.empty()) return;

  // Submitted by an earlier run of the service: follow that task rather than submit again.
  std::vector<SlurmJob> fresh;
  std::map<std::int64_t, std::string> ids;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    std::optional<std::string> known;
    try {
      known = cluster_.recover_slurm_id(specs[i].id, params[i]);
    } catch (const std::exception& e) {
      log_line("looking for job " + std::to_string(specs[i].id) + " on the cluster: " + e.what());
    }
    if (known) {
      ids[specs[i].id] = *known;
      log_line("job " + std::to_string(specs[i].id) + " re-attached to Slurm task " + *known);
    } else {
      fresh.push_back(SlurmJob{specs[i].id, specs[i].kind, params[i]});
    }
  }
  std::string error;
  bool transient = false;
  for (std::size_t from = 0; from < fresh.size(); from += kMaxArrayTasks) {
    const std::vector<SlurmJob> chunk(
        fresh.begin() + static_cast<long>(from),
        fresh.begin() + static_cast<long>(std::min(fresh.size(), from + kMaxArrayTasks)));
    try {
      const auto label = chunk.size() == 1 ? "job" + std::to_string(chunk[0].job_id)
                                           : "batch" + std::to_string(chunk[0].job_id);
      const auto new_ids = cluster_.submit(chunk, label);
      for (std::size_t i = 0; i < chunk.size(); ++i) ids[chunk[i].job_id] = new_ids[i];
    } catch (const SlurmError& e) {
      error = e.what();
      transient = e.transient();
      log_line(error);
    } catch (const std::exception& e) {
      error = e.what();
      log_line(error);
    }
  }

  std::vector<std::string> to_cancel;
  std::vector<std::pair<std::int64_t, std::string>> failed;
  {
    std::lock_guard lock(mutex_);
    for (const auto& spec : specs) {
      auto it = tasks_.find(spec.id);
      if (it == tasks_.end()) continue;
      Task& t = it->second;
      if (auto id = ids.find(spec.id); id != ids.end()) {
        t.stage = Stage::submitted;
        t.slurm_id = id->second;
        t.polls_unknown = 0;
        if (t.cancel_requested) to_cancel.push_back(t.slurm_id);
      } else if (t.cancel_requested) {
        tasks_.erase(it);
      } else if (transient && ++t.submit_failures < kSubmitTries) {
        t.stage = Stage::waiting;
        retry_submit_at_ = std::chrono::steady_clock::now() +
                           std::chrono::seconds(std::min(60, 1 << (t.submit_failures - 1)));
      } else {
        failed.emplace_back(spec.id, "could not submit to Slurm: " + error);
        tasks_.erase(it);
      }
    }
  }
  if (!to_cancel.empty()) {
    try {
      cluster_.cancel(to_cancel);
    } catch (const SlurmError& e) {
      log_line(e.what());
    }
  }
  for (const auto& [id, why] : failed) {
    JobSpec spec;
    for (const auto& s : specs)
      if (s.id == id) spec = s;
    spec.result_path.clear();
    if (listener_->on_start(spec)) listener_->on_failure(id, why);
  }
}

bool SlurmExecutor::ensure_started(std::int64_t id) {
  JobSpec spec;
  {
    std::lock_guard lock(mutex_);
    auto it = tasks_.find(id);
    if (it == tasks_.end()) return false;
    if (it->second.stage == Stage::running) return true;
    spec = it->second.spec;
  }
  spec.result_path = spec.kind == JobKind::tension ? cluster_.result_path(id).string() : "";
  const bool wanted = listener_->on_start(spec);
  std::lock_guard lock(mutex_);
  if (auto it = tasks_.find(id); it != tasks_.end() && wanted) it->second.stage = Stage::running;
  return wanted;
}

void SlurmExecutor::poll_cluster() {
  std::map<std::int64_t, std::string> ids;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, t] : tasks_)
      if (t.stage == Stage::submitted || t.stage == Stage::running) ids[id] = t.slurm_id;
  }
  if (ids.empty()) return;
  std::map<std::int64_t, SlurmTaskState> states;
  try {
    states = cluster_.observe(ids);
  } catch (const std::exception& e) {
    log_line(std::string("cannot read the cluster's state: ") + e.what());
    return;
  }
  using Phase = SlurmTaskState::Phase;
  for (auto& [id, s] : states) {
    bool cancel_requested = false;
    {
      std::lock_guard lock(mutex_);
      auto it = tasks_.find(id);
      if (it == tasks_.end()) continue;
      cancel_requested = it->second.cancel_requested;
      it->second.polls_unknown = s.phase == Phase::unknown ? it->second.polls_unknown + 1 : 0;
      if (s.phase == Phase::unknown && it->second.polls_unknown < kUnknownPolls) continue;
    }
    auto forget = [&] {
      std::lock_guard lock(mutex_);
      tasks_.erase(id);
    };
    switch (s.phase) {
      case Phase::pending:
        break;
      case Phase::running:
        if (!ensure_started(id)) {
          // Cancelled while it waited on the cluster, before the service saw it start.
          try {
            cluster_.cancel({ids[id]});
          } catch (const SlurmError& e) {
            log_line(e.what());
          }
          forget();
        } else if (s.progress) {
          listener_->on_progress(id, to_progress(*s.progress));
        }
        break;
      case Phase::succeeded:
        if (ensure_started(id)) listener_->on_success(id, s.summary);
        forget();
        break;
      case Phase::cancelled:
      case Phase::failed:
        if (cancel_requested) {
          listener_->on_cancelled(id);
        } else if (ensure_started(id)) {
          listener_->on_failure(id, s.error);
        }
        forget();
        break;
      case Phase::unknown: {
        if (cancel_requested) {
          listener_->on_cancelled(id);
          forget();
          break;
        }
        const bool started = fs::exists(cluster_.job_dir(id) / "started");
        if (!started) {
          // Never ran and the cluster has no record (lost while the service was down):
          // submitting it again duplicates nothing.
          log_line("Slurm task " + ids[id] + " of job " + std::to_string(id) +
                   " is unknown to the cluster and never started: submitting it again");
          std::lock_guard lock(mutex_);
          if (auto it = tasks_.find(id); it != tasks_.end()) {
            it->second.stage = Stage::waiting;
            it->second.slurm_id.clear();
            it->second.polls_unknown = 0;
            fs::remove(cluster_.job_dir(id) / "slurm_id");
            last_submit_ = std::chrono::steady_clock::now() - kBatchQuiet;
          }
          break;
        }
        if (ensure_started(id))
          listener_->on_failure(id, "Slurm task " + ids[id] +
                                        " started but the cluster has no record of how it ended");
        forget();
        break;
      }
    }
  }
}

}  // namespace porodem
