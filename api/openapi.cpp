// The OpenAPI 3 document served at /api/v1/openapi.json. The parameter schema comes from
// the field table (parameters_schema()), so the document cannot drift from validation.
#include "api/api.hpp"
#include "solver/simulation.hpp"

namespace porodem::api {
namespace {

using nlohmann::json;

json ref(const std::string& name) { return {{"$ref", "#/components/schemas/" + name}}; }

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
                       : c == 429 ? "queue full; retry after Retry-After seconds"
                                  : "error";
    r[std::to_string(c)] = {{"description", what}, {"content", json_content(ref("Error"))}};
  }
  return r;
}

json id_param(const std::string& what) {
  return {{"name", "id"}, {"in", "path"}, {"required", true},
          {"description", what + " id"}, {"schema", {{"type", "integer"}, {"minimum", 1}}}};
}

json get_op(const std::string& summary, json ok, std::initializer_list<int> errors,
            json params = json::array()) {
  json responses = error_responses(errors);
  responses["200"] = std::move(ok);
  json op = {{"summary", summary}, {"responses", responses}};
  if (!params.empty()) op["parameters"] = std::move(params);
  return op;
}

json ok_json(const json& schema, const std::string& description = "OK") {
  return {{"description", description}, {"content", json_content(schema)}};
}

json query(const std::string& name, const std::string& type, const std::string& description) {
  return {{"name", name}, {"in", "query"}, {"required", false}, {"description", description},
          {"schema", {{"type", type}}}};
}

}  // namespace

json openapi_document() {
  const json any_object = {{"type", "object"}};
  const json bearer = json::array({{{"bearer", json::array()}}});
  json schemas;
  schemas["Parameters"] = parameters_schema();
  schemas["JobRequest"] = {
      {"allOf", json::array({ref("Parameters"),
                             {{"type", "object"},
                              {"properties",
                               {{"kind", {{"type", "string"}, {"enum", {"tension", "permeability"}},
                                          {"default", "tension"}}},
                                {"recompute", {{"type", "boolean"}, {"default", false},
                                               {"description", "run again even when an identical "
                                                               "succeeded job exists"}}}}}}})}};
  schemas["Progress"] = {
      {"type", "object"},
      {"properties", {{"fraction", {{"type", "number"}}}, {"strain_percent", {{"type", "number"}}},
                      {"stress_mpa", {{"type", "number"}}}, {"steps", {{"type", "integer"}}},
                      {"steps_per_s", {{"type", "number"}}}, {"eta_s", {{"type", "number"}}}}}};
  const json nullable_int = {{"type", "integer"}, {"nullable", true}};
  const json nullable_str = {{"type", "string"}, {"nullable", true}};
  schemas["Job"] = {
      {"type", "object"},
      {"properties",
       {{"id", {{"type", "integer"}}},
        {"kind", {{"type", "string"}, {"enum", {"tension", "permeability"}}}},
        {"status", {{"type", "string"},
                    {"enum", {"queued", "running", "succeeded", "failed", "cancelled"}}}},
        {"progress", ref("Progress")},
        {"params", ref("Parameters")},
        {"summary", {{"type", "object"}, {"nullable", true},
                     {"description", "the fields of `porodem run --json`"}}},
        {"error", nullable_str},
        {"created_at", {{"type", "string"}, {"format", "date-time"}}},
        {"started_at", nullable_str},
        {"finished_at", nullable_str},
        {"study_id", nullable_int},
        {"code_version", {{"type", "string"}}},
        {"seed", {{"type", "integer"}}},
        {"reused_from", nullable_int},
        {"attempts", {{"type", "integer"}}}}}};
  schemas["JobList"] = {{"type", "object"},
                        {"properties", {{"jobs", {{"type", "array"}, {"items", ref("Job")}}},
                                        {"total", {{"type", "integer"}}},
                                        {"limit", {{"type", "integer"}}},
                                        {"offset", {{"type", "integer"}}}}}};
  schemas["StudyRequest"] = {
      {"type", "object"},
      {"required", {"sweep"}},
      {"additionalProperties", false},
      {"properties",
       {{"base", {{"type", "object"}, {"description", "parameter fields shared by every job; a list "
                                                      "value makes the field an axis"}}},
        {"sweep", {{"type", "object"},
                   {"description", "parameter field -> list of values; the jobs are the "
                                   "cartesian product"},
                   {"additionalProperties", {{"type", "array"}}}}},
        {"kind", {{"type", "string"}, {"enum", {"tension", "permeability"}}}},
        {"recompute", {{"type", "boolean"}}}}}};
  schemas["Study"] = {
      {"type", "object"},
      {"properties",
       {{"id", {{"type", "integer"}}},
        {"kind", {{"type", "string"}}},
        {"status", {{"type", "string"},
                    {"enum", {"queued", "running", "succeeded", "failed", "cancelled"}}}},
        {"base", any_object},
        {"sweep", any_object},
        {"job_count", {{"type", "integer"}}},
        {"counts", any_object},
        {"job_ids", {{"type", "array"}, {"items", {{"type", "integer"}}}}},
        {"progress", any_object},
        {"created_at", {{"type", "string"}}}}}};
  schemas["StudySummary"] = {
      {"type", "object"},
      {"properties",
       {{"axes", {{"type", "array"}, {"items", {{"type", "string"}}}}},
        {"jobs", {{"type", "array"}, {"description", "per job: axes, status and the figures"}}},
        {"groups", {{"type", "array"},
                    {"description", "per combination of the axes but seed: mean, std, min, max of "
                                    "tensile_strength_mpa, strain_at_peak_percent, elastic_modulus_gpa"}}},
        {"series", {{"type", "array"},
                    {"description", "f_t against saturation per strain rate (and other axes): "
                                    "the paper's Fig. 10"}}}}}};
  schemas["Error"] = {
      {"type", "object"},
      {"properties",
       {{"error", {{"type", "object"},
                   {"properties", {{"code", {{"type", "string"}}},
                                   {"message", {{"type", "string"}}},
                                   {"field", nullable_str}}}}}}}};

  json paths;
  paths["/api/v1/jobs"]["get"] = get_op(
      "List jobs", ok_json(ref("JobList")), {400},
      json::array({query("status", "string", "only jobs in this status"),
                   query("study", "integer", "only jobs of this study"),
                   query("limit", "integer", "at most this many (default 100, max 1000)"),
                   query("offset", "integer", "skip this many")}));
  paths["/api/v1/jobs"]["post"] = {
      {"summary", "Submit a job (the fields of `porodem run --params`)"},
      {"security", bearer},
      {"requestBody", {{"required", true}, {"content", json_content(ref("JobRequest"))}}},
      {"responses", [] {
         json r = error_responses({400, 401, 413, 422, 429});
         r["201"] = ok_json(ref("Job"), "Accepted and stored (or sharing an identical result: reused_from)");
         return r;
       }()}};
  paths["/api/v1/jobs/{id}"]["get"] =
      get_op("One job", ok_json(ref("Job")), {404}, json::array({id_param("job")}));
  paths["/api/v1/jobs/{id}"]["delete"] = {
      {"summary", "Cancel a queued or running job (a running one stops within a second)"},
      {"security", bearer},
      {"parameters", json::array({id_param("job")})},
      {"responses", [&] {
         json r = error_responses({401, 404, 409});
         r["200"] = ok_json(ref("Job"));
         return r;
       }()}};
  const json job_id = json::array({id_param("job")});
  paths["/api/v1/jobs/{id}/curve"]["get"] = get_op(
      "Stress-strain curve (JSON columns, SI units; CSV with ?format=csv or Accept: text/csv)",
      {{"description", "OK"},
       {"content", {{"application/json", {{"schema", any_object}}}, {"text/csv", {{"schema", {{"type", "string"}}}}}}}},
      {404, 409}, json::array({id_param("job"), query("format", "string", "json (default) or csv")}));
  paths["/api/v1/jobs/{id}/breaks"]["get"] = get_op(
      "Bond breaks, optionally between two strains", ok_json(any_object), {400, 404, 409},
      json::array({id_param("job"),
                   query("min_strain", "number", "lowest strain in PERCENT (0.01 = 1e-4)"),
                   query("max_strain", "number", "highest strain in PERCENT")}));
  paths["/api/v1/jobs/{id}/snapshots"]["get"] =
      get_op("Snapshot list", ok_json(any_object), {404, 409}, job_id);
  paths["/api/v1/jobs/{id}/snapshots/{name}"]["get"] = get_op(
      "One snapshot: particles, bonds, pore fluid", ok_json(any_object), {404, 409},
      json::array({id_param("job"), {{"name", "name"}, {"in", "path"}, {"required", true},
                                     {"schema", {{"type", "string"}}}}}));
  paths["/api/v1/jobs/{id}/force_network"]["get"] =
      get_op("Force network at the peak", ok_json(any_object), {404, 409}, job_id);
  paths["/api/v1/jobs/{id}/specimen"]["get"] =
      get_op("The specimen at t = 0", ok_json(any_object), {404, 409}, job_id);
  paths["/api/v1/jobs/{id}/result.h5"]["get"] = get_op(
      "The HDF5 result file",
      {{"description", "OK"}, {"content", {{"application/x-hdf5", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}},
      {404, 409}, job_id);
  paths["/api/v1/studies"]["get"] =
      get_op("List studies", ok_json(any_object), {400},
             json::array({query("limit", "integer", "default 100"), query("offset", "integer", "")}));
  paths["/api/v1/studies"]["post"] = {
      {"summary", "Submit a study: base parameters and sweep axes, expanded to their product"},
      {"security", bearer},
      {"requestBody", {{"required", true}, {"content", json_content(ref("StudyRequest"))}}},
      {"responses", [] {
         json r = error_responses({400, 401, 413, 422, 429});
         r["201"] = ok_json(ref("Study"));
         return r;
       }()}};
  const json study_id = json::array({id_param("study")});
  paths["/api/v1/studies/{id}"]["get"] = get_op("One study", ok_json(ref("Study")), {404}, study_id);
  paths["/api/v1/studies/{id}"]["delete"] = {
      {"summary", "Cancel every queued or running job of the study"},
      {"security", bearer},
      {"parameters", study_id},
      {"responses", [&] {
         json r = error_responses({401, 404});
         r["200"] = ok_json(ref("Study"));
         return r;
       }()}};
  paths["/api/v1/studies/{id}/summary"]["get"] = get_op(
      "Summary table per job and per group, and f_t against saturation", ok_json(ref("StudySummary")),
      {404}, json::array({id_param("study"), query("format", "string", "json (default) or csv")}));
  paths["/api/v1/events"]["get"] = get_op(
      "Live job events (Server-Sent Events: event status | progress, data: JSON)",
      {{"description", "an event stream"}, {"content", {{"text/event-stream", {{"schema", {{"type", "string"}}}}}}}},
      {400, 404},
      json::array({query("job", "integer", "only this job"), query("study", "integer", "only this study")}));
  paths["/api/v1/openapi.json"]["get"] = get_op("This document", ok_json(any_object), {});
  paths["/api/v1/parameters"]["get"] =
      get_op("The parameter table: units, defaults, ranges, groups; and the limits", ok_json(any_object), {});
  paths["/healthz"]["get"] = get_op("Health", ok_json(any_object), {});
  paths["/metrics"]["get"] = get_op(
      "Prometheus metrics",
      {{"description", "OK"}, {"content", {{"text/plain", {{"schema", {{"type", "string"}}}}}}}}, {});

  return {{"openapi", "3.0.3"},
          {"info", {{"title", "PoroDEM job service"},
                    {"version", code_version()},
                    {"description", "Tension and permeability tests of wet concrete (DEM/CFD). "
                                    "Mutating requests need a bearer token when the service "
                                    "was started with one."}}},
          {"paths", paths},
          {"components", {{"schemas", schemas},
                          {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
}

}  // namespace porodem::api
