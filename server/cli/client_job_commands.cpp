// The REST client commands for jobs and studies: submit, study, status, cancel, continue,
// fetch. They talk to a running `porodem serve` (--server URL, or PORODEM_SERVER, default
// http://127.0.0.1:8080) and send the bearer token from --token or PORODEM_TOKEN.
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

#include "cli/client_session.hpp"
#include "cli/commands.hpp"
#include "cli/parameter_flags.hpp"
#include "http/http_client.hpp"

namespace porodem::cli {
namespace {

using nlohmann::json;
using server::HttpClient;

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
  std::string status;
  return follow_until_finished(client, "job", id, quiet, [&](const std::string& type, const std::string& data) {
    const json e = json::parse(data, nullptr, false);
    if (!e.is_object()) return true;
    status = e.value("status", status);
    if (!quiet && (type == "progress" || type == "status")) {
      const auto& p = e.value("progress", json::object());
      std::cerr << "\rjob " << id << " " << status << " " << fixed(p.value("fraction", 0.0) * 100.0, 1)
                << " %, stress " << fixed(p.value("stress_mpa", json()), 3) << " MPa, eta "
                << fixed(p.value("eta_s", json()), 0) << " s   " << std::flush;
    }
    return !finished(status);
  });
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

}  // namespace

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
    if (a.help || a.positional.size() != 1)
      return client_usage(a, "usage: porodem study FILE.json [--server URL] [--wait] [--json] [--recompute]\n"
                             "  FILE.json holds {\"base\": {...}, \"sweep\": {\"saturation\": [...], ...}}\n",
                             "  --wait        follow the study and print its summary table at the end\n"
                             "  --json        print the study (or with --wait its summary) as JSON\n");
    json body = read_json_object(a.positional[0]);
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

namespace {

// What `porodem status` and `cancel` name by ID: a job, with --study a study, with
// --calibration a calibration.
struct Named {
  enum Kind { job, study, calibration } kind;
  std::int64_t id;
  std::string path;  // its resource
};

Named named_by(const ClientArgs& a) {
  const Named::Kind kind = a.switches.count("calibration") ? Named::calibration
                           : a.switches.count("study")     ? Named::study
                                                           : Named::job;
  static constexpr const char* kWhat[] = {"the job", "the study", "the calibration"};
  static constexpr const char* kCollection[] = {"jobs", "studies", "calibrations"};
  const std::int64_t id = parse_id(a.positional[0], kWhat[kind]);
  return {kind, id, std::string("/api/v1/") + kCollection[kind] + "/" + std::to_string(id)};
}

}  // namespace

int status_command(const Args& args) {
  return guarded("status", [&]() -> int {
    const auto a = parse_client_args(args, {"server", "token"}, {"json", "study", "calibration"});
    if (a.help || a.positional.size() != 1)
      return client_usage(a, "usage: porodem status ID [--study | --calibration] [--server URL] [--json]\n"
                             "  ID is a job id, a study id with --study, a calibration id with --calibration\n");
    const Named named = named_by(a);
    const auto r = client_for(a.options).request("GET", named.path);
    if (r.status != 200) return report_error("status", r);
    const json j = r.json();
    if (a.switches.count("json")) {
      std::cout << j.dump(2) << "\n";
    } else if (named.kind == Named::calibration) {
      print_calibration(j);
    } else if (named.kind == Named::study) {
      const auto& c = j["counts"];
      std::cout << "study " << named.id << ": " << j.value("status", "") << ", " << j.value("job_count", 0)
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
    if (a.help || a.positional.size() != 1)
      return client_usage(a, "usage: porodem cancel ID [--study | --calibration] [--server URL]\n"
                             "  cancels a queued or running job, with --study every job of a study, with\n"
                             "  --calibration a calibration (and the jobs of its current iteration)\n");
    const Named named = named_by(a);
    const auto r = client_for(a.options).request("DELETE", named.path);
    if (r.status != 200) return report_error("cancel", r);
    if (named.kind == Named::study)
      std::cout << "study " << named.id << ": " << r.json().value("cancelled", 0) << " jobs cancelled\n";
    else
      std::cout << (named.kind == Named::calibration ? "calibration " : "job ") << named.id << ": "
                << r.json().value("status", "") << "\n";
    return 0;
  });
}

int continue_command(const Args& args) {
  return guarded("continue", [&]() -> int {
    const auto a = parse_client_args(args, {"server", "token", "max_strain_percent", "stop_stress_fraction"},
                                     {"wait", "json", "keep-final-state"});
    if (a.help || a.positional.size() != 1 ||
        (!a.options.count("max_strain_percent") && !a.options.count("stop_stress_fraction")))
      return client_usage(a, "usage: porodem continue ID --max_strain_percent X [--stop_stress_fraction F]\n"
                             "                        [--keep-final-state] [--wait] [--json] [--server URL]\n"
                             "  takes the finished job ID (submitted with keep_final_state) further, as a new\n"
                             "  job whose result equals one run to the new end\n");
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
    if (a.help || a.positional.size() != 1 || (!a.options.count("curve") && !a.options.count("h5")))
      return client_usage(a, "usage: porodem fetch ID --curve OUT.csv | --h5 OUT.h5 [--server URL]\n"
                             "  --curve FILE  the stress-strain curve as CSV (SI units)\n"
                             "  --h5 FILE     the HDF5 result file\n");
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
