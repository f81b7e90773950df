// The components' schemas of the OpenAPI document (openapi_sections.hpp), one function per
// subject of the API. The parameter schema comes from the field table (parameters_schema()),
// the curve's columns from the result layout, so neither can drift from what is served.
#include "api/openapi_sections.hpp"

#include <initializer_list>
#include <string_view>
#include <utility>

#include "jobs/calibration/calibration.hpp"
#include "jobs/reproduction/reproduction.hpp"
#include "jobs/results/result_layout.hpp"
#include "solver/parameters.hpp"

namespace porodem::api {
namespace {

using nlohmann::json;

json nullable_int() { return {{"type", "integer"}, {"nullable", true}}; }
json nullable_str() { return {{"type", "string"}, {"nullable", true}}; }

// An object of required columns, each with its schema.
json columns(std::initializer_list<std::pair<const char*, json>> cols) {
  json props = json::object(), required = json::array();
  for (const auto& [name, schema] : cols) {
    props[name] = schema;
    required.push_back(name);
  }
  return json{{"type", "object"}, {"required", required}, {"properties", props}};
}

void job_schemas(json& schemas) {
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
        {"error", nullable_str()},
        {"created_at", {{"type", "string"}, {"format", "date-time"}}},
        {"started_at", nullable_str()},
        {"finished_at", nullable_str()},
        {"study_id", nullable_int()},
        {"code_version", {{"type", "string"}}},
        {"seed", {{"type", "integer"}}},
        {"reused_from", nullable_int()},
        {"attempts", {{"type", "integer"}}},
        {"stalled", {{"type", "boolean"}, {"description", "running, but no progress for the stall time"}}},
        {"purged", {{"type", "boolean"},
                    {"description", "its result files were deleted (purge or retention); "
                                    "result routes answer 410 result_purged"}}},
        {"purged_at", nullable_str()},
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
      {"properties", {{"id", {{"type", "integer"}}}, {"study_id", nullable_int()},
                      {"status", {{"type", "string"},
                                  {"enum", {"queued", "running", "succeeded", "failed", "cancelled"}}}},
                      {"progress", ref("Progress")}, {"stalled", {{"type", "boolean"}}},
                      {"error", nullable_str()}, {"summary", {{"type", "object"}, {"nullable", true}}},
                      {"reused_from", nullable_int()}}}};
}

void study_schemas(json& schemas) {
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
        {"base", any_object()},
        {"sweep", any_object()},
        {"job_count", {{"type", "integer"}}},
        {"counts", any_object()},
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
        {"counts", any_object()},
        {"spread", {{"type", "string"}}}}},
      {"required", {"axes", "jobs", "counts", "groups", "series"}}};
}

// The result routes: columns of numbers in SI units (m, Pa, strain as a fraction).
void result_schemas(json& schemas) {
  const json numbers{{"type", "array"}, {"items", {{"type", "number"}}}};
  const json integers{{"type", "array"}, {"items", {{"type", "integer"}}}};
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
       {"channels", any_object()}});
  snapshot["properties"]["fluid"]["description"] = "wet runs only";
  schemas["Snapshot"] = snapshot;
  schemas["ForceNetwork"] = columns({{"time", {{"type", "number"}}}, {"strain", {{"type", "number"}}},
                                     {"count", {{"type", "integer"}}}, {"particle_a", integers},
                                     {"particle_b", integers}, {"normal_force", numbers},
                                     {"shear_force", numbers}, {"bonded", integers}});
}

void parameter_table_schema(json& schemas) {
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
                                     {"description", {{"type", "string"}}}, {"params", any_object()},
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
                                         {"limits", any_object()}}}}},
        {"limits", any_object()}}}};
}

void calibration_schemas(json& schemas) {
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
        {"message", nullable_str()},
        {"parameters", {{"type", "object"}, {"description", "calibrated values of the free parameters "
                                                            "(the best iteration; the current guess before one is measured)"}}},
        {"result_parameters", {{"type", "object"}, {"description", "base plus the calibrated values: a study's base"}}},
        {"best_iteration", nullable_int()},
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
        {"base", any_object()}, {"free", {{"type", "array"}, {"items", {{"type", "string"}}}}},
        {"targets", any_object()}, {"seeds", {{"type", "array"}, {"items", {{"type", "integer"}}}}},
        {"tolerance", {{"type", "number"}}}, {"max_iterations", {{"type", "integer"}}},
        {"created_at", {{"type", "string"}}}, {"finished_at", nullable_str()}}},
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
}

void reproduction_schemas(json& schemas) {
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
        {"case", any_object()},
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
        {"counts", any_object()},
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
        {"jobs", {{"type", "array"}, {"items", any_object()},
                  {"description", "one reproduction only: job_id, study, kind, status, seed, saturation, "
                                  "strain_rate_per_s, liquid_viscosity_pa_s and the figures"}}}}}};
  schemas["ReproductionList"] = {
      {"type", "object"},
      {"required", {"reproductions", "total", "limit", "offset"}},
      {"properties", {{"reproductions", {{"type", "array"}, {"items", ref("Reproduction")},
                                         {"description", "newest first, each without rows and jobs"}}},
                      {"total", {{"type", "integer"}}}, {"limit", {{"type", "integer"}}},
                      {"offset", {{"type", "integer"}}}}}};
}

}  // namespace

json ref(const std::string& name) { return {{"$ref", "#/components/schemas/" + name}}; }

json any_object() { return {{"type", "object"}}; }

json openapi_schemas() {
  json schemas;
  job_schemas(schemas);
  study_schemas(schemas);
  result_schemas(schemas);
  parameter_table_schema(schemas);
  calibration_schemas(schemas);
  reproduction_schemas(schemas);
  schemas["Error"] = {
      {"type", "object"},
      {"properties",
       {{"error", {{"type", "object"},
                   {"properties", {{"code", {{"type", "string"}}},
                                   {"message", {{"type", "string"}}},
                                   {"field", nullable_str()}}}}}}}};
  return schemas;
}

}  // namespace porodem::api
