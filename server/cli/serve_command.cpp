// `porodem serve`: the job service. The SQLite store and result files under --data, a pool
// of --workers worker threads, the REST API and the web front end over HTTP.
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <pthread.h>

#include "api/api.hpp"
#include "cli/commands.hpp"
#include "cli/parameter_flags.hpp"
#include "http/http_server.hpp"
#include "jobs/calibration_service.hpp"
#include "jobs/local_executor.hpp"
#include "jobs/slurm_executor.hpp"
#include "jobs/slurm_settings.hpp"
#include "jobs/solver_runner.hpp"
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

}  // namespace

int serve_command(const Args& args) {
  return guarded("serve", [&]() -> int {
    std::map<std::string, std::string> flags;
    for (std::size_t i = 0; i < args.size(); ++i) {
      std::string a = args[i];
      if (a == "--help" || a == "-h") {
        std::cout << kServeUsage << slurm_settings_help() << kServeUsageEnd;
        return 0;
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
      static const std::set<std::string> known = {
          "host", "port", "data", "workers", "token", "web", "allowed-host", "time-limit", "checkpoint-interval", "stall-after", "min-free-mb", "retention-days", "executor"};
      if (!known.count(name) && !is_slurm_setting_flag(name)) throw UsageError("unknown flag --" + name + " (see porodem serve --help)");
      flags[name] = value;
    }
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    std::string host = setting(flags, "host", "PORODEM_HOST", "127.0.0.1");
    if (host == "localhost") host = "127.0.0.1";
    const auto port = static_cast<unsigned short>(
        whole_number(setting(flags, "port", "PORODEM_PORT", "8080"), "--port", 0, 65535));
    const std::string data = setting(flags, "data", "PORODEM_DATA", "./data");
    const auto workers = static_cast<std::size_t>(whole_number(
        setting(flags, "workers", "PORODEM_WORKERS", std::to_string(cores)), "--workers", 1, 1024));
    const std::string token = setting(flags, "token", "PORODEM_TOKEN", "");
    const std::string web = setting(flags, "web", "PORODEM_WEB", PORODEM_WEB_DIR);
    api::SiteGuard site;
    site.bound_host = host;
    {
      std::istringstream names(setting(flags, "allowed-host", "PORODEM_ALLOWED_HOSTS", ""));
      for (std::string name; std::getline(names, name, ',');)
        if (!name.empty()) site.allowed_hosts.push_back(name);
    }
    const std::string executor_kind = setting(flags, "executor", "PORODEM_EXECUTOR", "local");
    if (executor_kind != "local" && executor_kind != "slurm")
      throw UsageError("--executor must be local or slurm, got \"" + executor_kind + "\"");
    if (!api::is_loopback_address(host) && token.empty())
      throw UsageError("refusing to listen on " + host +
                       " without --token: jobs could be submitted and cancelled by anyone on "
                       "the network (set --token or PORODEM_TOKEN)");

    // Signals are taken by sigwait() below, never by a worker or I/O thread.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);

    std::unique_ptr<Executor> executor;
    if (executor_kind == "slurm") {
      SlurmSettings defaults;
      defaults.results_dir = std::filesystem::path(data) / "results" / "slurm";
      SlurmSettings slurm = SlurmSettings::from_environment(defaults);
      for (const auto& [name, value] : flags) {
        if (!is_slurm_setting_flag(name)) continue;
        try {
          set_slurm_setting(slurm, name, value);
        } catch (const std::invalid_argument& e) {
          throw UsageError(e.what());
        }
      }
      try {
        check_slurm_settings(slurm);
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      }
      executor = std::make_unique<SlurmExecutor>(slurm);
    } else {
      executor = std::make_unique<LocalExecutor>(workers, solver_runner(), hdf5_sinks());
    }
    const std::size_t shown_workers = executor->workers();

    ServiceOptions service_options;
    service_options.data_dir = data;
    if (const auto t = setting(flags, "time-limit", "PORODEM_TIME_LIMIT", ""); !t.empty())
      service_options.time_limit_s = seconds(t, "--time-limit", 1, 30 * 24 * 3600.0);
    service_options.checkpoint_interval_s = seconds(
        setting(flags, "checkpoint-interval", "PORODEM_CHECKPOINT_INTERVAL", "60"), "--checkpoint-interval", 0, 24 * 3600.0);
    service_options.min_free_bytes =
        static_cast<std::uint64_t>(whole_number(setting(flags, "min-free-mb", "PORODEM_MIN_FREE_MB", "256"),
                                                "--min-free-mb", 0, 1L << 30)) << 20;
    service_options.stall_after_s =
        seconds(setting(flags, "stall-after", "PORODEM_STALL_AFTER", "300"), "--stall-after", 1, 7 * 24 * 3600.0);
    service_options.retention_days = static_cast<double>(
        whole_number(setting(flags, "retention-days", "PORODEM_RETENTION_DAYS", "0"), "--retention-days", 0, 36500));
    JobService service(service_options, std::move(executor));
    CalibrationService calibrations(service);  // a client of the job service: stops first
    api::ApiOptions api_options;
    api_options.token = token;
    api_options.site = site;
    api::Api api(service, calibrations, api_options);

    server::ServerOptions server_options;
    server_options.host = host;
    server_options.port = port;
    server_options.web_dir = web;
    server_options.site = site;
    server_options.handler_threads = std::max<std::size_t>(4, cores);
    server::HttpServer http(server_options,
                            [&api](const api::Request& r) { return api.dispatch(r); });
    http.start();
    service.start();
    calibrations.start();

    const bool has_web = !web.empty() && std::filesystem::exists(std::filesystem::path(web) / "index.html");
    std::cout << "porodem " << code_version() << ": listening on http://"
              << (host.find(':') != std::string::npos ? "[" + host + "]" : host) << ":"
              << http.port() << "/ (data " << data << ", "
              << (executor_kind == "slurm" ? "Slurm executor, throttle " + std::to_string(shown_workers)
                                           : std::to_string(workers) + " workers")
              << (token.empty() ? "" : ", token required for POST and DELETE")
              << (service_options.retention_days > 0
                      ? ", results kept " + std::to_string(static_cast<long>(service_options.retention_days)) + " days"
                      : std::string())
              << (has_web ? ", web " + web : ", no web front end at " + web) << ")" << std::endl;

    int signal = 0;
    sigwait(&signals, &signal);
    std::cout << "porodem: " << (signal == SIGINT ? "SIGINT" : "SIGTERM")
              << ", stopping (running jobs will run again on the next start)" << std::endl;
    http.stop();
    calibrations.stop();
    service.stop();
    return 0;
  });
}

}  // namespace porodem::cli
