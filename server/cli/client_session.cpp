// The shared parts of the REST client commands (client_session.hpp).
#include "cli/client_session.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cli/parameter_flags.hpp"

namespace porodem::cli {

using nlohmann::json;
using server::HttpClient;

const char* const kClientFlags = R"(
  --server URL  the service (env PORODEM_SERVER, default http://127.0.0.1:8080)
  --token T     bearer token for POST and DELETE (env PORODEM_TOKEN)
)";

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

namespace {
std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}
}  // namespace

HttpClient client_for(const std::map<std::string, std::string>& options) {
  auto get = [&](const char* name, const char* env, const std::string& fallback) {
    auto it = options.find(name);
    return it != options.end() ? it->second : env_or(env, fallback);
  };
  return HttpClient(server::ServerUrl::parse(get("server", "PORODEM_SERVER", "http://127.0.0.1:8080")),
                    get("token", "PORODEM_TOKEN", ""));
}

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

int client_usage(const ClientArgs& a, const char* synopsis, const char* own_flags) {
  std::cout << synopsis << kClientFlags << own_flags;
  return a.help ? 0 : 2;
}

nlohmann::json read_json_object(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UsageError("cannot read \"" + path + "\"");
  nlohmann::json body = nlohmann::json::parse(in, nullptr, false);
  if (!body.is_object()) throw UsageError("\"" + path + "\" must hold a JSON object");
  return body;
}

nlohmann::json follow_until_finished(
    const server::HttpClient& client, const std::string& noun, std::int64_t id, bool quiet,
    const std::function<bool(const std::string& type, const std::string& data)>& on_event) {
  const std::string path = "/api/v1/" + noun + "s/" + std::to_string(id);
  for (int attempt = 0;; ++attempt) {
    try {
      client.follow_events("/api/v1/events?" + noun + "=" + std::to_string(id), on_event);
    } catch (const std::exception&) {
      // The stream broke; the resource itself decides below.
    }
    const auto r = client.request("GET", path);
    if (r.status == 200 && finished(r.json().value("status", ""))) {
      if (!quiet) std::cerr << "\n";
      return r.json();
    }
    if (r.status == 404) throw std::runtime_error(noun + " " + std::to_string(id) + " is gone");
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min(2000, 200 * (attempt + 1))));
  }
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

}  // namespace porodem::cli
