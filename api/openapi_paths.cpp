// The paths of the OpenAPI document (openapi_sections.hpp), one function per route group:
// every operation with its operationId, tag, parameters, responses and declared security.
#include "api/openapi_sections.hpp"

#include <initializer_list>
#include <string>
#include <utility>

namespace porodem::api {
namespace {

using nlohmann::json;

json json_content(const json& schema) { return {{"application/json", {{"schema", schema}}}}; }

json error_responses(std::initializer_list<int> codes) {
  json r = json::object();
  for (int c : codes) {
    const char* what = c == 400   ? "invalid input (malformed JSON, wrong type, out of range, unknown field)"
                       : c == 401 ? "missing or wrong bearer token"
                       : c == 404 ? "unknown id or route"
                       : c == 405 ? "method not allowed"
                       : c == 409 ? "not in a state that allows this (e.g. results of an unfinished job)"
                       : c == 413 ? "body larger than the limit"
                       : c == 422 ? "over a limit (particles per job, jobs per study)"
                       : c == 410 ? "the job's result files were purged (code result_purged)"
                       : c == 429 ? "queue full, or too many calibrations running; retry after Retry-After seconds"
                       : c == 500 ? "internal error, or purge_failed: a result file could not be deleted"
                                  : "error";
    r[std::to_string(c)] = {{"description", what}, {"content", json_content(ref("Error"))}};
  }
  return r;
}

json id_param(const std::string& what) {
  return {{"name", "id"}, {"in", "path"}, {"required", true},
          {"description", what + " id"}, {"schema", {{"type", "integer"}, {"minimum", 1}}}};
}

// Reads need no token: security is declared empty on each, so that generators do not send
// one (and lint rules see it declared).
json get_op(const std::string& operation_id, const std::string& tag, const std::string& summary,
            json ok, std::initializer_list<int> errors, json params = json::array()) {
  json responses = error_responses(errors);
  responses["200"] = std::move(ok);
  json op = {{"operationId", operation_id}, {"tags", {tag}}, {"summary", summary},
             {"security", json::array()}, {"responses", responses}};
  if (!params.empty()) op["parameters"] = std::move(params);
  return op;
}

// POST and DELETE: the bearer token, as a service started with one checks it (see
// declare_token_optional for one started without).
json write_op(const std::string& operation_id, const std::string& tag, const std::string& summary,
              json responses) {
  return {{"operationId", operation_id}, {"tags", {tag}}, {"summary", summary},
          {"security", json::array({{{"bearer", json::array()}}})}, {"responses", responses}};
}

json ok_json(const json& schema, const std::string& description = "OK") {
  return {{"description", description}, {"content", json_content(schema)}};
}

json query(const std::string& name, const std::string& type, const std::string& description) {
  return {{"name", name}, {"in", "query"}, {"required", false}, {"description", description},
          {"schema", {{"type", type}}}};
}

void job_paths(json& paths) {
  paths["/api/v1/jobs"]["get"] = get_op(
      "listJobs", "jobs", "List jobs", ok_json(ref("JobList")), {400},
      json::array({query("status", "string", "only jobs in this status"),
                   query("study", "integer", "only jobs of this study"),
                   query("limit", "integer", "at most this many (default 100, max 1000)"),
                   query("offset", "integer", "skip this many")}));
  {
    json op = write_op("submitJob", "jobs", "Submit a job (the fields of `porodem run --params`)",
                       [] {
                         json r = error_responses({400, 401, 413, 422, 429});
                         r["201"] = ok_json(ref("Job"), "Accepted and stored (or sharing an "
                                                        "identical result: reused_from)");
                         return r;
                       }());
    op["requestBody"] = {{"required", true}, {"content", json_content(ref("JobRequest"))}};
    paths["/api/v1/jobs"]["post"] = op;
  }
  const json job_id = json::array({id_param("job")});
  paths["/api/v1/jobs/{id}"]["get"] = get_op("getJob", "jobs", "One job", ok_json(ref("Job")), {404}, job_id);
  paths["/api/v1/jobs/{id}"]["delete"] = write_op(
      "cancelJob", "jobs",
      "Cancel a queued or running job (a running one stops within a second); with "
      "?purge=true, delete a finished job's result files instead and keep the job",
      [] {
        json r = error_responses({400, 401, 404, 409, 500});
        r["200"] = ok_json(ref("Job"));
        return r;
      }());
  {
    json params = job_id;
    params.push_back(query("purge", "boolean",
                           "true: delete the result files (HDF5, XDMF) of a finished job and "
                           "mark it purged (409 job_not_finished while queued or running); "
                           "absent or false: cancel"));
    paths["/api/v1/jobs/{id}"]["delete"]["parameters"] = params;
  }
  {
    json op = write_op("continueJob", "jobs",
                       "Continue a finished job that kept its final state to a later end, as a new "
                       "job (its result equals one run to that end)",
                       [] {
                         json r = error_responses({400, 401, 404, 409, 413, 429});
                         r["201"] = ok_json(ref("Job"), "The continuation, queued");
                         return r;
                       }());
    op["parameters"] = job_id;
    op["requestBody"] = {{"required", true}, {"content", json_content(ref("ContinueRequest"))}};
    paths["/api/v1/jobs/{id}/continue"]["post"] = op;
  }
}

void result_paths(json& paths) {
  const json job_id = json::array({id_param("job")});
  paths["/api/v1/jobs/{id}/curve"]["get"] = get_op(
      "getJobCurve", "results",
      "Stress-strain curve (JSON columns, SI units; CSV with ?format=csv or Accept: text/csv)",
      {{"description", "OK"},
       {"content", {{"application/json", {{"schema", ref("Curve")}}}, {"text/csv", {{"schema", {{"type", "string"}}}}}}}},
      {400, 404, 409, 410}, json::array({id_param("job"), query("format", "string", "json (default) or csv")}));
  paths["/api/v1/jobs/{id}/breaks"]["get"] = get_op(
      "getJobBreaks", "results", "Bond breaks, optionally between two strains", ok_json(any_object()),
      {400, 404, 409, 410},
      json::array({id_param("job"),
                   query("min_strain", "number", "lowest strain in PERCENT (0.01 = 1e-4)"),
                   query("max_strain", "number", "highest strain in PERCENT")}));
  paths["/api/v1/jobs/{id}/snapshots"]["get"] =
      get_op("listJobSnapshots", "results", "Snapshot list", ok_json(ref("SnapshotList")), {404, 409, 410}, job_id);
  paths["/api/v1/jobs/{id}/snapshots/{name}"]["get"] = get_op(
      "getJobSnapshot", "results", "One snapshot: particles, bonds, pore fluid", ok_json(ref("Snapshot")),
      {404, 409, 410},
      json::array({id_param("job"), {{"name", "name"}, {"in", "path"}, {"required", true},
                                     {"description", "snapshot name, as the list shows it"},
                                     {"schema", {{"type", "string"}}}}}));
  paths["/api/v1/jobs/{id}/force_network"]["get"] = get_op(
      "getJobForceNetwork", "results", "Force network at the peak", ok_json(ref("ForceNetwork")), {404, 409, 410}, job_id);
  paths["/api/v1/jobs/{id}/specimen"]["get"] =
      get_op("getJobSpecimen", "results", "The specimen at t = 0", ok_json(any_object()), {404, 409, 410}, job_id);
  paths["/api/v1/jobs/{id}/result.h5"]["get"] = get_op(
      "getJobResultFile", "results", "The HDF5 result file",
      {{"description", "OK"}, {"content", {{"application/x-hdf5", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}},
      {404, 409, 410}, job_id);
}

void study_paths(json& paths) {
  paths["/api/v1/studies"]["get"] =
      get_op("listStudies", "studies", "List studies", ok_json(ref("StudyList")), {400},
             json::array({query("limit", "integer", "at most this many (default 100)"),
                          query("offset", "integer", "skip this many")}));
  {
    json op = write_op("submitStudy", "studies",
                       "Submit a study: base parameters and sweep axes, expanded to their product", [] {
                         json r = error_responses({400, 401, 413, 422, 429});
                         r["201"] = ok_json(ref("Study"));
                         return r;
                       }());
    op["requestBody"] = {{"required", true}, {"content", json_content(ref("StudyRequest"))}};
    op["description"] =
        "The job ids follow the product's order (the last axis fastest); the jobs are queued "
        "longest first, by a relative cost (estimated particles x DEM steps x the pore fluid's "
        "measured cost per particle-step), so that a study does not end on one long job "
        "running alone. Separate submissions keep the order they came in.";
    paths["/api/v1/studies"]["post"] = op;
  }
  const json study_id = json::array({id_param("study")});
  paths["/api/v1/studies/{id}"]["get"] =
      get_op("getStudy", "studies", "One study", ok_json(ref("Study")), {404}, study_id);
  paths["/api/v1/studies/{id}"]["delete"] =
      write_op("cancelStudy", "studies", "Cancel every queued or running job of the study", [] {
        json r = error_responses({401, 404});
        r["200"] = ok_json(ref("Study"));
        return r;
      }());
  paths["/api/v1/studies/{id}"]["delete"]["parameters"] = study_id;
  paths["/api/v1/studies/{id}/summary"]["get"] = get_op(
      "getStudySummary", "studies", "Summary table per job and per group, and f_t against saturation",
      {{"description", "OK"},
       {"content", {{"application/json", {{"schema", ref("StudySummary")}}},
                    {"text/csv", {{"schema", {{"type", "string"}}}}}}}},
      {400, 404}, json::array({id_param("study"), query("format", "string", "json (default) or csv")}));
}

void calibration_paths(json& paths) {
  paths["/api/v1/calibrations"]["get"] =
      get_op("listCalibrations", "calibrations", "List calibrations (without their iterations)",
             ok_json(ref("CalibrationList")), {400},
             json::array({query("limit", "integer", "at most this many (default 100)"),
                          query("offset", "integer", "skip this many")}));
  {
    json op = write_op("submitCalibration", "calibrations",
                       "Start a calibration: free parameters iterated until the targets are met", [] {
                         json r = error_responses({400, 401, 413, 422, 429});
                         r["201"] = ok_json(ref("Calibration"));
                         return r;
                       }());
    op["requestBody"] = {{"required", true}, {"content", json_content(ref("CalibrationRequest"))}};
    paths["/api/v1/calibrations"]["post"] = op;
  }
  const json calibration_id = json::array({id_param("calibration")});
  paths["/api/v1/calibrations/{id}"]["get"] = get_op(
      "getCalibration", "calibrations", "One calibration: status, parameters, every iteration",
      ok_json(ref("Calibration")), {404}, calibration_id);
  paths["/api/v1/calibrations/{id}"]["delete"] = write_op(
      "cancelCalibration", "calibrations", "Stop a running calibration and cancel its current jobs", [] {
        json r = error_responses({401, 404, 409});
        r["200"] = ok_json(ref("Calibration"));
        return r;
      }());
  paths["/api/v1/calibrations/{id}"]["delete"]["parameters"] = calibration_id;
}

void reproduction_paths(json& paths) {
  paths["/api/v1/reproductions"]["get"] =
      get_op("listReproductions", "reproductions", "List reproductions of the paper (newest first)",
             ok_json(ref("ReproductionList")), {400},
             json::array({query("limit", "integer", "at most this many (default 100)"),
                          query("offset", "integer", "skip this many")}));
  {
    json op = write_op("submitReproduction", "reproductions",
                       "Run the paper's cases (studies through the job queue) and compare them with the paper", [] {
                         json r = error_responses({400, 401, 413, 422, 429});
                         r["201"] = ok_json(ref("Reproduction"));
                         return r;
                       }());
    op["requestBody"] = {{"required", true}, {"content", json_content(ref("ReproductionRequest"))}};
    paths["/api/v1/reproductions"]["post"] = op;
  }
  const json reproduction_id = json::array({id_param("reproduction")});
  paths["/api/v1/reproductions/{id}"]["get"] = get_op(
      "getReproduction", "reproductions", "One reproduction: progress, rows with verdicts, every job",
      ok_json(ref("Reproduction")), {404}, reproduction_id);
  paths["/api/v1/reproductions/{id}/report.html"]["get"] = get_op(
      "getReproductionReport", "reproductions",
      "The report: one self-contained HTML file (inline CSS and SVG, no script, nothing loaded)",
      {{"description", "OK"}, {"content", {{"text/html", {{"schema", {{"type", "string"}}}}}}}}, {404},
      reproduction_id);
}

// The service's own routes: events, this document, the parameter table, health, metrics.
void service_paths(json& paths) {
  paths["/api/v1/events"]["get"] = get_op(
      "followEvents", "service",
      "Live events (Server-Sent Events: event status | progress, data: JobEvent; event calibration, data: Calibration)",
      {{"description", "an event stream"}, {"content", {{"text/event-stream", {{"schema", {{"type", "string"}}}}}}}},
      {400, 404},
      json::array({query("job", "integer", "only this job"), query("study", "integer", "only this study"),
                   query("calibration", "integer", "only this calibration (its calibration events)")}));
  paths["/api/v1/openapi.json"]["get"] =
      get_op("getOpenApi", "service", "This document", ok_json(any_object()), {});
  paths["/api/v1/parameters"]["get"] =
      get_op("getParameters", "service",
             "The parameter table: units, defaults, ranges, groups; and the limits", ok_json(ref("ParameterTable")), {});
  paths["/healthz"]["get"] = get_op("getHealth", "service", "Health", ok_json(any_object()), {});
  paths["/metrics"]["get"] = get_op(
      "getMetrics", "service", "Prometheus metrics",
      {{"description", "OK"}, {"content", {{"text/plain", {{"schema", {{"type", "string"}}}}}}}}, {});
}

}  // namespace

json openapi_paths() {
  json paths;
  job_paths(paths);
  result_paths(paths);
  study_paths(paths);
  calibration_paths(paths);
  reproduction_paths(paths);
  service_paths(paths);
  return paths;
}

}  // namespace porodem::api
