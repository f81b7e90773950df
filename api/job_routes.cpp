// The job routes: /api/v1/jobs (list, submit), /api/v1/jobs/{id} (get, cancel, purge its
// result files), /continue, and the results of a succeeded job (curve, breaks, snapshots,
// force network, specimen, the HDF5 file); and the job JSON every route shows.
#include "api/api.hpp"

#include <cmath>

#include "api/route_input.hpp"
#include "solver/parameters.hpp"

namespace porodem::api {
namespace {

nlohmann::json or_null(const std::string& s) { return s.empty() ? nlohmann::json() : nlohmann::json(s); }
nlohmann::json or_null(const std::optional<std::int64_t>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json();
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

nlohmann::json Api::job_json(const JobRecord& job) const {
  return job_to_json(job, service_.time_limit_of(job));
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
    const Page page = query_page(t, options_.max_list);
    f.limit = page.limit;
    f.offset = page.offset;
    JobFilter all = f;
    auto to_json = [this](const JobRecord& j) { return job_json(j); };
    return Response::json(200, page_json("jobs", service_.jobs(f), to_json, service_.count_jobs(all), page));
  }
  nlohmann::json body = parse_body(r);
  const JobKind kind = take_kind(body);
  const SubmitOptions how = take_submit_options(body);
  const JobRecord job = service_.submit(kind, body, how);
  Response out = Response::json(201, job_json(job));
  out.headers["Location"] = "/api/v1/jobs/" + std::to_string(job.id);
  return out;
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
  forget_result(service_.job(id)->result_path);
  nlohmann::json out = job_json(*service_.job(id));
  out["purge"] = {{"job_ids", p.job_ids},
                  {"files_deleted", p.files_deleted},
                  {"bytes_freed", p.bytes_freed}};
  return Response::json(200, out);
}

}  // namespace porodem::api
