// Small value helpers shared by the reproduction's files (reproduction.cpp,
// reproduction_rows.cpp): number formatting for the rows' texts and reading a job's fields.
// Private to jobs/.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "jobs/job_record.hpp"

namespace porodem::reproduction_detail {

inline std::string fmt(double v, int significant = 3) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

// A difference as a reader takes it: two significant digits, whole numbers from 100 up
// (870, not 8.7e+02).
inline std::string diff_fmt(double v) {
  if (std::abs(v) < 100) return fmt(v, 2);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.0f", v);
  return buf;
}

inline std::string signed_fmt(double v) {
  std::string s = diff_fmt(v);
  return v > 0 ? "+" + s : s;
}

inline bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

inline double param(const JobRecord& j, const char* name, double fallback = 0) {
  const auto it = j.params.find(name);
  return it != j.params.end() && it->is_number() ? it->get<double>() : fallback;
}

inline bool finished(JobStatus s) {
  return s == JobStatus::succeeded || s == JobStatus::failed || s == JobStatus::cancelled;
}

inline std::string rate_key(double rate) { return rate < 0.1 ? "0.01" : "1.0"; }
inline std::string rate_label(double rate) { return fmt(rate) + " 1/s"; }

inline std::optional<double> figure_of(const JobRecord& j, const std::string& key) {
  if (j.status != JobStatus::succeeded || !j.summary.is_object()) return std::nullopt;
  const auto it = j.summary.find(key);
  if (it == j.summary.end()) return std::nullopt;
  if (it->is_boolean()) return it->get<bool>() ? 1.0 : 0.0;
  if (!it->is_number()) return std::nullopt;
  const double v = it->get<double>();
  return std::isfinite(v) ? std::optional(v) : std::nullopt;
}

}  // namespace porodem::reproduction_detail
