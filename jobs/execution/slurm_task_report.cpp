#include "jobs/execution/slurm_task_report.hpp"

#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>

#include "jobs/text_utilities.hpp"

namespace porodem {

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

std::int64_t resumed_from_step_of(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("resumed_from_step") || !j["resumed_from_step"].is_number_integer())
    return -1;
  return std::max<std::int64_t>(-1, j["resumed_from_step"].get<std::int64_t>());
}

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

nlohmann::json parse_summary(const std::string& out) {
  auto j = nlohmann::json::parse(out, nullptr, false);
  if (j.is_object()) return j.contains("summary") && j["summary"].is_object() ? j["summary"] : j;
  auto ls = non_blank_lines(out);
  for (auto it = ls.rbegin(); it != ls.rend(); ++it) {
    j = nlohmann::json::parse(*it, nullptr, false);
    if (j.is_object()) return j.contains("summary") && j["summary"].is_object() ? j["summary"] : j;
  }
  return nullptr;
}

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

}  // namespace porodem
