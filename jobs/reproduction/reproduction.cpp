// The reproduction of the paper: request, plan, the JSON the API shows, and the figure data
// read from the result files (reproduction.hpp); the rows with their verdicts are in
// reproduction_rows.cpp.
#include "jobs/reproduction/reproduction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include "jobs/job_input.hpp"
#include "jobs/reproduction/reproduction_values.hpp"
#include "jobs/job_service.hpp"
#include "jobs/results/result_file.hpp"
#include "jobs/study.hpp"
#include "solver/build_stamp.hpp"

namespace porodem {
namespace {

using nlohmann::json;
using namespace reproduction_detail;

constexpr double kHalvedViscosityPaS = 5.01e-4;  // half the default mu_q = 10.02e-4 Pa s
constexpr std::int64_t kMaxSeed = 9'000'000'000'000'000;

}  // namespace

// ---- request and plan -------------------------------------------------------------------

json ReproductionRequest::to_json() const {
  return {{"quick", quick}, {"seeds", seeds}, {"recompute", recompute}};
}

ReproductionRequest parse_reproduction_request(const json& body) {
  if (!body.is_object()) throw InputError("invalid_json", "", "the body must be a JSON object");
  ReproductionRequest r;
  for (const auto& [k, v] : body.items()) {
    if (k == "quick" || k == "recompute") {
      if (!v.is_boolean()) throw InputError("wrong_type", k, k + " must be true or false, got " + v.dump().substr(0, 40));
      (k == "quick" ? r.quick : r.recompute) = v.get<bool>();
    } else if (k == "seeds") {
      if (!v.is_array())
        throw InputError("wrong_type", "seeds", "seeds must be a list of whole numbers, got " + v.dump().substr(0, 40));
      if (v.empty() || v.size() > kMaxReproductionSeeds)
        throw InputError("out_of_range", "seeds",
                         "seeds must list 1 to " + std::to_string(kMaxReproductionSeeds) + " seeds, got " +
                             std::to_string(v.size()));
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string field = "seeds[" + std::to_string(i) + "]";
        if (!v[i].is_number_integer())
          throw InputError("wrong_type", field, field + " must be a whole number, got " + v[i].dump().substr(0, 40));
        const auto s = v[i].get<std::int64_t>();
        if (s < 0 || s > kMaxSeed)
          throw InputError("out_of_range", field, field + " must be in [0, 9e15], got " + v[i].dump());
        if (std::find(r.seeds.begin(), r.seeds.end(), s) != r.seeds.end())
          throw InputError("invalid_value", field, field + ": seed " + std::to_string(s) + " is listed twice");
        r.seeds.push_back(s);
      }
    } else {
      throw InputError("unknown_field", k, "unknown field \"" + k + "\" in a reproduction (quick, seeds, recompute)");
    }
  }
  if (r.seeds.empty()) r.seeds = r.quick ? std::vector<std::int64_t>{1} : std::vector<std::int64_t>{1, 2, 3};
  return r;
}

std::vector<ReproductionStudy> reproduction_plan(const ReproductionRequest& r) {
  const json seeds = r.seeds;
  json base = json::object();
  json rates = {0.01, 1.0};
  json saturations = {0.0, 0.3, 0.5, 0.7, 1.0};
  if (r.quick) {
    base = {{"width_mm", kQuickSpecimenMm}, {"height_mm", kQuickSpecimenMm}};
    rates = {1.0};
    saturations = {0.0, 0.5, 1.0};
  }
  json halved = base;
  halved["saturation"] = 1.0;
  halved["liquid_viscosity_pa_s"] = kHalvedViscosityPaS;
  return {
      {"tension", JobKind::tension, base, {{"saturation", saturations}, {"strain_rate_per_s", rates}, {"seed", seeds}}},
      {"halved_viscosity", JobKind::tension, halved, {{"strain_rate_per_s", rates}, {"seed", seeds}}},
      // The paper's permeability specimen: rigid, 10 x 10 mm (section 3).
      {"permeability", JobKind::permeability, {{"width_mm", 10.0}, {"height_mm", 10.0}}, {{"seed", seeds}}},
  };
}

std::string reproduction_verdict_rule(const json& reference) {
  return reference.value("verdict_rule", json::object()).value("text", "");
}

// ---- the service side ---------------------------------------------------------------------

ReproductionRecord submit_reproduction(JobService& service, const json& body) {
  const ReproductionRequest request = parse_reproduction_request(body);
  const auto plan = reproduction_plan(request);
  // Every study is checked before the first is submitted, and the queue for room for all of
  // them (counting jobs that will share a result as new: the check errs on the safe side).
  std::size_t jobs = 0;
  for (const auto& s : plan) jobs += expand_study(s.base, s.sweep, service.options().max_jobs_per_study).jobs.size();
  const auto queued = static_cast<std::size_t>(
      service.store().count_jobs(JobFilter{JobStatus::queued, std::nullopt, 0, 0}));
  if (queued + jobs > service.options().max_queue)
    throw InputError("queue_full", "",
                     "the queue has no room for the reproduction's " + std::to_string(jobs) + " jobs (" +
                         std::to_string(queued) + " queued, limit " + std::to_string(service.options().max_queue) +
                         "); retry later");
  SubmitOptions how;
  how.recompute = request.recompute;
  json studies = json::object();
  for (const auto& s : plan) studies[s.name] = service.submit_study(s.kind, s.base, s.sweep, how).study.id;
  const auto id = service.store().insert_reproduction(request.to_json(), studies);
  return service.store().reproduction(id).value();
}

std::vector<ReproductionJob> reproduction_jobs(JobService& service, const ReproductionRecord& record) {
  std::vector<ReproductionJob> out;
  if (!record.studies.is_object()) return out;
  // Plan order (the JSON object is sorted by name), then any other name.
  std::vector<std::string> names = {"tension", "halved_viscosity", "permeability"};
  for (const auto& [name, id] : record.studies.items())
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  for (const auto& name : names) {
    const auto it = record.studies.find(name);
    if (it == record.studies.end() || !it->is_number_integer()) continue;
    for (auto& j : service.jobs(JobFilter{std::nullopt, it->get<std::int64_t>(), INT64_MAX, 0}))
      out.push_back({name, std::move(j)});
  }
  return out;
}

json reproduction_to_json(const ReproductionRecord& record, const std::vector<ReproductionJob>& jobs, bool detail) {
  StatusCounts c;
  std::set<std::string> solver_ids, code_versions;
  double running_part = 0;
  for (const auto& j : jobs) {
    switch (j.job.status) {
      case JobStatus::queued: ++c.queued; break;
      case JobStatus::running:
        ++c.running;
        running_part += j.job.progress.fraction;
        break;
      case JobStatus::succeeded: ++c.succeeded; break;
      case JobStatus::failed: ++c.failed; break;
      case JobStatus::cancelled: ++c.cancelled; break;
    }
    if (!j.job.solver_id.empty()) solver_ids.insert(j.job.solver_id);
    if (!j.job.code_version.empty()) code_versions.insert(j.job.code_version);
  }
  const auto total = c.total();
  const auto done = c.succeeded + c.failed + c.cancelled;
  std::string status;
  if (total == 0) status = "succeeded";
  else if (c.queued + c.running > 0) status = c.running + done > 0 ? "running" : "queued";
  else if (c.succeeded == total) status = "succeeded";
  else status = c.failed > 0 ? "failed" : "cancelled";

  const json rows = reproduction_rows(jobs);
  json verdicts = {{"agrees", 0}, {"differs", 0}, {"pending", 0}, {"not_run", 0}, {"no_result", 0}};
  for (const auto& r : rows) verdicts[r["verdict"].get<std::string>()] = verdicts[r["verdict"].get<std::string>()].get<int>() + 1;

  const std::string self = "/api/v1/reproductions/" + std::to_string(record.id);
  json out = {
      {"id", record.id},
      {"quick", record.request.value("quick", false)},
      {"seeds", record.request.value("seeds", json::array())},
      {"recompute", record.request.value("recompute", false)},
      {"created_at", record.created_at},
      {"studies", record.studies},
      {"status", status},
      {"counts", {{"queued", c.queued}, {"running", c.running}, {"succeeded", c.succeeded},
                  {"failed", c.failed}, {"cancelled", c.cancelled}}},
      {"progress", {{"jobs_done", done}, {"jobs_total", total},
                    {"fraction", total ? std::min(1.0, (static_cast<double>(done) + running_part) /
                                                           static_cast<double>(total))
                                       : 1.0}}},
      {"verdicts", verdicts},
      {"solver", {{"code_version", code_version()}, {"solver_id", solver_identity()},
                  {"job_solver_ids", solver_ids}, {"job_code_versions", code_versions}}},
      {"verdict_rule", reproduction_verdict_rule()},
      {"report_url", self + "/report.html"}};
  if (detail) {
    out["rows"] = rows;
    json list = json::array();
    for (const auto& j : jobs) {
      json line = {{"job_id", j.job.id}, {"study", j.study}, {"kind", to_string(j.job.kind)},
                   {"status", to_string(j.job.status)}, {"seed", j.job.seed},
                   {"saturation", param(j.job, "saturation")},
                   {"strain_rate_per_s", param(j.job, "strain_rate_per_s")},
                   {"liquid_viscosity_pa_s", param(j.job, "liquid_viscosity_pa_s")}};
      for (const char* key : {"tensile_strength_mpa", "strain_at_peak_percent", "elastic_modulus_gpa",
                              "mean_pressure_max_mpa", "permeability_m2"}) {
        auto v = figure_of(j.job, key);
        line[key] = v ? json(*v) : json();
      }
      list.push_back(line);
    }
    out["jobs"] = list;
  }
  return out;
}

// ---- figure data from the result files ------------------------------------------------------

namespace {

std::vector<std::size_t> thin(std::size_t n, std::size_t keep_extra, std::size_t limit) {
  std::vector<std::size_t> idx;
  if (n == 0) return idx;
  const std::size_t stride = std::max<std::size_t>(1, (n + limit - 2) / (limit - 1));
  for (std::size_t i = 0; i < n; i += stride) idx.push_back(i);
  if (idx.back() != n - 1) idx.push_back(n - 1);
  if (keep_extra < n && !std::binary_search(idx.begin(), idx.end(), keep_extra)) {
    idx.insert(std::upper_bound(idx.begin(), idx.end(), keep_extra), keep_extra);
  }
  return idx;
}

std::string case_label(const JobRecord& j, const std::string& study) {
  const double sat = param(j, "saturation");
  std::string s = sat == 0 ? "dry" : "alpha_q " + fmt(sat);
  if (study == "halved_viscosity") s += ", mu_q halved";
  return s + ", " + rate_label(param(j, "strain_rate_per_s")) + ", seed " + std::to_string(j.seed);
}

}  // namespace

json reproduction_figures(const std::vector<ReproductionJob>& jobs) {
  json out = {{"curves", json::array()}, {"cracks", json::array()}, {"missing", json::array()}};
  std::optional<std::int64_t> first_seed;
  for (const auto& j : jobs)
    if (j.study == "tension" && (!first_seed || j.job.seed < *first_seed)) first_seed = j.job.seed;
  if (!first_seed) return out;
  for (const auto& rj : jobs) {
    const JobRecord& j = rj.job;
    if (rj.study == "permeability" || j.seed != *first_seed || j.status != JobStatus::succeeded) continue;
    if (j.purged()) {
      out["missing"].push_back("job " + std::to_string(j.id) + ": its result files were purged");
      continue;
    }
    try {
      const ResultFile f = ResultFile::open(j.result_path);
      const json curve = f.curve();
      const auto& data = curve.at("data");
      const auto& strain = data.at("strain");
      const auto& stress = data.at("stress");
      const json* pressure = data.contains("mean_pressure") ? &data.at("mean_pressure") : nullptr;
      std::size_t peak = 0;
      for (std::size_t i = 0; i < stress.size(); ++i)
        if (stress[i].get<double>() > stress[peak].get<double>()) peak = i;
      json c = {{"job_id", j.id}, {"label", case_label(j, rj.study)}, {"study", rj.study},
                {"saturation", param(j, "saturation")}, {"strain_rate_per_s", param(j, "strain_rate_per_s")},
                {"seed", j.seed}, {"strain_percent", json::array()}, {"stress_mpa", json::array()},
                {"mean_pressure_mpa", json::array()}};
      for (std::size_t i : thin(strain.size(), peak, kReportCurvePoints)) {
        c["strain_percent"].push_back(strain[i].get<double>() * 100.0);
        c["stress_mpa"].push_back(stress[i].get<double>() * 1e-6);
        c["mean_pressure_mpa"].push_back(pressure ? (*pressure)[i].get<double>() * 1e-6 : 0.0);
      }
      out["curves"].push_back(std::move(c));

      // Crack patterns: dry and saturated, at each rate (Figs. 3-6, 11-14).
      const double sat = param(j, "saturation");
      if (rj.study != "tension" || !(sat == 0 || same(sat, 1.0))) continue;
      const json spec = f.specimen();
      const json breaks = f.breaks();
      const auto& px = spec.at("particles").at("x");
      const auto& py = spec.at("particles").at("y");
      const auto& pr = spec.at("particles").at("radius");
      const auto& weak = spec.at("particles").at("weak");
      const auto& bd = breaks.at("data");
      const auto& a = bd.at("particle_a");
      const auto& b = bd.at("particle_b");
      const json* macro = bd.contains("macro_crack") ? &bd.at("macro_crack") : nullptr;
      json crack = {{"job_id", j.id}, {"label", case_label(j, rj.study)},
                    {"width_mm", spec.at("width").get<double>() * 1e3},
                    {"height_mm", spec.at("height").get<double>() * 1e3},
                    {"segments", json::array()}, {"weak", json::array()}, {"broken", a.size()}, {"drawn", 0}};
      const std::size_t n = px.size();
      for (std::size_t i = 0; i < n; ++i)
        if (weak[i].get<int>() != 0)
          crack["weak"].push_back({px[i].get<double>() * 1e3, py[i].get<double>() * 1e3, pr[i].get<double>() * 1e3});
      std::size_t drawn = 0;
      for (std::size_t k = 0; k < a.size() && drawn < kReportCrackSegments; ++k) {
        const auto ia = a[k].get<std::size_t>(), ib = b[k].get<std::size_t>();
        if (ia >= n || ib >= n) continue;
        const bool m = macro && k < macro->size() && (*macro)[k].is_boolean() && (*macro)[k].get<bool>();
        crack["segments"].push_back({px[ia].get<double>() * 1e3, py[ia].get<double>() * 1e3,
                                     px[ib].get<double>() * 1e3, py[ib].get<double>() * 1e3, m ? 1 : 0});
        ++drawn;
      }
      crack["drawn"] = drawn;
      out["cracks"].push_back(std::move(crack));
    } catch (const std::exception& e) {
      out["missing"].push_back("job " + std::to_string(j.id) + ": " + e.what());
    }
  }
  return out;
}

}  // namespace porodem
