// The REST client commands that compare with the paper: calibrate (a calibration of a field
// on one observable) and reproduce (the paper's cases, then DIR/report.html and DIR/rows.md).
// Flags as in client_job_commands.cpp.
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
#include "jobs/reproduction/reproduction.hpp"
#include "jobs/reproduction/reproduction_report.hpp"

namespace porodem::cli {
namespace {

using nlohmann::json;
using server::HttpClient;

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
  auto print = [&](const json& c) {
    if (quiet) return;
    const auto& p = c.value("progress", json::object());
    std::cerr << "\rcalibration " << id << " " << c.value("status", "") << ": iteration "
              << p.value("iteration", 0) << "/" << p.value("max_iterations", 0) << ", "
              << p.value("jobs_done", 0) << "/" << p.value("jobs_total", 0)
              << " jobs, last error " << largest_error(c) << "   " << std::flush;
  };
  return follow_until_finished(client, "calibration", id, quiet, [&](const std::string& type, const std::string& data) {
    if (type != "calibration") return true;
    const json c = json::parse(data, nullptr, false);
    if (!c.is_object()) return true;
    print(c);
    return !finished(c.value("status", ""));
  });
}

}  // namespace

int calibrate_command(const Args& args) {
  return guarded("calibrate", [&]() -> int {
    const auto a = parse_client_args(args, {"server", "token"}, {"wait", "json"});
    if (a.help || a.positional.size() != 1)
      return client_usage(a, "usage: porodem calibrate FILE.json [--server URL] [--wait] [--json]\n"
                             "  FILE.json holds {\"base\": {...}, \"free\": [\"contact_modulus_gpa\", ...],\n"
                             "                   \"targets\": {\"elastic_modulus_gpa\": 16, ...}, \"seeds\": [1, 2, 3],\n"
                             "                   \"tolerance\": 0.02, \"max_iterations\": 12}\n",
                             "  --wait        follow the calibration and print its iterations and result\n"
                             "  --json        print the calibration as JSON\n");
    const json body = read_json_object(a.positional[0]);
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

}  // namespace porodem::cli
