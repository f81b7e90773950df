// The study routes: /api/v1/studies (list, submit a sweep), /api/v1/studies/{id} (get,
// cancel what is left) and its /summary (JSON or CSV); and the study JSON.
#include "api/api.hpp"

#include <algorithm>

#include "api/route_input.hpp"
#include "jobs/study.hpp"

namespace porodem::api {
namespace {

std::string study_status(const StatusCounts& c) {
  if (c.total() == 0) return "succeeded";
  if (c.queued + c.running > 0)
    return c.running + c.succeeded + c.failed + c.cancelled > 0 ? "running" : "queued";
  if (c.succeeded == c.total()) return "succeeded";
  return c.failed > 0 ? "failed" : "cancelled";
}

}  // namespace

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

Response Api::studies_collection(const Request& r, const Target& t) {
  allow(r, {"GET", "POST"});
  if (is_get(r)) {
    const Page page = query_page(t, options_.max_list);
    auto to_json = [&](const StudyRecord& s) { return study_to_json(s, service_.status_counts(s.id), nullptr); };
    return Response::json(200, page_json("studies", service_.studies(page.limit, page.offset), to_json,
                                         service_.count_studies(), page));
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

}  // namespace porodem::api
