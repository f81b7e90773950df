// `porodem serve`: the job service. The SQLite store and result files under --data, a pool
// of --workers worker threads, the REST API and the web front end over HTTP.
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <pthread.h>

#include "api/api.hpp"
#include "cli/commands.hpp"
#include "cli/parameter_flags.hpp"
#include "http/http_server.hpp"
#include "http/site_handler.hpp"
#include "jobs/calibration/calibration_service.hpp"
#include "jobs/execution/local_executor.hpp"
#include "jobs/execution/slurm_executor.hpp"
#include "jobs/execution/slurm_settings.hpp"
#include "jobs/execution/solver_runner.hpp"
#include "solver/simulation.hpp"

#ifndef PORODEM_WEB_DIR
#define PORODEM_WEB_DIR ""
#endif

namespace porodem::cli {
namespace {

const char* kServeUsage = R"(usage: porodem serve [--host H] [--port N] [--data DIR] [--workers N] [--token T] [--web DIR]

  --host H      address to listen on (env PORODEM_HOST, default 127.0.0.1). Any address
                other than loopback needs --token: the service refuses to start without it.
  --port N      TCP port (env PORODEM_PORT, default 8080; 0 = any free port, printed)
  --data DIR    SQLite database and result files (env PORODEM_DATA, default ./data)
  --workers N   jobs run at once (env PORODEM_WORKERS, default: the number of cores)
  --token T     bearer token required by every POST and DELETE (env PORODEM_TOKEN)
  --web DIR     the web front end's files (env PORODEM_WEB, default the built bundle)
  --allowed-host NAMES  comma-separated host names the service answers to besides loopback
                addresses, localhost and --host (env PORODEM_ALLOWED_HOSTS; "*": any).
                Requests naming another Host are refused (DNS rebinding).
  --time-limit S  wall-time limit of a job that sets no time_limit_s, in seconds (env
                PORODEM_TIME_LIMIT; default: from the job's estimated step count, at least
                10 min); a run past it fails with error_code time_limit
  --checkpoint-interval S  wall seconds between two checkpoints of a running tension job
                that sets no checkpoint_interval_s (env PORODEM_CHECKPOINT_INTERVAL, default
                60; 0: only when interrupted). A job interrupted by a kill, a crash or a stop
                resumes from its latest checkpoint; checkpoints never take more than 2 % of
                a run's wall time whatever the interval
  --stall-after S  a running job whose progress has not moved for S seconds is shown as
                stalled (env PORODEM_STALL_AFTER, default 300)
  --min-free-mb N  below N MB free on the data folder new jobs are refused with 507 (env
                PORODEM_MIN_FREE_MB, default 256)
  --retention-days N  purge the result files (HDF5, XDMF) of jobs finished more than N days
                ago, checked at start and hourly (env PORODEM_RETENTION_DAYS; 0 or absent:
                keep forever); the jobs and their summaries stay, marked purged
  --executor E  local (worker threads, default) or slurm (env PORODEM_EXECUTOR); with slurm
                (see docs/CLUSTER.md):
)";

const char* kServeUsageEnd = R"(
Stops on SIGINT or SIGTERM: running jobs are interrupted (each writes a checkpoint first)
and resume on the next start.
)";

std::string setting(const std::map<std::string, std::string>& flags, const std::string& name,
                    const char* env, const std::string& fallback) {
  if (auto it = flags.find(name); it != flags.end()) return it->second;
  if (const char* v = std::getenv(env); v && *v) return v;
  return fallback;
}

long whole_number(const std::string& text, const char* what, long lo, long hi) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < lo || v > hi)
    throw UsageError(std::string(what) + " must be a whole number in [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "], got \"" + text + "\"");
  return v;
}

double seconds(const std::string& text, const char* what, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= lo && v <= hi))
    throw UsageError(std::string(what) + " must be a number of seconds in [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "], got \"" + text + "\"");
  return v;
}

// What `serve` was asked for: flags, then the environment, then the defaults.
struct ServeSettings {
  std::map<std::string, std::string> flags;  // as given (the Slurm settings are read from them)
  unsigned cores = 1;
  std::string host, data, token, web, executor_kind;
  unsigned short port = 8080;
  std::size_t workers = 1;
  api::SiteGuard site;
};

// The flags by name; nullopt when --help was asked (and printed).
std::optional<std::map<std::string, std::string>> parse_flags(const Args& args) {
  static const std::set<std::string> known = {
      "host", "port", "data", "workers", "token", "web", "allowed-host", "time-limit", "checkpoint-interval",
      "stall-after", "min-free-mb", "retention-days", "executor"};
  std::map<std::string, std::string> flags;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << kServeUsage << slurm_settings_help() << kServeUsageEnd;
      return std::nullopt;
    }
    if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument \"" + a + "\"");
    std::string name = a.substr(2), value;
    if (auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    } else {
      if (i + 1 >= args.size()) throw UsageError("flag --" + name + " needs a value");
      value = args[++i];
    }
    if (!known.count(name) && !is_slurm_setting_flag(name)) throw UsageError("unknown flag --" + name + " (see porodem serve --help)");
    flags[name] = value;
  }
  return flags;
}

ServeSettings read_settings(std::map<std::string, std::string> flags) {
  ServeSettings s;
  s.flags = std::move(flags);
  s.cores = std::max(1u, std::thread::hardware_concurrency());
  s.host = setting(s.flags, "host", "PORODEM_HOST", "127.0.0.1");
  if (s.host == "localhost") s.host = "127.0.0.1";
  s.port = static_cast<unsigned short>(
      whole_number(setting(s.flags, "port", "PORODEM_PORT", "8080"), "--port", 0, 65535));
  s.data = setting(s.flags, "data", "PORODEM_DATA", "./data");
  s.workers = static_cast<std::size_t>(whole_number(
      setting(s.flags, "workers", "PORODEM_WORKERS", std::to_string(s.cores)), "--workers", 1, 1024));
  s.token = setting(s.flags, "token", "PORODEM_TOKEN", "");
  s.web = setting(s.flags, "web", "PORODEM_WEB", PORODEM_WEB_DIR);
  s.site.bound_host = s.host;
  std::istringstream names(setting(s.flags, "allowed-host", "PORODEM_ALLOWED_HOSTS", ""));
  for (std::string name; std::getline(names, name, ',');)
    if (!name.empty()) s.site.allowed_hosts.push_back(name);
  s.executor_kind = setting(s.flags, "executor", "PORODEM_EXECUTOR", "local");
  if (s.executor_kind != "local" && s.executor_kind != "slurm")
    throw UsageError("--executor must be local or slurm, got \"" + s.executor_kind + "\"");
  if (!api::is_loopback_address(s.host) && s.token.empty())
    throw UsageError("refusing to listen on " + s.host +
                     " without --token: jobs could be submitted and cancelled by anyone on "
                     "the network (set --token or PORODEM_TOKEN)");
  return s;
}

ServiceOptions read_service_options(const ServeSettings& s) {
  ServiceOptions o;
  o.data_dir = s.data;
  if (const auto t = setting(s.flags, "time-limit", "PORODEM_TIME_LIMIT", ""); !t.empty())
    o.time_limit_s = seconds(t, "--time-limit", 1, 30 * 24 * 3600.0);
  o.checkpoint_interval_s = seconds(setting(s.flags, "checkpoint-interval", "PORODEM_CHECKPOINT_INTERVAL", "60"),
                                    "--checkpoint-interval", 0, 24 * 3600.0);
  o.min_free_bytes = static_cast<std::uint64_t>(whole_number(
                         setting(s.flags, "min-free-mb", "PORODEM_MIN_FREE_MB", "256"), "--min-free-mb", 0, 1L << 30))
                     << 20;
  o.stall_after_s =
      seconds(setting(s.flags, "stall-after", "PORODEM_STALL_AFTER", "300"), "--stall-after", 1, 7 * 24 * 3600.0);
  o.retention_days = static_cast<double>(whole_number(
      setting(s.flags, "retention-days", "PORODEM_RETENTION_DAYS", "0"), "--retention-days", 0, 36500));
  return o;
}

std::unique_ptr<Executor> make_executor(const ServeSettings& s) {
  if (s.executor_kind != "slurm")
    return std::make_unique<LocalExecutor>(s.workers, solver_runner(), hdf5_sinks());
  SlurmSettings defaults;
  defaults.results_dir = std::filesystem::path(s.data) / "results" / "slurm";
  SlurmSettings slurm = SlurmSettings::from_environment(defaults);
  try {
    for (const auto& [name, value] : s.flags)
      if (is_slurm_setting_flag(name)) set_slurm_setting(slurm, name, value);
    check_slurm_settings(slurm);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return std::make_unique<SlurmExecutor>(slurm);
}

// Signals are taken by sigwait() (wait_for_stop), never by a worker or I/O thread: blocked
// before any thread starts.
sigset_t block_stop_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

void wait_for_stop(const sigset_t& signals) {
  int signal = 0;
  sigwait(&signals, &signal);
  std::cout << "porodem: " << (signal == SIGINT ? "SIGINT" : "SIGTERM")
            << ", stopping (running jobs will run again on the next start)" << std::endl;
}

void print_listening(const ServeSettings& s, const ServiceOptions& o, unsigned short port, std::size_t shown_workers) {
  const bool has_web = !s.web.empty() && std::filesystem::exists(std::filesystem::path(s.web) / "index.html");
  std::cout << "porodem " << code_version() << ": listening on http://"
            << (s.host.find(':') != std::string::npos ? "[" + s.host + "]" : s.host) << ":" << port << "/ (data "
            << s.data << ", "
            << (s.executor_kind == "slurm" ? "Slurm executor, throttle " + std::to_string(shown_workers)
                                           : std::to_string(s.workers) + " workers")
            << (s.token.empty() ? "" : ", token required for POST and DELETE")
            << (o.retention_days > 0 ? ", results kept " + std::to_string(static_cast<long>(o.retention_days)) + " days"
                                     : std::string())
            << (has_web ? ", web " + s.web : ", no web front end at " + s.web) << ")" << std::endl;
}

// The services, the API over them and the site over HTTP, until SIGINT or SIGTERM. Started
// in this order, stopped in the reverse one: the calibrations (a client of the job
// service) stop before the job service.
int serve(const ServeSettings& s) {
  const sigset_t signals = block_stop_signals();
  std::unique_ptr<Executor> executor = make_executor(s);
  const std::size_t shown_workers = executor->workers();
  const ServiceOptions service_options = read_service_options(s);
  JobService service(service_options, std::move(executor));
  CalibrationService calibrations(service);
  api::ApiOptions api_options;
  api_options.token = s.token;
  api_options.site = s.site;
  api::Api api(service, calibrations, api_options);
  server::ServerOptions server_options;
  server_options.host = s.host;
  server_options.port = s.port;
  server_options.handler_threads = std::max<std::size_t>(4, s.cores);
  server::HttpServer http(server_options,
                          server::SiteHandler([&api](const api::Request& r) { return api.dispatch(r); },
                                              server::SiteOptions{s.web, s.site}));
  http.start();
  service.start();
  calibrations.start();
  print_listening(s, service_options, http.port(), shown_workers);
  wait_for_stop(signals);
  http.stop();
  calibrations.stop();
  service.stop();
  return 0;
}

}  // namespace

int serve_command(const Args& args) {
  return guarded("serve", [&]() -> int {
    auto flags = parse_flags(args);
    if (!flags) return 0;
    return serve(read_settings(std::move(*flags)));
  });
}

}  // namespace porodem::cli
