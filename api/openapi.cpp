// The OpenAPI 3 document served at /api/v1/openapi.json. The parameter schema comes from
// the field table (parameters_schema()), so the document cannot drift from validation.
#include "api/api.hpp"
#include "api/code_samples.hpp"
#include "jobs/calibration.hpp"
#include "jobs/reproduction.hpp"
#include "jobs/result_layout.hpp"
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

// A service started without a token checks none on writes, and a validating proxy in front
// of it must not demand one. OpenAPI 3 says "optional" with the empty requirement {} among
// the alternatives; bearer stays beside it, rather than no security at all ([] as on reads),
// because such a service accepts a token and ignores it: a client generated from this
// document can still send one, and goes on working once the service is given a token. No
// 401 either: that service never answers it.
void declare_token_optional(json& paths) {
  for (auto& [path, item] : paths.items())
    for (auto& [method, op] : item.items())
      if (method != "get") {
        op["security"] = json::array({json::object(), {{"bearer", json::array()}}});
        op["responses"].erase("401");
      }
}

}  // namespace

json openapi_document(bool token_required) {
  const json any_object = {{"type", "object"}};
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
                                                               "succeeded job exists"}}},
                                {"checkpoint_interval_s",
                                 {{"type", "number"}, {"nullable", true}, {"minimum", 0}, {"maximum", 86400},
                                  {"description", "wall seconds between two checkpoints (null: the "
                                                  "server's --checkpoint-interval; 0: only when "
                                                  "interrupted); an interrupted job resumes from its latest"}}},
                                {"keep_final_state",
                                 {{"type", "boolean"}, {"default", false},
                                  {"description", "keep the end state, so that POST "
                                                  "/api/v1/jobs/{id}/continue can take the run further "
                                                  "(such a job never shares another's result)"}}}}}}})}};
  schemas["ContinueRequest"] = {
      {"type", "object"},
      {"additionalProperties", false},
      {"description", "the new end condition (at least one of the two); the rest of the job's "
                      "inputs are kept"},
      {"properties",
       {{"max_strain_percent", {{"type", "number"}, {"description", "larger than the strain the job ended at"}}},
        {"stop_stress_fraction", {{"type", "number"}, {"description", "0: never stop on softening"}}},
        {"keep_final_state", {{"type", "boolean"}, {"default", false}}},
        {"time_limit_s", {{"type", "number"}, {"nullable", true}}}}}};
  schemas["Progress"] = {
      {"type", "object"},
      {"properties", {{"fraction", {{"type", "number"}}}, {"strain_percent", {{"type", "number"}}},
                      {"stress_mpa", {{"type", "number"}}}, {"steps", {{"type", "integer"}}},
                      {"steps_per_s", {{"type", "number"}}}, {"eta_s", {{"type", "number"}}}}},
      {"required", {"fraction", "strain_percent", "stress_mpa", "steps", "steps_per_s", "eta_s"}}};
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
        {"attempts", {{"type", "integer"}}},
        {"stalled", {{"type", "boolean"}, {"description", "running, but no progress for the stall time"}}},
        {"purged", {{"type", "boolean"},
                    {"description", "its result files were deleted (purge or retention); "
                                    "result routes answer 410 result_purged"}}},
        {"purged_at", nullable_str},
        {"checkpoint_interval_s", {{"type", "number"}, {"nullable", true},
                                   {"description", "its own interval; null: the server's"}}},
        {"keep_final_state", {{"type", "boolean"}}},
        {"continues_job", {{"type", "integer"}, {"nullable", true},
                           {"description", "the finished job whose final state it continues"}}},
        {"resumed_from_step", {{"type", "integer"}, {"nullable", true},
                               {"description", "the step its latest run continued from a "
                                               "checkpoint; null: never resumed"}}},
        {"resumes", {{"type", "integer"}, {"description", "runs of this job that resumed a checkpoint"}}}}},
      {"required", {"id", "kind", "status", "progress", "params", "summary", "error", "created_at",
                    "started_at", "finished_at", "study_id", "reused_from", "stalled"}}};
  schemas["JobList"] = {{"type", "object"},
                        {"properties", {{"jobs", {{"type", "array"}, {"items", ref("Job")}}},
                                        {"total", {{"type", "integer"}}},
                                        {"limit", {{"type", "integer"}}},
                                        {"offset", {{"type", "integer"}}}}},
                        {"required", {"jobs", "total", "limit", "offset"}}};
  // The data of the events "status" and "progress" of /events (a "progress" event carries
  // only id, study_id, status, stalled and progress).
  schemas["JobEvent"] = {
      {"type", "object"},
      {"required", {"id", "study_id", "status", "progress"}},
      {"properties", {{"id", {{"type", "integer"}}}, {"study_id", nullable_int},
                      {"status", {{"type", "string"},
                                  {"enum", {"queued", "running", "succeeded", "failed", "cancelled"}}}},
                      {"progress", ref("Progress")}, {"stalled", {{"type", "boolean"}}},
                      {"error", nullable_str}, {"summary", {{"type", "object"}, {"nullable", true}}},
                      {"reused_from", nullable_int}}}};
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
        {"progress", {{"type", "object"}, {"required", {"fraction"}},
                      {"properties", {{"fraction", {{"type", "number"}}}}}}},
        {"created_at", {{"type", "string"}}}}},
      {"required", {"id", "kind", "status", "base", "sweep", "job_count", "counts", "progress", "created_at"}}};
  schemas["StudyList"] = {{"type", "object"},
                          {"required", {"studies", "total", "limit", "offset"}},
                          {"properties", {{"studies", {{"type", "array"}, {"items", ref("Study")}}},
                                          {"total", {{"type", "integer"}}},
                                          {"limit", {{"type", "integer"}}},
                                          {"offset", {{"type", "integer"}}}}}};
  schemas["StudySummary"] = {
      {"type", "object"},
      {"properties",
       {{"axes", {{"type", "array"}, {"items", {{"type", "string"}}}}},
        {"jobs", {{"type", "array"}, {"description", "per job: axes, status and the figures"}}},
        {"groups", {{"type", "array"},
                    {"description", "per combination of the axes but seed: mean, std, min, max of "
                                    "tensile_strength_mpa, strain_at_peak_percent, elastic_modulus_gpa, "
                                    "compressive_strength_mpa (a compression group)"}}},
        {"series", {{"type", "array"},
                    {"description", "f_t against saturation per strain rate (and other axes): "
                                    "the paper's Fig. 10"}}},
        {"counts", any_object},
        {"spread", {{"type", "string"}}}}},
      {"required", {"axes", "jobs", "counts", "groups", "series"}}};
  // The result routes: columns of numbers in SI units (m, Pa, strain as a fraction).
  const json numbers{{"type", "array"}, {"items", {{"type", "number"}}}};
  const json integers{{"type", "array"}, {"items", {{"type", "integer"}}}};
  auto columns = [](std::initializer_list<std::pair<const char*, json>> cols) {
    json props = json::object(), required = json::array();
    for (const auto& [name, schema] : cols) {
      props[name] = schema;
      required.push_back(name);
    }
    return json{{"type", "object"}, {"required", required}, {"properties", props}};
  };
  json curve_data = columns({});
  for (const auto& c : result_layout::curve_columns()) {
    curve_data["properties"][c.name] = std::string_view(c.name).starts_with("broken_") ? integers : numbers;
    curve_data["required"].push_back(c.name);
  }
  schemas["Curve"] = {{"type", "object"},
                      {"required", {"columns", "units", "count", "data"}},
                      {"properties", {{"columns", {{"type", "array"}, {"items", {{"type", "string"}}}}},
                                      {"units", {{"type", "array"}, {"items", {{"type", "string"}}}}},
                                      {"count", {{"type", "integer"}}},
                                      {"data", curve_data}}}};
  const json snapshot_meta = {{"name", {{"type", "string"}}}, {"label", {{"type", "string"}}},
                              {"time", {{"type", "number"}}}, {"strain", {{"type", "number"}}},
                              {"stress", {{"type", "number"}}}};
  json list_item = {{"type", "object"}, {"required", {"name", "label", "time", "strain", "stress", "particles", "fluid"}},
                    {"properties", snapshot_meta}};
  list_item["properties"]["particles"] = {{"type", "integer"}, {"description", "particle count"}};
  list_item["properties"]["fluid"] = {{"type", "boolean"}, {"description", "holds the pore fluid"}};
  schemas["SnapshotList"] = {{"type", "object"},
                             {"required", {"job_id", "snapshots"}},
                             {"properties", {{"job_id", {{"type", "integer"}}},
                                             {"snapshots", {{"type", "array"}, {"items", list_item}}}}}};
  json snapshot = {{"type", "object"}, {"required", {"name", "label", "time", "strain", "stress", "particles", "bonds"}},
                   {"properties", snapshot_meta}};
  snapshot["properties"]["particles"] = columns({{"count", {{"type", "integer"}}}, {"x", numbers}, {"y", numbers},
                                                 {"ux", numbers}, {"uy", numbers}, {"radius", numbers},
                                                 {"role", integers}, {"weak", integers}});
  snapshot["properties"]["bonds"] = columns({{"count", {{"type", "integer"}}}, {"a", integers}, {"b", integers},
                                             {"intact", integers}});
  snapshot["properties"]["fluid"] = columns(
      {{"pores", columns({{"count", {{"type", "integer"}}}, {"a", integers}, {"b", integers}, {"c", integers},
                          {"x", numbers}, {"y", numbers}, {"pressure", numbers}, {"liquid_fraction", numbers},
                          {"vapour_fraction", numbers}, {"velocity_x", numbers}, {"velocity_y", numbers},
                          {"volume", numbers}})},
       {"channels", any_object}});
  snapshot["properties"]["fluid"]["description"] = "wet runs only";
  schemas["Snapshot"] = snapshot;
  schemas["ForceNetwork"] = columns({{"time", {{"type", "number"}}}, {"strain", {{"type", "number"}}},
                                     {"count", {{"type", "integer"}}}, {"particle_a", integers},
                                     {"particle_b", integers}, {"normal_force", numbers},
                                     {"shear_force", numbers}, {"bonded", integers}});
  json field_row = {{"type", "object"}, {"required", {"name", "unit", "description", "group", "default", "type"}},
                    {"properties", {{"name", {{"type", "string"}}}, {"unit", {{"type", "string"}}},
                                    {"description", {{"type", "string"}}}, {"group", {{"type", "string"}}},
                                    {"type", {{"type", "string"}, {"enum", {"number", "integer", "string"}}}},
                                    {"min", {{"type", "number"}}}, {"max", {{"type", "number"}}},
                                    {"choices", {{"type", "array"}, {"items", {{"type", "string"}}}}},
                                    {"nullable", {{"type", "boolean"}}}, {"unset", {{"type", "string"}}},
                                    {"keyword", {{"type", "string"}}},
                                    {"primary", {{"type", "integer"}, {"minimum", 0},
                                                 {"description", "place among the fields a researcher sets every "
                                                                 "time (the forms lead with them), 1 first; 0: not one"}}},
                                    {"paper", {{"type", "string"}, {"description", "the paper's value or values"}}}}}};
  json preset_row = {{"type", "object"}, {"required", {"name", "label", "description", "params", "sweep"}},
                     {"properties", {{"name", {{"type", "string"}}}, {"label", {{"type", "string"}}},
                                     {"description", {{"type", "string"}}}, {"params", any_object},
                                     {"sweep", {{"type", "object"}, {"description", "field -> values; empty: one job"}}}}}};
  schemas["ParameterTable"] = {
      {"type", "object"},
      {"required", {"fields", "presets", "calibration", "limits"}},
      {"properties",
       {{"fields", {{"type", "array"}, {"items", field_row}}},
        {"presets", {{"type", "array"}, {"items", preset_row}, {"description", "the paper's cases, which fill the forms"}}},
        {"calibration", {{"type", "object"}, {"required", {"free", "targets", "limits"}},
                         {"properties", {{"free", {{"type", "array"}, {"items", {{"type", "string"}}}}},
                                         {"targets", {{"type", "array"}, {"items", columns({{"name", {{"type", "string"}}},
                                                                                            {"unit", {{"type", "string"}}},
                                                                                            {"label", {{"type", "string"}}},
                                                                                            {"kind", {{"type", "string"}}}})}}},
                                         {"limits", any_object}}}}},
        {"limits", any_object}}}};
  json free_names = json::array(), target_props = json::object();
  for (const auto& f : free_parameters()) free_names.push_back(std::string(f.name));
  for (const auto& t : calibration_targets())
    target_props[std::string(t.name)] = {{"type", "number"}, {"exclusiveMinimum", true}, {"minimum", 0},
                                         {"description", std::string(t.label) + " [" + std::string(t.unit) + "]"}};
  schemas["CalibrationRequest"] = {
      {"type", "object"},
      {"required", {"free", "targets"}},
      {"additionalProperties", false},
      {"properties",
       {{"base", {{"type", "object"}, {"description", "parameter fields (single values, no seed); the "
                                                      "free parameters start from these"}}},
        {"free", {{"type", "array"}, {"minItems", 1}, {"uniqueItems", true},
                  {"items", {{"type", "string"}, {"enum", free_names}}}}},
        {"targets", {{"type", "object"}, {"minProperties", 1}, {"additionalProperties", false},
                     {"properties", target_props}}},
        {"seeds", {{"type", "array"}, {"minItems", 1}, {"maxItems", kMaxCalibrationSeeds},
                   {"uniqueItems", true}, {"items", {{"type", "integer"}, {"minimum", 0}}},
                   {"default", {1}}}},
        {"tolerance", {{"type", "number"}, {"minimum", kMinCalibrationTolerance},
                       {"maximum", kMaxCalibrationTolerance}, {"default", 0.02},
                       {"description", "relative: every target's mean over the seeds within this"}}},
        {"max_iterations", {{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxCalibrationIterations},
                            {"default", kDefaultCalibrationIterations}}}}}};
  schemas["Calibration"] = {
      {"type", "object"},
      {"properties",
       {{"id", {{"type", "integer"}}},
        {"status", {{"type", "string"}, {"enum", {"running", "succeeded", "failed", "cancelled"}}}},
        {"stop_reason", {{"type", "string"}, {"nullable", true},
                         {"enum", {"converged", "iteration_limit", "unreachable", "jobs_failed", "invalid_request", "cancelled"}}}},
        {"message", nullable_str},
        {"parameters", {{"type", "object"}, {"description", "calibrated values of the free parameters "
                                                            "(the best iteration; the current guess before one is measured)"}}},
        {"result_parameters", {{"type", "object"}, {"description", "base plus the calibrated values: a study's base"}}},
        {"best_iteration", nullable_int},
        {"iterations", {{"type", "array"},
                        {"items", {{"type", "object"},
                                   {"description", "index, from, parameters, studies (kind -> study id), status, "
                                                   "targets (name -> mean, std, min, max, n, error, values per seed), "
                                                   "max_error"}}}}},
        {"seed_scatter", {{"type", "object"}, {"nullable", true},
                          {"description", "per target, the value of each seed at the best iteration"}}},
        {"progress", {{"type", "object"},
                      {"properties", {{"iteration", {{"type", "integer"}}}, {"max_iterations", {{"type", "integer"}}},
                                      {"jobs_done", {{"type", "integer"}}}, {"jobs_total", {{"type", "integer"}}},
                                      {"fraction", {{"type", "number"}}}}}}},
        {"base", any_object}, {"free", {{"type", "array"}, {"items", {{"type", "string"}}}}},
        {"targets", any_object}, {"seeds", {{"type", "array"}, {"items", {{"type", "integer"}}}}},
        {"tolerance", {{"type", "number"}}}, {"max_iterations", {{"type", "integer"}}},
        {"created_at", {{"type", "string"}}}, {"finished_at", nullable_str}}},
      {"required", {"id", "status", "stop_reason", "message", "base", "free", "targets", "seeds", "tolerance",
                    "max_iterations", "parameters", "result_parameters", "best_iteration", "progress",
                    "created_at", "finished_at"}}};
  schemas["CalibrationList"] = {
      {"type", "object"},
      {"required", {"calibrations", "total", "limit", "offset"}},
      {"properties", {{"calibrations", {{"type", "array"}, {"items", ref("Calibration")},
                                        {"description", "each without its iterations"}}},
                      {"total", {{"type", "integer"}}}, {"limit", {{"type", "integer"}}},
                      {"offset", {{"type", "integer"}}}}}};
  schemas["ReproductionRequest"] = {
      {"type", "object"},
      {"additionalProperties", false},
      {"properties",
       {{"quick", {{"type", "boolean"}, {"default", false},
                   {"description", "true: the smoke check (25 x 25 mm, 1.0 1/s, alpha_q 0, 0.5, 1; well under two "
                                   "minutes on two workers); false: the paper's cases on the 50 x 50 mm specimen"}}},
        {"seeds", {{"type", "array"}, {"minItems", 1}, {"maxItems", kMaxReproductionSeeds}, {"uniqueItems", true},
                   {"items", {{"type", "integer"}, {"minimum", 0}}},
                   {"description", "default [1] quick, [1, 2, 3] full"}}},
        {"recompute", {{"type", "boolean"}, {"default", false},
                       {"description", "run every job again instead of sharing identical earlier results"}}}}}};
  const json number_or_null = {{"type", "number"}, {"nullable", true}};
  schemas["ReproductionRow"] = {
      {"type", "object"},
      {"required", {"id", "figure", "case", "paper", "rule", "ours", "verdict", "difference", "difference_text", "job_ids"}},
      {"properties",
       {{"id", {{"type", "string"}}},
        {"figure", {{"type", "string"}, {"description", "the paper's figure or section and the quantity"}}},
        {"case", any_object},
        {"case_text", {{"type", "string"}}},
        {"quantity", {{"type", "string"}}},
        {"unit", {{"type", "string"}}},
        {"paper", {{"type", "object"},
                   {"description", "value, or min and max; text as the paper gives it; source (figure, section)"}}},
        {"rule", {{"type", "string"}}},
        {"ours", {{"type", "object"}, {"nullable", true},
                  {"description", "mean, std (sample, over seeds), min, max, n, values [{seed, job_id, value}]"}}},
        {"verdict", {{"type", "string"}, {"enum", {"agrees", "differs", "pending", "not_run", "no_result"}}}},
        {"difference", number_or_null},
        {"difference_text", {{"type", "string"}}},
        {"job_ids", {{"type", "array"}, {"items", {{"type", "integer"}}}}}}}};
  schemas["Reproduction"] = {
      {"type", "object"},
      {"required", {"id", "quick", "seeds", "status", "studies", "counts", "progress", "verdicts", "solver",
                    "verdict_rule", "report_url", "created_at"}},
      {"properties",
       {{"id", {{"type", "integer"}}},
        {"quick", {{"type", "boolean"}}},
        {"seeds", {{"type", "array"}, {"items", {{"type", "integer"}}}}},
        {"recompute", {{"type", "boolean"}}},
        {"created_at", {{"type", "string"}}},
        {"status", {{"type", "string"}, {"enum", {"queued", "running", "succeeded", "failed", "cancelled"}}}},
        {"studies", {{"type", "object"}, {"additionalProperties", {{"type", "integer"}}},
                     {"description", "plan name (tension, halved_viscosity, permeability) -> study id"}}},
        {"counts", any_object},
        {"progress", {{"type", "object"}, {"required", {"jobs_done", "jobs_total", "fraction"}},
                      {"properties", {{"jobs_done", {{"type", "integer"}}}, {"jobs_total", {{"type", "integer"}}},
                                      {"fraction", {{"type", "number"}}}}}}},
        {"verdicts", {{"type", "object"}, {"additionalProperties", {{"type", "integer"}}},
                      {"description", "rows per verdict"}}},
        {"solver", {{"type", "object"},
                    {"description", "code_version and solver_id of this build; job_solver_ids, job_code_versions of the jobs"}}},
        {"verdict_rule", {{"type", "string"}}},
        {"report_url", {{"type", "string"}}},
        {"rows", {{"type", "array"}, {"items", ref("ReproductionRow")}, {"description", "one reproduction only"}}},
        {"jobs", {{"type", "array"}, {"items", any_object},
                  {"description", "one reproduction only: job_id, study, kind, status, seed, saturation, "
                                  "strain_rate_per_s, liquid_viscosity_pa_s and the figures"}}}}}};
  schemas["ReproductionList"] = {
      {"type", "object"},
      {"required", {"reproductions", "total", "limit", "offset"}},
      {"properties", {{"reproductions", {{"type", "array"}, {"items", ref("Reproduction")},
                                         {"description", "newest first, each without rows and jobs"}}},
                      {"total", {{"type", "integer"}}}, {"limit", {{"type", "integer"}}},
                      {"offset", {{"type", "integer"}}}}}};
  schemas["Error"] = {
      {"type", "object"},
      {"properties",
       {{"error", {{"type", "object"},
                   {"properties", {{"code", {{"type", "string"}}},
                                   {"message", {{"type", "string"}}},
                                   {"field", nullable_str}}}}}}}};

  json paths;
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
  paths["/api/v1/jobs/{id}/curve"]["get"] = get_op(
      "getJobCurve", "results",
      "Stress-strain curve (JSON columns, SI units; CSV with ?format=csv or Accept: text/csv)",
      {{"description", "OK"},
       {"content", {{"application/json", {{"schema", ref("Curve")}}}, {"text/csv", {{"schema", {{"type", "string"}}}}}}}},
      {400, 404, 409, 410}, json::array({id_param("job"), query("format", "string", "json (default) or csv")}));
  paths["/api/v1/jobs/{id}/breaks"]["get"] = get_op(
      "getJobBreaks", "results", "Bond breaks, optionally between two strains", ok_json(any_object),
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
      get_op("getJobSpecimen", "results", "The specimen at t = 0", ok_json(any_object), {404, 409, 410}, job_id);
  paths["/api/v1/jobs/{id}/result.h5"]["get"] = get_op(
      "getJobResultFile", "results", "The HDF5 result file",
      {{"description", "OK"}, {"content", {{"application/x-hdf5", {{"schema", {{"type", "string"}, {"format", "binary"}}}}}}}},
      {404, 409, 410}, job_id);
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
  paths["/api/v1/events"]["get"] = get_op(
      "followEvents", "service",
      "Live events (Server-Sent Events: event status | progress, data: JobEvent; event calibration, data: Calibration)",
      {{"description", "an event stream"}, {"content", {{"text/event-stream", {{"schema", {{"type", "string"}}}}}}}},
      {400, 404},
      json::array({query("job", "integer", "only this job"), query("study", "integer", "only this study"),
                   query("calibration", "integer", "only this calibration (its calibration events)")}));
  paths["/api/v1/openapi.json"]["get"] =
      get_op("getOpenApi", "service", "This document", ok_json(any_object), {});
  paths["/api/v1/parameters"]["get"] =
      get_op("getParameters", "service",
             "The parameter table: units, defaults, ranges, groups; and the limits", ok_json(ref("ParameterTable")), {});
  paths["/healthz"]["get"] = get_op("getHealth", "service", "Health", ok_json(any_object), {});
  paths["/metrics"]["get"] = get_op(
      "getMetrics", "service", "Prometheus metrics",
      {{"description", "OK"}, {"content", {{"text/plain", {{"schema", {{"type", "string"}}}}}}}}, {});

  add_code_samples(paths);
  if (!token_required) declare_token_optional(paths);

  const json tags = json::array(
      {{{"name", "jobs"}, {"description", "single tension or permeability tests"}},
       {{"name", "results"}, {"description", "what a succeeded job computed: curve, breaks, snapshots, files"}},
       {{"name", "studies"}, {"description", "parameter studies: a base set and sweep axes"}},
       {{"name", "calibrations"}, {"description", "micro-parameters iterated until E, f_t, ... match targets"}},
       {{"name", "reproductions"}, {"description", "the paper's cases run as studies, beside the paper's figures"}},
       {{"name", "service"}, {"description", "events, parameters, this document, health and metrics"}}});
  return {{"openapi", "3.0.3"},
          {"info", {{"title", "PoroDEM job service"},
                    {"version", code_version()},
                    {"license", {{"name", "MIT"}, {"url", "https://opensource.org/licenses/MIT"}}},
                    {"description", std::string("Tension and permeability tests of wet concrete (DEM/CFD). ") +
                                        (token_required
                                             ? "Mutating requests (POST, DELETE) need the bearer "
                                               "token the service was started with."
                                             : "This service was started without a token: "
                                               "mutating requests need none.")}}},
          // Relative: the service that served this document (it listens wherever it was told).
          {"servers", json::array({{{"url", "/"}, {"description", "the service that served this document"}}})},
          {"tags", tags},
          {"paths", paths},
          {"components", {{"schemas", schemas},
                          {"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}}}}};
}

}  // namespace porodem::api
