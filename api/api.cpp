#include "api.hpp"

#include <charconv>
#include <cmath>
#include <set>
#include <vector>

#include "api/event_stream.hpp"
#include "api/site_guard.hpp"
#include "jobs/calibration.hpp"
#include "jobs/calibration_service.hpp"
#include "jobs/reproduction.hpp"
#include "jobs/reproduction_report.hpp"
#include "jobs/study.hpp"
#include "solver/parameters.hpp"
#include "solver/simulation.hpp"

namespace porodem::api {
namespace {

// A refusal, thrown anywhere below dispatch() and turned into the error JSON there.
struct ApiError {
  int status;
  std::string code, message, field;
  Headers headers;
};

[[noreturn]] void refuse(int status, std::string code, std::string message, std::string field = "") {
  throw ApiError{status, std::move(code), std::move(message), std::move(field), {}};
}

Response error_response(const ApiError& e) {
  Response r = api::error_response(e.status, e.code, e.message, e.field);
  for (const auto& [k, v] : e.headers) r.headers[k] = v;
  return r;
}

int status_of(const InputError& e) {
  const auto& c = e.code();
  if (c == "too_many_particles" || c == "too_many_jobs") return 422;
  if (c == "queue_full" || c == "too_many_calibrations") return 429;
  if (c == "insufficient_storage") return 507;
  if (c == "not_found") return 404;
  if (c == "not_continuable") return 409;
  return 400;
}

bool is_get(const Request& r) { return r.method == "GET" || r.method == "HEAD"; }

void allow(const Request& r, std::initializer_list<const char*> methods) {
  std::string list;
  for (const char* m : methods) {
    if (r.method == m || (r.method == "HEAD" && std::string_view(m) == "GET")) return;
    list += (list.empty() ? "" : ", ") + std::string(m);
  }
  ApiError e{405, "method_not_allowed", r.method + " is not allowed here; use " + list, "", {}};
  e.headers["Allow"] = list;
  throw e;
}

std::optional<std::int64_t> parse_id(const std::string& s) {
  if (s.empty() || s.size() > 18) return std::nullopt;
  std::int64_t v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v <= 0) return std::nullopt;
  return v;
}

std::int64_t require_id(const std::string& s, const char* what) {
  auto id = parse_id(s);
  if (!id) refuse(404, std::string(what) + "_not_found", std::string("no ") + what + " \"" + s + "\"");
  return *id;
}

std::optional<double> query_number(const Target& t, const std::string& name) {
  auto it = t.query.find(name);
  if (it == t.query.end() || it->second.empty()) return std::nullopt;
  double v = 0;
  const auto& s = it->second;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
    refuse(400, "invalid_query", name + " must be a number, got \"" + s + "\"", name);
  return v;
}

std::int64_t query_count(const Target& t, const std::string& name, std::int64_t fallback,
                         std::int64_t max) {
  auto v = query_number(t, name);
  if (!v) return fallback;
  if (*v < 0 || *v > static_cast<double>(max) || std::floor(*v) != *v)
    refuse(400, "invalid_query",
           name + " must be a whole number in [0, " + std::to_string(max) + "]", name);
  return static_cast<std::int64_t>(*v);
}

std::optional<std::int64_t> query_id(const Target& t, const std::string& name) {
  auto it = t.query.find(name);
  if (it == t.query.end()) return std::nullopt;
  auto id = parse_id(it->second);
  if (!id) refuse(400, "invalid_query", name + " must be a job or study id", name);
  return id;
}

bool wants_csv(const Request& r, const Target& t) {
  auto f = t.query.find("format");
  if (f != t.query.end()) {
    if (f->second == "csv") return true;
    if (f->second == "json") return false;
    refuse(400, "invalid_query", "format must be json or csv", "format");
  }
  return r.header("Accept").find("text/csv") != std::string::npos;
}

// Nesting deeper than this is refused before parsing (a deep document would exhaust
// the stack of anything that walks it recursively).
constexpr int kMaxJsonDepth = 64;

nlohmann::json parse_body(const Request& r) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (char c : r.body) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        refuse(400, "invalid_json", "the body nests deeper than " + std::to_string(kMaxJsonDepth));
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  // A key given twice would otherwise be silently dropped (the last one wins): refuse it.
  struct Level {
    bool object;
    std::set<std::string> keys;
    std::string key;
  };
  std::vector<Level> levels;
  std::string duplicate;
  auto note = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start || event == E::array_start) {
      levels.push_back({event == E::object_start, {}, {}});
    } else if (event == E::object_end || event == E::array_end) {
      if (!levels.empty()) levels.pop_back();
    } else if (event == E::key && !levels.empty()) {
      Level& top = levels.back();
      top.key = parsed.get<std::string>();
      if (!top.keys.insert(top.key).second && duplicate.empty())
        for (const auto& l : levels)
          if (l.object) duplicate += (duplicate.empty() ? "" : ".") + l.key;
    }
    return true;
  };
  auto j = nlohmann::json::parse(r.body, note, false);
  if (j.is_discarded()) refuse(400, "invalid_json", "the body is not valid JSON");
  if (!duplicate.empty())
    refuse(400, "duplicate_key",
           "the key \"" + duplicate + "\" is given more than once; give each field once", duplicate);
  if (!j.is_object()) refuse(400, "invalid_json", "the body must be a JSON object");
  return j;
}

JobKind take_kind(nlohmann::json& body) {
  if (!body.contains("kind")) return JobKind::tension;
  const auto v = body["kind"];
  body.erase("kind");
  if (!v.is_string()) refuse(400, "wrong_type", "kind must be a string", "kind");
  auto k = parse_job_kind(v.get<std::string>());
  if (!k) refuse(400, "out_of_range", "kind must be \"tension\" or \"permeability\"", "kind");
  return *k;
}

bool take_flag(nlohmann::json& body, const char* name) {
  if (!body.contains(name)) return false;
  const auto v = body[name];
  body.erase(name);
  if (!v.is_boolean()) refuse(400, "wrong_type", std::string(name) + " must be true or false", name);
  return v.get<bool>();
}

constexpr double kMaxTimeLimitS = 30 * 24 * 3600.0;
constexpr double kMaxCheckpointIntervalS = 24 * 3600.0;

// An optional number of seconds in [lo, hi] (null or absent: unset), taken out of the body.
std::optional<double> take_seconds(nlohmann::json& body, const char* name, double lo, double hi,
                                   const char* unset) {
  if (!body.contains(name)) return std::nullopt;
  const auto v = body[name];
  body.erase(name);
  if (v.is_null()) return std::nullopt;
  if (!v.is_number() || v.is_boolean())
    refuse(400, "wrong_type", std::string(name) + " must be a number of seconds or null", name);
  const double t = v.get<double>();
  if (!(t >= lo && t <= hi))
    refuse(400, "out_of_range",
           std::string(name) + " must be in [" + std::to_string(static_cast<long>(lo)) + ", " +
               std::to_string(static_cast<long>(hi)) + "] seconds (null: " + unset + "), got " + v.dump(),
           name);
  return t;
}

// The submission fields that are not parameters: recompute, reuse_any_solver, time_limit_s,
// checkpoint_interval_s, keep_final_state.
SubmitOptions take_submit_options(nlohmann::json& body) {
  SubmitOptions how;
  how.recompute = take_flag(body, "recompute");
  how.reuse_any_solver = take_flag(body, "reuse_any_solver");
  how.keep_final_state = take_flag(body, "keep_final_state");
  how.time_limit_s = take_seconds(body, "time_limit_s", 1, kMaxTimeLimitS, "the server's default");
  how.checkpoint_interval_s = take_seconds(body, "checkpoint_interval_s", 0, kMaxCheckpointIntervalS,
                                           "the server's default; 0: only when interrupted");
  return how;
}

nlohmann::json or_null(const std::string& s) { return s.empty() ? nlohmann::json() : nlohmann::json(s); }
nlohmann::json or_null(const std::optional<std::int64_t>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json();
}

std::string study_status(const StatusCounts& c) {
  if (c.total() == 0) return "succeeded";
  if (c.queued + c.running > 0)
    return c.running + c.succeeded + c.failed + c.cancelled > 0 ? "running" : "queued";
  if (c.succeeded == c.total()) return "succeeded";
  return c.failed > 0 ? "failed" : "cancelled";
}

// Comparison time does not depend on where the strings differ (only on their length).
bool constant_time_equal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

nlohmann::json parameter_table() {
  nlohmann::json rows = nlohmann::json::array();
  const Parameters defaults;
  for (const auto& f : parameter_fields()) {
    nlohmann::json row = {{"name", std::string(f.name)},
                          {"unit", std::string(f.unit)},
                          {"description", std::string(f.description)},
                          {"group", std::string(f.group)}};
    row["default"] = field_value(defaults, f);
    if (f.nullable) {
      row["nullable"] = true;
      row["unset"] = std::string(f.unset);
    }
    if (!f.keyword.empty()) row["keyword"] = std::string(f.keyword);
    row["primary"] = f.primary;
    if (!f.paper.empty()) row["paper"] = std::string(f.paper);
    if (!f.choices.empty()) {
      row["type"] = "string";
      for (auto c : f.choices) row["choices"].push_back(std::string(c));
    } else {
      row["type"] = std::holds_alternative<std::int64_t Parameters::*>(f.member) ? "integer" : "number";
      row["min"] = f.min;
      row["max"] = f.max;
    }
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json preset_table() {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& p : parameter_presets())
    rows.push_back({{"name", std::string(p.name)}, {"label", std::string(p.label)},
                    {"description", std::string(p.description)}, {"params", p.params}, {"sweep", p.sweep}});
  return rows;
}

// What a calibration may vary and aim at, and its limits (the browser's form is built from it).
nlohmann::json calibration_table() {
  nlohmann::json free = nlohmann::json::array(), targets = nlohmann::json::array();
  for (const auto& f : free_parameters()) free.push_back(std::string(f.name));
  for (const auto& t : calibration_targets())
    targets.push_back({{"name", std::string(t.name)}, {"unit", std::string(t.unit)},
                       {"label", std::string(t.label)}, {"kind", std::string(to_string(t.kind))}});
  return {{"free", free},
          {"targets", targets},
          {"limits", {{"max_seeds", kMaxCalibrationSeeds},
                      {"max_iterations", kMaxCalibrationIterations},
                      {"default_iterations", kDefaultCalibrationIterations},
                      {"min_tolerance", kMinCalibrationTolerance},
                      {"max_tolerance", kMaxCalibrationTolerance},
                      {"max_running", kMaxRunningCalibrations}}}};
}

}  // namespace

nlohmann::json job_to_json(const JobRecord& j, std::optional<double> time_limit_s) {
  return {{"id", j.id},
          {"kind", to_string(j.kind)},
          {"status", to_string(j.status)},
          {"progress", progress_to_json(j.progress)},
          {"params", j.params},
          {"summary", j.summary},
          {"error", or_null(j.error)},
          {"error_code", or_null(j.error_code)},
          {"stalled", j.stalled},
          {"stalled_for_s", j.stalled_for_s},
          {"time_limit_s", time_limit_s ? nlohmann::json(*time_limit_s)
                                        : j.time_limit_s ? nlohmann::json(*j.time_limit_s)
                                                         : nlohmann::json()},
          {"created_at", or_null(j.created_at)},
          {"started_at", or_null(j.started_at)},
          {"finished_at", or_null(j.finished_at)},
          {"study_id", or_null(j.study_id)},
          {"code_version", j.code_version},
          {"solver_id", j.solver_id},
          {"seed", j.seed},
          {"reused_from", or_null(j.reused_from)},
          {"attempts", j.attempts},
          {"purged", j.purged()},
          {"purged_at", or_null(j.purged_at)},
          {"checkpoint_interval_s", j.checkpoint_interval_s ? nlohmann::json(*j.checkpoint_interval_s) : nlohmann::json()},
          {"keep_final_state", j.keep_final_state},
          {"continues_job", or_null(j.continues_job)},
          {"resumed_from_step", or_null(j.resumed_from_step)},
          {"resumes", j.resumes}};
}

nlohmann::json study_to_json(const StudyRecord& s, const StatusCounts& c,
                             const std::vector<JobRecord>* jobs) {
  const auto done = c.succeeded + c.failed + c.cancelled;
  double fraction = s.job_count ? static_cast<double>(done) / static_cast<double>(s.job_count) : 1.0;
  nlohmann::json out = {
      {"id", s.id},
      {"kind", to_string(s.kind)},
      {"status", study_status(c)},
      {"base", s.base},
      {"sweep", s.sweep},
      {"job_count", s.job_count},
      {"counts", {{"queued", c.queued}, {"running", c.running}, {"succeeded", c.succeeded},
                  {"failed", c.failed}, {"cancelled", c.cancelled}}},
      {"created_at", s.created_at}};
  if (jobs) {
    double running_part = 0;
    nlohmann::json ids = nlohmann::json::array();
    for (const auto& j : *jobs) {
      ids.push_back(j.id);
      if (j.status == JobStatus::running) running_part += j.progress.fraction;
    }
    if (s.job_count) fraction += running_part / static_cast<double>(s.job_count);
    out["job_ids"] = ids;
  }
  out["progress"] = {{"fraction", std::min(1.0, fraction)}};
  return out;
}

Api::Api(JobService& service, CalibrationService& calibrations, ApiOptions options)
    : service_(service), calibrations_(calibrations), options_(std::move(options)) {}

Response Api::dispatch(const Request& request) {
  Response r;
  try {
    r = route(request);
  } catch (const ApiError& e) {
    r = error_response(e);
  } catch (const InputError& e) {
    ApiError a{status_of(e), e.code(), e.what(), e.field(), {}};
    if (e.code() == "queue_full" || e.code() == "too_many_calibrations") a.headers["Retry-After"] = "10";
    r = error_response(a);
  } catch (const ResultFileError& e) {
    using R = ResultFileError::Reason;
    if (e.reason() == R::invalid) {
      r = internal_error(request.method + " " + request.target + ": " + e.what());
    } else {
      const int status = e.reason() == R::incomplete ? 409 : 404;
      const char* code = e.reason() == R::not_found  ? "not_found"
                         : e.reason() == R::missing  ? "result_missing"
                                                     : "result_incomplete";
      r = error_response(ApiError{status, code, e.what(), "", {}});
    }
  } catch (const std::exception& e) {
    r = internal_error(request.method + " " + request.target + ": " + e.what());
  }
  (r.status >= 500 ? responses_5xx_ : r.status >= 400 ? responses_4xx_ : responses_2xx_)++;
  return r;
}

Response Api::route(const Request& request) {
  const Target target = parse_target(request.target);
  const auto seg = split_path(target.path);

  if (auto refused = options_.site.check(request)) return std::move(*refused);
  if (is_mutating(request) && !options_.token.empty()) {
    const std::string auth = request.header("Authorization");
    const std::string prefix = "Bearer ";
    if (auth.rfind(prefix, 0) != 0 ||
        !constant_time_equal(std::string_view(auth).substr(prefix.size()), options_.token)) {
      ApiError e{401, "unauthorized", "this request needs the header Authorization: Bearer <token>",
                 "", {}};
      e.headers["WWW-Authenticate"] = "Bearer";
      throw e;
    }
  }
  if (request.body.size() > options_.max_body_bytes)
    refuse(413, "body_too_large",
           "the body is " + std::to_string(request.body.size()) + " bytes; the limit is " +
               std::to_string(options_.max_body_bytes));

  if (seg.size() == 1 && seg[0] == "healthz") {
    allow(request, {"GET"});
    return health();
  }
  if (seg.size() == 1 && seg[0] == "metrics") {
    allow(request, {"GET"});
    return metrics();
  }
  if (seg.size() < 3 || seg[0] != "api" || seg[1] != "v1")
    refuse(404, "not_found", "no route " + target.path);
  const std::string& what = seg[2];
  if (what == "jobs") {
    if (seg.size() == 3) return jobs_collection(request, target);
    return job_resource(request, target, seg);
  }
  if (what == "studies") {
    if (seg.size() == 3) return studies_collection(request, target);
    return study_resource(request, target, seg);
  }
  if (what == "calibrations") {
    if (seg.size() == 3) return calibrations_collection(request, target);
    return calibration_resource(request, target, seg);
  }
  if (what == "reproductions") {
    if (seg.size() == 3) return reproductions_collection(request, target);
    return reproduction_resource(request, target, seg);
  }
  if (seg.size() == 3 && what == "events") {
    allow(request, {"GET"});
    return events(target);
  }
  if (seg.size() == 3 && what == "openapi.json") {
    allow(request, {"GET"});
    return Response::json(200, openapi_document(!options_.token.empty()));
  }
  if (seg.size() == 3 && what == "parameters") {
    allow(request, {"GET"});
    return Response::json(200, {{"fields", parameter_table()},
                                {"presets", preset_table()},
                                {"calibration", calibration_table()},
                                {"limits", {{"max_particles_per_job", kMaxParticlesPerJob},
                                            {"max_jobs_per_study", service_.options().max_jobs_per_study},
                                            {"max_queue", service_.options().max_queue},
                                            {"max_body_bytes", options_.max_body_bytes}}}});
  }
  refuse(404, "not_found", "no route " + target.path);
}

Response Api::jobs_collection(const Request& r, const Target& t) {
  allow(r, {"GET", "POST"});
  if (is_get(r)) {
    JobFilter f;
    if (auto it = t.query.find("status"); it != t.query.end()) {
      f.status = parse_job_status(it->second);
      if (!f.status)
        refuse(400, "invalid_query",
               "status must be queued, running, succeeded, failed or cancelled", "status");
    }
    f.study_id = query_id(t, "study");
    f.limit = query_count(t, "limit", 100, static_cast<std::int64_t>(options_.max_list));
    f.offset = query_count(t, "offset", 0, INT64_MAX / 2);
    nlohmann::json list = nlohmann::json::array();
    for (const auto& j : service_.jobs(f)) list.push_back(job_json(j));
    JobFilter all = f;
    return Response::json(200, {{"jobs", list},
                                {"total", service_.count_jobs(all)},
                                {"limit", f.limit},
                                {"offset", f.offset}});
  }
  nlohmann::json body = parse_body(r);
  const JobKind kind = take_kind(body);
  const SubmitOptions how = take_submit_options(body);
  const JobRecord job = service_.submit(kind, body, how);
  Response out = Response::json(201, job_json(job));
  out.headers["Location"] = "/api/v1/jobs/" + std::to_string(job.id);
  return out;
}

ResultFile Api::result_of(const JobRecord& job) {
  if (job.purged())
    refuse(410, "result_purged",
           "the result files of job " + std::to_string(job.id) + " were purged at " + job.purged_at +
               "; its summary is still in GET /api/v1/jobs/" + std::to_string(job.id) +
               " (submit it again with recompute to get the files back)");
  if (job.kind != JobKind::tension || job.result_path.empty()) {
    if (job.status == JobStatus::succeeded)
      refuse(404, "no_result_file", "job " + std::to_string(job.id) + " (" +
                                        std::string(to_string(job.kind)) + ") writes no result file");
  }
  if (job.status != JobStatus::succeeded)
    refuse(409, "not_ready", "job " + std::to_string(job.id) + " is " +
                                 std::string(to_string(job.status)) +
                                 "; results are served once it has succeeded");
  std::lock_guard lock(results_mutex_);
  for (auto it = results_.begin(); it != results_.end(); ++it)
    if (it->first == job.result_path) {
      results_.splice(results_.begin(), results_, it);
      return results_.front().second;
    }
  ResultFile f = ResultFile::open(job.result_path);
  if (!f.complete())
    refuse(409, "result_incomplete", "the result of job " + std::to_string(job.id) + " is incomplete");
  results_.emplace_front(job.result_path, f);
  constexpr std::size_t kOpenFiles = 32;
  if (results_.size() > kOpenFiles) results_.pop_back();
  return f;
}

std::shared_ptr<const std::string> Api::cached(const std::string& key,
                                               const std::function<std::string()>& render) {
  {
    std::lock_guard lock(results_mutex_);
    for (auto it = bodies_.begin(); it != bodies_.end(); ++it)
      if (it->first == key) {
        bodies_.splice(bodies_.begin(), bodies_, it);
        return bodies_.front().second;
      }
  }
  auto body = std::make_shared<const std::string>(render());
  std::lock_guard lock(results_mutex_);
  if (body->size() <= options_.body_cache_bytes / 4) {
    bodies_.emplace_front(key, body);
    bodies_bytes_ += body->size();
    while (bodies_bytes_ > options_.body_cache_bytes && !bodies_.empty()) {
      bodies_bytes_ -= bodies_.back().second->size();
      bodies_.pop_back();
    }
  }
  return body;
}

Response Api::job_resource(const Request& r, const Target& t, const std::vector<std::string>& seg) {
  const std::int64_t id = require_id(seg[3], "job");
  auto job = service_.job(id);
  auto require_job = [&] {
    if (!job) refuse(404, "job_not_found", "no job " + std::to_string(id));
  };
  if (seg.size() == 4) {
    allow(r, {"GET", "DELETE"});
    require_job();
    if (is_get(r)) return Response::json(200, job_json(*job));
    bool purge = false;
    if (auto it = t.query.find("purge"); it != t.query.end()) {
      if (it->second == "true" || it->second == "1") purge = true;
      else if (it->second != "false" && it->second != "0")
        refuse(400, "invalid_query", "purge must be true or false, got \"" + it->second + "\"", "purge");
    }
    if (purge) return purge_job(id);
    switch (service_.cancel_job(id)) {
      case CancelOutcome::not_found: refuse(404, "job_not_found", "no job " + std::to_string(id));
      case CancelOutcome::already_finished:
        refuse(409, "already_finished",
               "job " + std::to_string(id) + " has already " +
                   std::string(to_string(service_.job(id)->status)));
      case CancelOutcome::cancelled: break;
    }
    return Response::json(200, job_json(*service_.job(id)));
  }
  const std::string& sub = seg[4];
  if (seg.size() == 5 && sub == "continue") {
    allow(r, {"POST"});
    require_job();
    return continue_job(id, r);
  }
  const bool known = (seg.size() == 5 && (sub == "curve" || sub == "breaks" || sub == "snapshots" ||
                                          sub == "result.h5" || sub == "force_network" ||
                                          sub == "specimen")) ||
                     (seg.size() == 6 && sub == "snapshots");
  if (!known) refuse(404, "not_found", "no route " + t.path);
  allow(r, {"GET"});
  require_job();
  ResultFile result = result_of(*job);
  if (sub == "curve") {
    const std::string key = std::to_string(id) + "|" + job->result_path;
    if (wants_csv(r, t)) {
      Response out = Response::text(200, *cached(key + "|csv", [&] { return result.curve_csv(); }),
                                    "text/csv; charset=utf-8");
      out.headers["Content-Disposition"] =
          "attachment; filename=\"job-" + std::to_string(id) + "-curve.csv\"";
      return out;
    }
    return Response::text(200, *cached(key + "|json", [&] {
                            nlohmann::json c = result.curve();
                            c["job_id"] = id;
                            return c.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
                          }),
                          "application/json");
  }
  if (sub == "breaks") {
    // The query is in percent, like every strain the API shows; the file stores fractions.
    const double lo = query_number(t, "min_strain").value_or(-INFINITY);
    const double hi = query_number(t, "max_strain").value_or(INFINITY);
    if (lo > hi) refuse(400, "invalid_query", "min_strain must not exceed max_strain", "min_strain");
    nlohmann::json b = result.breaks(lo / 100.0, hi / 100.0);
    b["job_id"] = id;
    b["min_strain_percent"] = std::isfinite(lo) ? nlohmann::json(lo) : nlohmann::json();
    b["max_strain_percent"] = std::isfinite(hi) ? nlohmann::json(hi) : nlohmann::json();
    return Response::json(200, b);
  }
  if (sub == "snapshots" && seg.size() == 5)
    return Response::json(200, {{"job_id", id}, {"snapshots", result.snapshot_list()}});
  if (sub == "snapshots") {
    nlohmann::json s = result.snapshot(seg[5]);
    s["job_id"] = id;
    return Response::json(200, s);
  }
  if (sub == "force_network") {
    nlohmann::json f = result.force_network();
    f["job_id"] = id;
    return Response::json(200, f);
  }
  if (sub == "specimen") {
    nlohmann::json s = result.specimen();
    s["job_id"] = id;
    return Response::json(200, s);
  }
  Response out;
  out.content_type = "application/x-hdf5";
  out.file_path = job->result_path;
  out.headers["Content-Disposition"] = "attachment; filename=\"job-" + std::to_string(id) + ".h5\"";
  return out;
}

Response Api::continue_job(std::int64_t id, const Request& r) {
  nlohmann::json body = parse_body(r);
  ContinueRequest c;
  auto number = [&](const char* name) -> std::optional<double> {
    if (!body.contains(name)) return std::nullopt;
    const auto v = body[name];
    body.erase(name);
    if (!v.is_number() || v.is_boolean()) refuse(400, "wrong_type", std::string(name) + " must be a number", name);
    return v.get<double>();
  };
  c.max_strain_percent = number("max_strain_percent");
  c.stop_stress_fraction = number("stop_stress_fraction");
  // The end condition is range-checked as any submission's, by the field table.
  Parameters check;
  if (c.max_strain_percent) set_checked_field(check, "max_strain_percent", *c.max_strain_percent, "max_strain_percent");
  if (c.stop_stress_fraction) set_checked_field(check, "stop_stress_fraction", *c.stop_stress_fraction, "stop_stress_fraction");
  c.keep_final_state = take_flag(body, "keep_final_state");
  c.time_limit_s = take_seconds(body, "time_limit_s", 1, kMaxTimeLimitS, "the server's default");
  for (const auto& [k, v] : body.items())
    refuse(400, "unknown_field",
           "unknown field \"" + k + "\" in a continuation (max_strain_percent, stop_stress_fraction, "
           "keep_final_state, time_limit_s)", k);
  const JobRecord job = service_.continue_job(id, c);
  Response out = Response::json(201, job_json(job));
  out.headers["Location"] = "/api/v1/jobs/" + std::to_string(job.id);
  return out;
}

Response Api::purge_job(std::int64_t id) {
  const PurgeResult p = service_.purge_job(id);
  switch (p.outcome) {
    case PurgeOutcome::not_found: refuse(404, "job_not_found", "no job " + std::to_string(id));
    case PurgeOutcome::not_finished:
      refuse(409, "job_not_finished",
             "job " + std::to_string(id) + " is " + std::string(to_string(service_.job(id)->status)) +
                 "; cancel it first (DELETE /api/v1/jobs/" + std::to_string(id) +
                 " without purge), then purge its results");
    case PurgeOutcome::failed:
      // Our own message (which file, the OS's reason), not an exception's text.
      refuse(500, "purge_failed", p.error + "; nothing was marked purged, retry once fixed");
    case PurgeOutcome::purged: break;
  }
  {
    // Cached open files and rendered bodies of the deleted file go too: an open handle
    // would hold the space until evicted.
    std::lock_guard lock(results_mutex_);
    const auto path = service_.job(id)->result_path;
    results_.remove_if([&](const auto& e) { return e.first == path; });
    for (auto it = bodies_.begin(); it != bodies_.end();) {
      if (it->first.find("|" + path + "|") != std::string::npos) {
        bodies_bytes_ -= it->second->size();
        it = bodies_.erase(it);
      } else {
        ++it;
      }
    }
  }
  nlohmann::json out = job_json(*service_.job(id));
  out["purge"] = {{"job_ids", p.job_ids},
                  {"files_deleted", p.files_deleted},
                  {"bytes_freed", p.bytes_freed}};
  return Response::json(200, out);
}

Response Api::studies_collection(const Request& r, const Target& t) {
  allow(r, {"GET", "POST"});
  if (is_get(r)) {
    const auto limit = query_count(t, "limit", 100, static_cast<std::int64_t>(options_.max_list));
    const auto offset = query_count(t, "offset", 0, INT64_MAX / 2);
    nlohmann::json list = nlohmann::json::array();
    for (const auto& s : service_.studies(limit, offset))
      list.push_back(study_to_json(s, service_.status_counts(s.id), nullptr));
    return Response::json(200, {{"studies", list},
                                {"total", service_.count_studies()},
                                {"limit", limit},
                                {"offset", offset}});
  }
  nlohmann::json body = parse_body(r);
  const JobKind kind = take_kind(body);
  const SubmitOptions how = take_submit_options(body);
  for (const auto& [k, v] : body.items())
    if (k != "base" && k != "sweep")
      refuse(400, "unknown_field",
             "unknown field \"" + k + "\" in a study (base, sweep, kind, recompute, "
             "reuse_any_solver, time_limit_s, checkpoint_interval_s, keep_final_state)", k);
  if (!body.contains("sweep")) refuse(400, "invalid_value", "a study needs a sweep", "sweep");
  const nlohmann::json base = body.value("base", nlohmann::json::object());
  const StudyCreated created = service_.submit_study(kind, base, body["sweep"], how);
  std::vector<JobRecord> jobs = service_.jobs(
      JobFilter{std::nullopt, created.study.id, INT64_MAX, 0});
  nlohmann::json out = study_to_json(created.study, service_.status_counts(created.study.id), &jobs);
  out["reused"] = created.reused;
  Response resp = Response::json(201, out);
  resp.headers["Location"] = "/api/v1/studies/" + std::to_string(created.study.id);
  return resp;
}

Response Api::study_resource(const Request& r, const Target& t, const std::vector<std::string>& seg) {
  const std::int64_t id = require_id(seg[3], "study");
  const bool known = seg.size() == 4 || (seg.size() == 5 && seg[4] == "summary");
  if (!known) refuse(404, "not_found", "no route " + t.path);
  if (seg.size() == 4) allow(r, {"GET", "DELETE"});
  else allow(r, {"GET"});
  auto study = service_.study(id);
  if (!study) refuse(404, "study_not_found", "no study " + std::to_string(id));
  std::size_t cancelled = 0;
  if (r.method == "DELETE") cancelled = service_.cancel_study(id).value_or(0);
  const auto jobs = service_.jobs(JobFilter{std::nullopt, id, INT64_MAX, 0});
  if (seg.size() == 5) {
    const auto summary = study_summary(*study, jobs);
    if (wants_csv(r, t)) {
      Response out = Response::text(200, study_summary_csv(summary), "text/csv; charset=utf-8");
      out.headers["Content-Disposition"] =
          "attachment; filename=\"study-" + std::to_string(id) + "-summary.csv\"";
      return out;
    }
    return Response::json(200, summary);
  }
  nlohmann::json out = study_to_json(*study, service_.status_counts(id), &jobs);
  if (r.method == "DELETE") out["cancelled"] = cancelled;
  return Response::json(200, out);
}

Response Api::calibrations_collection(const Request& r, const Target& t) {
  allow(r, {"GET", "POST"});
  if (is_get(r)) {
    const auto limit = query_count(t, "limit", 100, static_cast<std::int64_t>(options_.max_list));
    const auto offset = query_count(t, "offset", 0, INT64_MAX / 2);
    return Response::json(200, calibrations_.list(limit, offset));
  }
  const nlohmann::json created = calibrations_.submit(parse_body(r));
  Response resp = Response::json(201, created);
  resp.headers["Location"] = "/api/v1/calibrations/" + std::to_string(created["id"].get<std::int64_t>());
  return resp;
}

Response Api::calibration_resource(const Request& r, const Target& t, const std::vector<std::string>& seg) {
  if (seg.size() != 4) refuse(404, "not_found", "no route " + t.path);
  const std::int64_t id = require_id(seg[3], "calibration");
  allow(r, {"GET", "DELETE"});
  const std::string missing = "no calibration " + std::to_string(id);
  if (is_get(r)) {
    auto c = calibrations_.get(id);
    if (!c) refuse(404, "calibration_not_found", missing);
    return Response::json(200, *c);
  }
  switch (calibrations_.cancel(id)) {
    case CancelOutcome::not_found: refuse(404, "calibration_not_found", missing);
    case CancelOutcome::already_finished:
      refuse(409, "already_finished", "calibration " + std::to_string(id) + " has already " +
                                          calibrations_.get(id)->value("status", ""));
    case CancelOutcome::cancelled: break;
  }
  return Response::json(200, *calibrations_.get(id));
}

Response Api::reproductions_collection(const Request& r, const Target& t) {
  allow(r, {"GET", "POST"});
  if (is_get(r)) {
    const auto limit = query_count(t, "limit", 100, static_cast<std::int64_t>(options_.max_list));
    const auto offset = query_count(t, "offset", 0, INT64_MAX / 2);
    nlohmann::json list = nlohmann::json::array();
    for (const auto& rec : service_.reproductions(limit, offset))
      list.push_back(reproduction_to_json(rec, reproduction_jobs(service_, rec), false));
    return Response::json(200, {{"reproductions", list},
                                {"total", service_.count_reproductions()},
                                {"limit", limit},
                                {"offset", offset}});
  }
  const ReproductionRecord rec = submit_reproduction(service_, parse_body(r));
  Response out = Response::json(201, reproduction_to_json(rec, reproduction_jobs(service_, rec), true));
  out.headers["Location"] = "/api/v1/reproductions/" + std::to_string(rec.id);
  return out;
}

Response Api::reproduction_resource(const Request& r, const Target& t, const std::vector<std::string>& seg) {
  const bool known = seg.size() == 4 || (seg.size() == 5 && seg[4] == "report.html");
  if (!known) refuse(404, "not_found", "no route " + t.path);
  const std::int64_t id = require_id(seg[3], "reproduction");
  allow(r, {"GET"});
  const auto rec = service_.reproduction(id);
  if (!rec) refuse(404, "reproduction_not_found", "no reproduction " + std::to_string(id));
  const auto jobs = reproduction_jobs(service_, *rec);
  if (seg.size() == 4) return Response::json(200, reproduction_to_json(*rec, jobs, true));
  // A finished reproduction's report changes only when a job does (a purge, say): cached
  // under a key naming every job's state; one still running is built afresh each time.
  std::string key = "reproduction|" + std::to_string(id);
  bool running = false;
  for (const auto& j : jobs) {
    key += "|" + std::to_string(j.job.id) + ":" + std::string(to_string(j.job.status)) + (j.job.purged() ? "p" : "");
    running = running || j.job.status == JobStatus::queued || j.job.status == JobStatus::running;
  }
  auto render = [&] {
    return reproduction_report_html(reproduction_to_json(*rec, jobs, true), reproduction_figures(jobs));
  };
  Response out = Response::text(200, running ? render() : *cached(key, render), "text/html; charset=utf-8");
  out.headers["Content-Disposition"] = "inline; filename=\"reproduction-" + std::to_string(id) + ".html\"";
  return out;
}

Response Api::events(const Target& t) {
  const auto job = query_id(t, "job");
  const auto study = query_id(t, "study");
  const auto calibration = query_id(t, "calibration");
  if (job && !service_.job(*job)) refuse(404, "job_not_found", "no job " + std::to_string(*job));
  if (study && !service_.study(*study))
    refuse(404, "study_not_found", "no study " + std::to_string(*study));
  if (calibration && !service_.calibration_exists(*calibration))
    refuse(404, "calibration_not_found", "no calibration " + std::to_string(*calibration));
  // Subscribe before reading the state, so that nothing falls between the two.
  auto subscription = service_.events().subscribe(job, study, calibration);
  std::vector<JobEvent> initial;
  if (calibration) {
    JobEvent e;
    e.type = "calibration";
    e.calibration_id = calibration;
    e.data = *calibrations_.get(*calibration);
    initial.push_back(std::move(e));
  } else if (job) {
    initial.push_back(service_.status_event(*service_.job(*job)));
  } else {
    JobFilter f{study ? std::nullopt : std::optional(JobStatus::running), study, INT64_MAX, 0};
    for (const auto& j : service_.jobs(f)) initial.push_back(service_.status_event(j));
  }
  Response r;
  r.content_type = "text/event-stream";
  r.headers["Cache-Control"] = "no-cache";
  r.events = std::make_shared<EventStream>(std::move(subscription), std::move(initial));
  return r;
}

nlohmann::json Api::job_json(const JobRecord& job) const {
  return job_to_json(job, service_.time_limit_of(job));
}

Response Api::health() {
  nlohmann::json h = {{"status", "ok"},
                      {"version", code_version()},
                      {"schema_version", service_.schema_version()},
                      {"workers", service_.executor().workers()},
                      {"running", service_.executor().running()},
                      {"queued", service_.executor().queued()}};
  const StorageState st = service_.storage();
  h["storage"] = {{"free_bytes", st.free_bytes},
                  {"results_bytes", st.results_bytes},
                  {"min_free_bytes", st.min_free_bytes},
                  {"accepting_jobs", !st.low()}};
  if (st.low()) h["status"] = "degraded";
  return Response::json(200, h);
}

Response Api::metrics() {
  const StoreMetrics m = service_.store_metrics();
  std::string s;
  auto metric = [&](const char* name, const char* type, const char* help) {
    s += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n";
  };
  auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  metric("porodem_queue_depth", "gauge", "Jobs queued, waiting for a worker.");
  s += "porodem_queue_depth " + std::to_string(m.counts.queued) + "\n";
  metric("porodem_jobs_running", "gauge", "Jobs running now.");
  s += "porodem_jobs_running " + std::to_string(m.counts.running) + "\n";
  metric("porodem_workers", "gauge", "Worker threads of the local executor.");
  s += "porodem_workers " + std::to_string(service_.executor().workers()) + "\n";
  metric("porodem_jobs_finished_total", "counter", "Jobs finished, by final status (all time).");
  s += "porodem_jobs_finished_total{status=\"succeeded\"} " + std::to_string(m.counts.succeeded) + "\n";
  s += "porodem_jobs_finished_total{status=\"failed\"} " + std::to_string(m.counts.failed) + "\n";
  s += "porodem_jobs_finished_total{status=\"cancelled\"} " + std::to_string(m.counts.cancelled) + "\n";
  metric("porodem_jobs_failed_total", "counter", "Jobs that failed (all time).");
  s += "porodem_jobs_failed_total " + std::to_string(m.counts.failed) + "\n";
  metric("porodem_job_duration_seconds", "histogram",
         "Wall time of computed (not reused) succeeded jobs.");
  for (std::size_t i = 0; i < m.duration_bucket_le.size(); ++i)
    s += "porodem_job_duration_seconds_bucket{le=\"" + num(m.duration_bucket_le[i]) + "\"} " +
         std::to_string(m.duration_bucket_count[i]) + "\n";
  s += "porodem_job_duration_seconds_bucket{le=\"+Inf\"} " + std::to_string(m.duration_count) + "\n";
  s += "porodem_job_duration_seconds_sum " + num(m.duration_sum_s) + "\n";
  s += "porodem_job_duration_seconds_count " + std::to_string(m.duration_count) + "\n";
  metric("porodem_job_resumes_total", "counter",
         "Runs that continued a checkpoint instead of starting from step 0 (all time).");
  s += "porodem_job_resumes_total " + std::to_string(m.resumes) + "\n";
  metric("porodem_jobs_resumed_total", "counter", "Jobs that resumed from a checkpoint at least once.");
  s += "porodem_jobs_resumed_total " + std::to_string(m.resumed_jobs) + "\n";
  metric("porodem_jobs_stalled", "gauge",
         "Running jobs whose progress has not moved for the service's stall time.");
  s += "porodem_jobs_stalled " + std::to_string(service_.stalled_count()) + "\n";
  const StorageState st = service_.storage();
  metric("porodem_data_free_bytes", "gauge", "Free space on the data folder's file system.");
  s += "porodem_data_free_bytes " + std::to_string(st.free_bytes) + "\n";
  metric("porodem_data_min_free_bytes", "gauge", "Below this free space new jobs are refused (507).");
  s += "porodem_data_min_free_bytes " + std::to_string(st.min_free_bytes) + "\n";
  metric("porodem_results_bytes", "gauge", "Size of the result files (recounted every 10 s).");
  s += "porodem_results_bytes " + std::to_string(st.results_bytes) + "\n";
  metric("porodem_event_subscribers", "gauge", "Open event streams.");
  s += "porodem_event_subscribers " + std::to_string(service_.events().subscribers()) + "\n";
  metric("porodem_http_responses_total", "counter", "API responses by status class (this process).");
  s += "porodem_http_responses_total{class=\"2xx\"} " + std::to_string(responses_2xx_.load()) + "\n";
  s += "porodem_http_responses_total{class=\"4xx\"} " + std::to_string(responses_4xx_.load()) + "\n";
  s += "porodem_http_responses_total{class=\"5xx\"} " + std::to_string(responses_5xx_.load()) + "\n";
  return Response::text(200, s, "text/plain; version=0.0.4; charset=utf-8");
}

}  // namespace porodem::api
