// The REST client commands: submit, study, calibrate, reproduce, status, cancel, fetch. They talk to a running
// `porodem serve` (--server URL, or PORODEM_SERVER, default http://127.0.0.1:8080) and
// send the bearer token from --token or PORODEM_TOKEN.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "cli/commands.hpp"
#include "cli/parameter_flags.hpp"
#include "http/http_client.hpp"
#include "jobs/reproduction.hpp"
#include "jobs/reproduction_report.hpp"

namespace porodem::cli {
namespace {

using nlohmann::json;
using server::HttpClient;

const char* kClientFlags = R"(
  --server URL  the service (env PORODEM_SERVER, default http://127.0.0.1:8080)
  --token T     bearer token for POST and DELETE (env PORODEM_TOKEN)
)";

struct ClientArgs {
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
  std::set<std::string> switches;
  bool help = false;
};

ClientArgs parse_client_args(const Args& args, const std::set<std::string>& options,
                             const std::set<std::string>& switches) {
  ClientArgs out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      out.help = true;
    } else if (a.rfind("--", 0) == 0) {
      std::string name = a.substr(2), value;
      const auto eq = name.find('=');
      if (eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      if (switches.count(name)) {
        out.switches.insert(name);
      } else if (options.count(name)) {
        if (eq == std::string::npos) {
          if (i + 1 >= args.size()) throw UsageError("flag --" + name + " needs a value");
          value = args[++i];
        }
        out.options[name] = value;
      } else {
        throw UsageError("unknown flag --" + name + " (see --help)");
      }
    } else {
      out.positional.push_back(a);
    }
  }
  return out;
}

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

HttpClient client_for(const std::map<std::string, std::string>& options) {
  auto get = [&](const char* name, const char* env, const std::string& fallback) {
    auto it = options.find(name);
    return it != options.end() ? it->second : env_or(env, fallback);
  };
  return HttpClient(server::ServerUrl::parse(get("server", "PORODEM_SERVER", "http://127.0.0.1:8080")),
                    get("token", "PORODEM_TOKEN", ""));
}

// A refusal from the service, as the user should read it; exit status 1 (2 for a 400).
int report_error(const char* command, const server::ClientResponse& r) {
  const json j = r.json();
  std::cerr << "porodem " << command << ": the service answered " << r.status;
  if (j.is_object() && j.contains("error")) {
    const auto& e = j["error"];
    std::cerr << " " << e.value("code", "") << ": " << e.value("message", "");
    if (e.contains("field") && e["field"].is_string()) std::cerr << " (field " << e["field"].get<std::string>() << ")";
  } else {
    std::cerr << ": " << r.body.substr(0, 300);
  }
  std::cerr << "\n";
  return r.status == 400 || r.status == 422 ? 2 : 1;
}

std::int64_t parse_id(const std::string& text, const char* what) {
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v <= 0) throw UsageError(std::string(what) + " must be an id, got \"" + text + "\"");
  return v;
}

bool finished(const std::string& status) {
  return status == "succeeded" || status == "failed" || status == "cancelled";
}

std::string fixed(const json& v, int digits) {
  if (!v.is_number()) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v.get<double>();
  return s.str();
}

void print_job(const json& job) {
  std::cout << "job " << job.value("id", 0) << " (" << job.value("kind", "") << "): "
            << job.value("status", "");
  if (job.contains("reused_from") && job["reused_from"].is_number())
    std::cout << ", result reused from job " << job["reused_from"].get<std::int64_t>();
  if (job.contains("study_id") && job["study_id"].is_number())
    std::cout << ", study " << job["study_id"].get<std::int64_t>();
  if (job.contains("continues_job") && job["continues_job"].is_number())
    std::cout << ", continues job " << job["continues_job"].get<std::int64_t>();
  if (job.contains("resumed_from_step") && job["resumed_from_step"].is_number())
    std::cout << ", resumed from step " << job["resumed_from_step"].get<std::int64_t>();
  std::cout << "\n";
  if (job.value("status", "") == "running" && job.contains("progress")) {
    const auto& p = job["progress"];
    std::cout << "  progress " << fixed(p.value("fraction", 0.0) * 100.0, 1) << " %, strain "
              << fixed(p.value("strain_percent", json()), 4) << " %, stress "
              << fixed(p.value("stress_mpa", json()), 3) << " MPa, eta "
              << fixed(p.value("eta_s", json()), 0) << " s\n";
  }
  if (job.contains("error") && job["error"].is_string())
    std::cout << "  error: " << job["error"].get<std::string>() << "\n";
  if (job.contains("summary") && job["summary"].is_object()) {
    const auto& s = job["summary"];
    const bool compression = s.contains("compressive_strength_mpa");
    std::cout << (compression ? "  f_c " : "  f_t ")
              << fixed(s.value(compression ? "compressive_strength_mpa" : "tensile_strength_mpa", json()), 4)
              << " MPa, strain at peak "
              << fixed(s.value("strain_at_peak_percent", json()), 5) << " %, E "
              << fixed(s.value("elastic_modulus_gpa", json()), 3) << " GPa, " << s.value("particles", 0)
              << " particles, " << fixed(s.value("wall_s", json()), 2) << " s\n";
  }
  std::cout << std::flush;
}

// Follows the job's events until it has finished; falls back to polling when the stream
// breaks (a restarting server). Returns the final job JSON.
json wait_for_job(const HttpClient& client, std::int64_t id, bool quiet) {
  const std::string path = "/api/v1/jobs/" + std::to_string(id);
  for (int attempt = 0;; ++attempt) {
    std::string status;
    try {
      client.follow_events("/api/v1/events?job=" + std::to_string(id),
                           [&](const std::string& type, const std::string& data) {
                             const json e = json::parse(data, nullptr, false);
                             if (!e.is_object()) return true;
                             status = e.value("status", status);
                             if (!quiet && (type == "progress" || type == "status")) {
                               const auto& p = e.value("progress", json::object());
                               std::cerr << "\rjob " << id << " " << status << " "
                                         << fixed(p.value("fraction", 0.0) * 100.0, 1)
                                         << " %, stress " << fixed(p.value("stress_mpa", json()), 3)
                                         << " MPa, eta " << fixed(p.value("eta_s", json()), 0)
                                         << " s   " << std::flush;
                             }
                             return !finished(status);
                           });
    } catch (const std::exception&) {
      // The stream broke; look at the job itself below.
    }
    const auto r = client.request("GET", path);
    if (r.status == 200 && finished(r.json().value("status", ""))) {
      if (!quiet) std::cerr << "\n";
      return r.json();
    }
    if (r.status == 404) throw std::runtime_error("job " + std::to_string(id) + " is gone");
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min(2000, 200 * (attempt + 1))));
  }
}

void print_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) {
    width[c] = header[c].size();
    for (const auto& r : rows) width[c] = std::max(width[c], r[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < cells.size(); ++c)
      std::cout << (c ? "  " : "") << std::setw(static_cast<int>(width[c])) << cells[c];
    std::cout << "\n";
  };
  line(header);
  for (const auto& r : rows) line(r);
}

std::string cell(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number()) {
    std::ostringstream s;
    s << v.get<double>();
    return s.str();
  }
  return v.is_null() ? "-" : v.dump();
}

void print_study_summary(const json& summary) {
  std::vector<std::string> axes;
  for (const auto& a : summary.value("axes", json::array())) axes.push_back(a.get<std::string>());
  std::vector<std::string> header = {"job", "status"};
  header.insert(header.end(), axes.begin(), axes.end());
  header.insert(header.end(), {"f_t [MPa]", "strain at peak [%]", "E [GPa]"});
  std::vector<std::vector<std::string>> rows;
  for (const auto& j : summary.value("jobs", json::array())) {
    std::vector<std::string> row = {cell(j.value("job_id", json())), cell(j.value("status", json()))};
    for (const auto& a : axes) row.push_back(cell(j.value(a, json())));
    row.push_back(fixed(j.value("tensile_strength_mpa", json()), 4));
    row.push_back(fixed(j.value("strain_at_peak_percent", json()), 5));
    row.push_back(fixed(j.value("elastic_modulus_gpa", json()), 3));
    rows.push_back(row);
  }
  std::cout << "Per job:\n";
  print_table(header, rows);

  std::vector<std::string> group_axes;
  for (const auto& a : axes)
    if (a != "seed") group_axes.push_back(a);
  header = group_axes;
  header.insert(header.end(), {"n", "f_t mean [MPa]", "f_t std", "strain at peak [%]", "E mean [GPa]"});
  rows.clear();
  for (const auto& g : summary.value("groups", json::array())) {
    std::vector<std::string> row;
    for (const auto& a : group_axes) row.push_back(cell(g.value(a, json())));
    row.push_back(cell(g.value("succeeded", json())) + "/" + cell(g.value("jobs", json())));
    auto stat = [&](const char* f, const char* s, int digits) {
      const auto& v = g.value(f, json());
      return v.is_object() ? fixed(v.value(s, json()), digits) : std::string("-");
    };
    row.push_back(stat("tensile_strength_mpa", "mean", 4));
    row.push_back(stat("tensile_strength_mpa", "std", 4));
    row.push_back(stat("strain_at_peak_percent", "mean", 5));
    row.push_back(stat("elastic_modulus_gpa", "mean", 3));
    rows.push_back(row);
  }
  std::cout << "\nPer group (mean and sample standard deviation over seeds):\n";
  print_table(header, rows);

  std::cout << "\nf_t against saturation (Fig. 10):\n";
  for (const auto& s : summary.value("series", json::array())) {
    std::string label;
    for (const auto& [k, v] : s.items())
      if (k != "points") label += (label.empty() ? "" : ", ") + k + " = " + cell(v);
    std::cout << "  " << (label.empty() ? "all jobs" : label) << ":";
    for (const auto& p : s.value("points", json::array()))
      std::cout << "  " << cell(p.value("saturation", json())) << " -> "
                << fixed(p.value("tensile_strength_mpa", json()), 4) << " MPa";
    std::cout << "\n";
  }
  std::cout << std::flush;
}

// Follows a study's events until every job has finished (polling when the stream breaks).
void wait_for_study(const HttpClient& client, std::int64_t id, std::size_t job_count, bool quiet) {
  std::map<std::int64_t, std::string> status;
  auto done = [&] {
    std::size_t n = 0;
    for (const auto& [k, s] : status) n += finished(s) ? 1 : 0;
    return n;
  };
  auto print = [&] {
    if (quiet) return;
    std::size_t running = 0;
    for (const auto& [k, s] : status) running += s == "running" ? 1 : 0;
    std::cerr << "\rstudy " << id << ": " << done() << "/" << job_count << " done, " << running
              << " running   " << std::flush;
  };
  auto last_print = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  for (int attempt = 0;; ++attempt) {
    try {
      client.follow_events("/api/v1/events?study=" + std::to_string(id),
                           [&](const std::string&, const std::string& data) {
                             const json e = json::parse(data, nullptr, false);
                             if (!e.is_object() || !e.contains("id")) return true;
                             status[e["id"].get<std::int64_t>()] = e.value("status", "");
                             const auto now = std::chrono::steady_clock::now();
                             if (now - last_print > std::chrono::milliseconds(500)) {
                               print();
                               last_print = now;
                             }
                             return done() < job_count;
                           });
    } catch (const std::exception&) {
      // The stream broke (a restarting server); the study itself decides below.
    }
    const auto r = client.request("GET", "/api/v1/studies/" + std::to_string(id));
    if (r.status == 200) {
      const auto counts = r.json().value("counts", json::object());
      const auto finished_jobs = counts.value("succeeded", 0) + counts.value("failed", 0) +
                                 counts.value("cancelled", 0);
      if (static_cast<std::size_t>(finished_jobs) >= job_count) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min(2000, 200 * (attempt + 1))));
  }
  print();
  if (!quiet) std::cerr << "\n";
}

// The last error of the calibration's best iteration, or "-".
std::string largest_error(const json& calibration) {
  const auto& its = calibration.value("iterations", json::array());
  std::string out = "-";
  for (const auto& it : its)
    if (it.value("max_error", json()).is_number()) out = fixed(it["max_error"].get<double>() * 100.0, 2) + " %";
  return out;
}

// Follows a calibration's events until it has stopped (polling when the stream breaks).
json wait_for_calibration(const HttpClient& client, std::int64_t id, bool quiet) {
  const std::string path = "/api/v1/calibrations/" + std::to_string(id);
  auto print = [&](const json& c) {
    if (quiet) return;
    const auto& p = c.value("progress", json::object());
    std::cerr << "\rcalibration " << id << " " << c.value("status", "") << ": iteration "
              << p.value("iteration", 0) << "/" << p.value("max_iterations", 0) << ", "
              << p.value("jobs_done", 0) << "/" << p.value("jobs_total", 0)
              << " jobs, last error " << largest_error(c) << "   " << std::flush;
  };
  for (int attempt = 0;; ++attempt) {
    try {
      client.follow_events("/api/v1/events?calibration=" + std::to_string(id),
                           [&](const std::string& type, const std::string& data) {
                             if (type != "calibration") return true;
                             const json c = json::parse(data, nullptr, false);
                             if (!c.is_object()) return true;
                             print(c);
                             return !finished(c.value("status", ""));
                           });
    } catch (const std::exception&) {
      // The stream broke (a restarting server); the calibration itself decides below.
    }
    const auto r = client.request("GET", path);
    if (r.status == 200 && finished(r.json().value("status", ""))) {
      if (!quiet) std::cerr << "\n";
      return r.json();
    }
    if (r.status == 404) throw std::runtime_error("calibration " + std::to_string(id) + " is gone");
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min(2000, 200 * (attempt + 1))));
  }
}

void print_calibration(const json& c) {
  // Named copies: items() of a temporary would dangle in a range-for.
  const json free_list = c.value("free", json::array());
  const json targets = c.value("targets", json::object());
  const json parameters = c.value("parameters", json::object());
  const json iterations = c.value("iterations", json::array());
  std::vector<std::string> header = {"iteration"};
  for (const auto& f : free_list) header.push_back(f.get<std::string>());
  for (const auto& [t, v] : targets.items()) header.push_back(t + " (mean +- std)");
  header.push_back("largest error");
  std::vector<std::vector<std::string>> rows;
  for (const auto& it : iterations) {
    std::vector<std::string> row = {cell(it.value("index", json()))};
    for (const auto& f : free_list) row.push_back(cell(it["parameters"].value(f.get<std::string>(), json())));
    const json measured = it.value("targets", json::object());
    for (const auto& [t, v] : targets.items()) {
      const json m = measured.value(t, json());
      row.push_back(m.is_object() ? cell(m.value("mean", json())) + " +- " + cell(m.value("std", json())) : "-");
    }
    const json e = it.value("max_error", json());
    row.push_back(e.is_number() ? fixed(e.get<double>() * 100.0, 2) + " %" : "running");
    rows.push_back(row);
  }
  std::cout << "calibration " << c.value("id", 0) << ": " << c.value("status", "");
  if (c.value("stop_reason", json()).is_string()) std::cout << " (" << c["stop_reason"].get<std::string>() << ")";
  std::cout << "\n";
  if (c.value("message", json()).is_string()) std::cout << "  " << c["message"].get<std::string>() << "\n";
  std::cout << "targets:";
  for (const auto& [k, v] : targets.items()) std::cout << "  " << k << " = " << cell(v);
  std::cout << "\n\n";
  print_table(header, rows);
  std::cout << "\nparameters (best iteration " << cell(c.value("best_iteration", json())) << "):\n";
  for (const auto& [k, v] : parameters.items()) std::cout << "  " << k << " = " << cell(v) << "\n";
  std::cout << "as a study's base: " << c.value("result_parameters", json::object()).dump() << "\n" << std::flush;
}

}  // namespace

int calibrate_command(const Args& args) {
  return guarded("calibrate", [&]() -> int {
    const auto a = parse_client_args(args, {"server", "token"}, {"wait", "json"});
    if (a.help || a.positional.size() != 1) {
      std::cout << "usage: porodem calibrate FILE.json [--server URL] [--wait] [--json]\n"
                   "  FILE.json holds {\"base\": {...}, \"free\": [\"contact_modulus_gpa\", ...],\n"
                   "                   \"targets\": {\"elastic_modulus_gpa\": 16, ...}, \"seeds\": [1, 2, 3],\n"
                   "                   \"tolerance\": 0.02, \"max_iterations\": 12}\n"
                << kClientFlags
                << "  --wait        follow the calibration and print its iterations and result\n"
                   "  --json        print the calibration as JSON\n";
      return a.help ? 0 : 2;
    }
    std::ifstream in(a.positional[0]);
    if (!in) throw UsageError("cannot read \"" + a.positional[0] + "\"");
    const json body = json::parse(in, nullptr, false);
    if (!body.is_object()) throw UsageError("\"" + a.positional[0] + "\" must hold a JSON object");
    const auto client = client_for(a.options);
    const auto r = client.request("POST", "/api/v1/calibrations", body.dump());
    if (r.status != 201) return report_error("calibrate", r);
    json c = r.json();
    const auto id = c["id"].get<std::int64_t>();
    if (!a.switches.count("wait")) {
      if (a.switches.count("json")) std::cout << c.dump(2) << "\n";
      else std::cout << "calibration " << id << ": " << c.value("status", "") << " (porodem status " << id
                     << " --calibration, or --wait)\n";
      return 0;
    }
    const auto start = std::chrono::steady_clock::now();
    c = wait_for_calibration(client, id, a.switches.count("json") > 0);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (a.switches.count("json")) {
      std::cout << c.dump(2) << "\n";
    } else {
      print_calibration(c);
      std::cout << "\ncalibration " << id << ": " << c.value("iterations", json::array()).size()
                << " iterations in " << fixed(wall, 1) << " s\n";
    }
    return c.value("status", "") == "succeeded" ? 0 : 1;
  });
}

int reproduce_command(const Args& args) {
  return guarded("reproduce", [&]() -> int {
    const auto a = parse_client_args(args, {"server", "token", "out", "seeds"}, {"quick", "recompute"});
    if (a.help) {
      std::cout << "usage: porodem reproduce [--out DIR] [--quick] [--seeds 1,2,3] [--recompute] [--server URL] [--token T]\n"
                   "  runs the paper's cases through the service (POST /api/v1/reproductions), prints the\n"
                   "  progress, then writes DIR/report.html: the paper's figures and numbers beside ours,\n"
                   "  with a verdict per row (agrees / differs, by how much), and DIR/rows.md (the rows\n"
                   "  as a Markdown table)\n"
                << kClientFlags
                << "  --out DIR     where report.html goes (default ./reproduction; created if missing)\n"
                   "  --quick       the smoke check: 25 x 25 mm specimens, 1.0 1/s, one seed\n"
                   "  --seeds LIST  comma-separated seeds, 1 to "
                << kMaxReproductionSeeds
                << " (default 1 quick, 1,2,3 full)\n"
                   "  --recompute   run every job again instead of sharing identical earlier results\n"
                   "Exit status: 0 when every job succeeded (whatever the verdicts), 1 when a job failed\n"
                   "or was cancelled (the report is written all the same), 2 for a refused request.\n";
      return 0;
    }
    if (!a.positional.empty())
      throw UsageError("porodem reproduce takes no arguments besides flags; got \"" + a.positional[0] + "\" (see --help)");
    const std::string out_dir = a.options.count("out") ? a.options.at("out") : "reproduction";
    if (out_dir.empty()) throw UsageError("--out needs a folder name");
    json body = {{"quick", a.switches.count("quick") > 0}};
    if (a.switches.count("recompute")) body["recompute"] = true;
    if (auto it = a.options.find("seeds"); it != a.options.end()) {
      json seeds = json::array();
      std::stringstream list(it->second);
      std::string item;
      while (std::getline(list, item, ',')) {
        char* end = nullptr;
        const long long v = std::strtoll(item.c_str(), &end, 10);
        if (item.empty() || *end != '\0' || v < 0)
          throw UsageError("--seeds must be comma-separated whole numbers (e.g. 1,2,3), got \"" + it->second + "\"");
        seeds.push_back(v);
      }
      if (seeds.empty()) throw UsageError("--seeds must list at least one seed");
      body["seeds"] = seeds;
    }
    const auto client = client_for(a.options);
    const auto r = client.request("POST", "/api/v1/reproductions", body.dump());
    if (r.status != 201) return report_error("reproduce", r);
    json rep = r.json();
    const auto id = rep["id"].get<std::int64_t>();
    const std::string path = "/api/v1/reproductions/" + std::to_string(id);
    std::cerr << "reproduction " << id << (rep.value("quick", false) ? " (quick)" : " (full)") << ": "
              << rep["progress"].value("jobs_total", 0) << " jobs in studies " << rep.value("studies", json::object()).dump()
              << "\n";
    const auto start = std::chrono::steady_clock::now();
    std::string last;
    for (int failures = 0;;) {
      const std::string status = rep.value("status", "");
      const auto& p = rep.value("progress", json::object());
      const auto& c = rep.value("counts", json::object());
      const std::string line = "reproduction " + std::to_string(id) + ": " + std::to_string(p.value("jobs_done", 0)) + "/" +
                               std::to_string(p.value("jobs_total", 0)) + " jobs done, " +
                               std::to_string(c.value("running", 0)) + " running, " + fixed(p.value("fraction", 0.0) * 100, 0) +
                               " %";
      if (line != last) {
        std::cerr << "\r" << line << "   " << std::flush;
        last = line;
      }
      if (status != "queued" && status != "running") break;
      std::this_thread::sleep_for(std::chrono::seconds(1));
      const auto g = client.request("GET", path);
      if (g.status == 200) {
        rep = g.json();
        failures = 0;
      } else if (g.status == 404) {
        std::cerr << "\n";
        return report_error("reproduce", g);
      } else if (++failures > 30) {
        std::cerr << "\n";
        return report_error("reproduce", g);
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "\n";
    const auto report = client.request("GET", path + "/report.html");
    if (report.status != 200) return report_error("reproduce", report);
    std::filesystem::create_directories(out_dir);
    const std::string file = (std::filesystem::path(out_dir) / "report.html").string();
    {
      std::ofstream out(file, std::ios::binary);
      out << report.body;
      if (!out) throw std::runtime_error("cannot write " + file);
    }
    const std::string md_file = (std::filesystem::path(out_dir) / "rows.md").string();
    {
      std::ofstream out(md_file, std::ios::binary);
      out << reproduction_rows_markdown(rep);
      if (!out) throw std::runtime_error("cannot write " + md_file);
    }
    std::vector<std::vector<std::string>> rows;
    for (const auto& row : rep.value("rows", json::array())) {
      if (row.value("verdict", "") == "not_run") continue;
      const auto& o = row.value("ours", json());
      rows.push_back({row.value("figure", ""), row.value("case_text", ""),
                      row.value("paper", json::object()).value("text", ""),
                      o.is_object() ? cell(o.value("mean", json())) : "-", row.value("difference_text", ""),
                      row.value("verdict", "")});
    }
    print_table({"figure", "case", "paper", "ours (mean)", "difference", "verdict"}, rows);
    const auto& v = rep.value("verdicts", json::object());
    std::cout << "\nreproduction " << id << ": " << rep.value("status", "") << " in " << fixed(wall, 1) << " s; "
              << v.value("agrees", 0) << " rows agree, " << v.value("differs", 0) << " differ, "
              << v.value("not_run", 0) << " not run, " << v.value("no_result", 0) << " without a result\n"
              << "report: " << file << "\n"
              << "rows as Markdown (for docs/VALIDATION.md): " << md_file << "\n";
    const auto& c = rep.value("counts", json::object());
    return c.value("failed", 0) + c.value("cancelled", 0) > 0 ? 1 : 0;
  });
}

int submit_command(const Args& args) {
  return guarded("submit", [&]() -> int {
    const auto flags = parse_flags(args, {"server", "token", "kind"}, {"wait", "json", "recompute", "keep-final-state"});
    if (flags.help) {
      std::cout << "usage: porodem submit [--server URL] [--params FILE] [--FIELD VALUE...] "
                   "[--kind tension|permeability] [--recompute] [--keep-final-state] [--wait] [--json]\n"
                << kClientFlags << "  --keep-final-state  keep the end state for `porodem continue`\n"
                << "  --wait        follow the job until it has finished\n"
                << "  --json        print the job as JSON\n\nParameter fields:" << parameter_help();
      return 0;
    }
    const auto client = client_for(flags.options);
    json body = to_json(flags.params);
    if (auto kind = flags.option("kind")) body["kind"] = *kind;
    if (flags.has("recompute")) body["recompute"] = true;
    if (flags.has("keep-final-state")) body["keep_final_state"] = true;
    const auto r = client.request("POST", "/api/v1/jobs", body.dump());
    if (r.status != 201) return report_error("submit", r);
    json job = r.json();
    if (flags.has("wait") && !finished(job.value("status", "")))
      job = wait_for_job(client, job["id"].get<std::int64_t>(), flags.has("json"));
    if (flags.has("json")) std::cout << job.dump(2) << "\n";
    else print_job(job);
    const auto status = job.value("status", "");
    return status == "failed" || status == "cancelled" ? 1 : 0;
  });
}

int study_command(const Args& args) {
  return guarded("study", [&]() -> int {
    const auto a = parse_client_args(args, {"server", "token"}, {"wait", "json", "recompute"});
    if (a.help || a.positional.size() != 1) {
      std::cout << "usage: porodem study FILE.json [--server URL] [--wait] [--json] [--recompute]\n"
                   "  FILE.json holds {\"base\": {...}, \"sweep\": {\"saturation\": [...], ...}}\n"
                << kClientFlags
                << "  --wait        follow the study and print its summary table at the end\n"
                   "  --json        print the study (or with --wait its summary) as JSON\n";
      return a.help ? 0 : 2;
    }
    std::ifstream in(a.positional[0]);
    if (!in) throw UsageError("cannot read \"" + a.positional[0] + "\"");
    json body = json::parse(in, nullptr, false);
    if (!body.is_object()) throw UsageError("\"" + a.positional[0] + "\" must hold a JSON object");
    if (a.switches.count("recompute")) body["recompute"] = true;
    const auto client = client_for(a.options);
    const auto r = client.request("POST", "/api/v1/studies", body.dump());
    if (r.status != 201) return report_error("study", r);
    const json study = r.json();
    const auto id = study["id"].get<std::int64_t>();
    const auto count = study.value("job_count", std::int64_t{0});
    if (!a.switches.count("json") || !a.switches.count("wait"))
      std::cerr << "study " << id << ": " << count << " jobs (" << study.value("reused", 0)
                << " reusing earlier results)\n";
    if (!a.switches.count("wait")) {
      if (a.switches.count("json")) std::cout << study.dump(2) << "\n";
      return 0;
    }
    const auto start = std::chrono::steady_clock::now();
    wait_for_study(client, id, static_cast<std::size_t>(count), a.switches.count("json") > 0);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto s = client.request("GET", "/api/v1/studies/" + std::to_string(id) + "/summary");
    if (s.status != 200) return report_error("study", s);
    const json summary = s.json();
    if (a.switches.count("json")) {
      std::cout << summary.dump(2) << "\n";
    } else {
      print_study_summary(summary);
      std::cout << "\nstudy " << id << ": " << count << " jobs in " << fixed(wall, 1) << " s\n";
    }
    const auto counts = summary.value("counts", json::object());
    return counts.value("failed", 0) + counts.value("cancelled", 0) > 0 ? 1 : 0;
  });
}

int status_command(const Args& args) {
  return guarded("status", [&]() -> int {
    const auto a = parse_client_args(args, {"server", "token"}, {"json", "study", "calibration"});
    if (a.help || a.positional.size() != 1) {
      std::cout << "usage: porodem status ID [--study | --calibration] [--server URL] [--json]\n"
                   "  ID is a job id, a study id with --study, a calibration id with --calibration\n"
                << kClientFlags;
      return a.help ? 0 : 2;
    }
    if (a.switches.count("calibration")) {
      const auto id = parse_id(a.positional[0], "the calibration");
      const auto r = client_for(a.options).request("GET", "/api/v1/calibrations/" + std::to_string(id));
      if (r.status != 200) return report_error("status", r);
      if (a.switches.count("json")) std::cout << r.json().dump(2) << "\n";
      else print_calibration(r.json());
      return 0;
    }
    const bool study = a.switches.count("study") > 0;
    const auto id = parse_id(a.positional[0], study ? "the study" : "the job");
    const auto client = client_for(a.options);
    const auto r = client.request("GET", std::string("/api/v1/") + (study ? "studies/" : "jobs/") +
                                             std::to_string(id));
    if (r.status != 200) return report_error("status", r);
    const json j = r.json();
    if (a.switches.count("json")) {
      std::cout << j.dump(2) << "\n";
    } else if (study) {
      const auto& c = j["counts"];
      std::cout << "study " << id << ": " << j.value("status", "") << ", " << j.value("job_count", 0)
                << " jobs: " << c.value("succeeded", 0) << " succeeded, " << c.value("running", 0)
                << " running, " << c.value("queued", 0) << " queued, " << c.value("failed", 0)
                << " failed, " << c.value("cancelled", 0) << " cancelled\n";
    } else {
      print_job(j);
    }
    return 0;
  });
}

int cancel_command(const Args& args) {
  return guarded("cancel", [&]() -> int {
    const auto a = parse_client_args(args, {"server", "token"}, {"study", "calibration"});
    if (a.help || a.positional.size() != 1) {
      std::cout << "usage: porodem cancel ID [--study | --calibration] [--server URL]\n"
                   "  cancels a queued or running job, with --study every job of a study, with\n"
                   "  --calibration a calibration (and the jobs of its current iteration)\n"
                << kClientFlags;
      return a.help ? 0 : 2;
    }
    if (a.switches.count("calibration")) {
      const auto id = parse_id(a.positional[0], "the calibration");
      const auto r = client_for(a.options).request("DELETE", "/api/v1/calibrations/" + std::to_string(id));
      if (r.status != 200) return report_error("cancel", r);
      std::cout << "calibration " << id << ": " << r.json().value("status", "") << "\n";
      return 0;
    }
    const bool study = a.switches.count("study") > 0;
    const auto id = parse_id(a.positional[0], study ? "the study" : "the job");
    const auto client = client_for(a.options);
    const auto r = client.request("DELETE", std::string("/api/v1/") + (study ? "studies/" : "jobs/") +
                                                std::to_string(id));
    if (r.status != 200) return report_error("cancel", r);
    if (study) std::cout << "study " << id << ": " << r.json().value("cancelled", 0) << " jobs cancelled\n";
    else std::cout << "job " << id << ": " << r.json().value("status", "") << "\n";
    return 0;
  });
}

int continue_command(const Args& args) {
  return guarded("continue", [&]() -> int {
    const auto a = parse_client_args(args, {"server", "token", "max_strain_percent", "stop_stress_fraction"},
                                     {"wait", "json", "keep-final-state"});
    if (a.help || a.positional.size() != 1 ||
        (!a.options.count("max_strain_percent") && !a.options.count("stop_stress_fraction"))) {
      std::cout << "usage: porodem continue ID --max_strain_percent X [--stop_stress_fraction F]\n"
                   "                        [--keep-final-state] [--wait] [--json] [--server URL]\n"
                   "  takes the finished job ID (submitted with keep_final_state) further, as a new\n"
                   "  job whose result equals one run to the new end\n"
                << kClientFlags;
      return a.help ? 0 : 2;
    }
    const auto id = parse_id(a.positional[0], "the job");
    json body = json::object();
    for (const char* k : {"max_strain_percent", "stop_stress_fraction"})
      if (auto it = a.options.find(k); it != a.options.end()) {
        char* end = nullptr;
        const double v = std::strtod(it->second.c_str(), &end);
        if (it->second.empty() || *end != '\0') throw UsageError(std::string("--") + k + " must be a number, got \"" + it->second + "\"");
        body[k] = v;
      }
    if (a.switches.count("keep-final-state")) body["keep_final_state"] = true;
    const auto client = client_for(a.options);
    const auto r = client.request("POST", "/api/v1/jobs/" + std::to_string(id) + "/continue", body.dump());
    if (r.status != 201) return report_error("continue", r);
    json job = r.json();
    if (a.switches.count("wait") && !finished(job.value("status", "")))
      job = wait_for_job(client, job["id"].get<std::int64_t>(), a.switches.count("json") > 0);
    if (a.switches.count("json")) std::cout << job.dump(2) << "\n";
    else print_job(job);
    const auto status = job.value("status", "");
    return status == "failed" || status == "cancelled" ? 1 : 0;
  });
}

int fetch_command(const Args& args) {
  return guarded("fetch", [&]() -> int {
    const auto a = parse_client_args(args, {"server", "token", "curve", "h5"}, {});
    if (a.help || a.positional.size() != 1 || (!a.options.count("curve") && !a.options.count("h5"))) {
      std::cout << "usage: porodem fetch ID --curve OUT.csv | --h5 OUT.h5 [--server URL]\n"
                   "  --curve FILE  the stress-strain curve as CSV (SI units)\n"
                   "  --h5 FILE     the HDF5 result file\n"
                << kClientFlags;
      return a.help ? 0 : 2;
    }
    const auto id = parse_id(a.positional[0], "the job");
    const auto client = client_for(a.options);
    const std::string base = "/api/v1/jobs/" + std::to_string(id);
    if (auto it = a.options.find("curve"); it != a.options.end()) {
      const auto r = client.request("GET", base + "/curve?format=csv");
      if (r.status != 200) return report_error("fetch", r);
      std::ofstream out(it->second, std::ios::binary);
      out << r.body;
      if (!out) throw std::runtime_error("cannot write " + it->second);
      std::cerr << "job " << id << ": curve -> " << it->second << "\n";
    }
    if (auto it = a.options.find("h5"); it != a.options.end()) {
      const int status = client.download(base + "/result.h5", it->second);
      if (status != 200) return report_error("fetch", client.request("GET", base + "/result.h5"));
      std::cerr << "job " << id << ": result -> " << it->second << "\n";
    }
    return 0;
  });
}

}  // namespace porodem::cli
