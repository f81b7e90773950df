#include "jobs/job_record.hpp"

#include <array>
#include <chrono>
#include <ctime>

namespace porodem {
namespace {
constexpr std::array<std::string_view, 2> kKinds = {"tension", "permeability"};
constexpr std::array<std::string_view, 5> kStatuses = {"queued", "running", "succeeded",
                                                       "failed", "cancelled"};
}  // namespace

std::string_view to_string(JobKind kind) { return kKinds[static_cast<std::size_t>(kind)]; }

std::string_view to_string(JobStatus status) {
  return kStatuses[static_cast<std::size_t>(status)];
}

std::optional<JobKind> parse_job_kind(std::string_view text) {
  for (std::size_t i = 0; i < kKinds.size(); ++i)
    if (kKinds[i] == text) return static_cast<JobKind>(i);
  return std::nullopt;
}

std::optional<JobStatus> parse_job_status(std::string_view text) {
  for (std::size_t i = 0; i < kStatuses.size(); ++i)
    if (kStatuses[i] == text) return static_cast<JobStatus>(i);
  return std::nullopt;
}

std::string utc_now_iso() { return utc_iso(std::chrono::system_clock::now()); }

std::string utc_iso(std::chrono::system_clock::time_point now) {
  using namespace std::chrono;
  const std::time_t t = system_clock::to_time_t(now);
  const auto ms = duration_cast<milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms));
  return out;
}

}  // namespace porodem
