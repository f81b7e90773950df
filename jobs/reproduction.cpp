// The reproduction of the paper: request, plan, rows with verdicts, the JSON the API shows,
// and the figure data read from the result files (reproduction.hpp).
#include "reproduction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include "jobs/job_input.hpp"
#include "jobs/job_service.hpp"
#include "jobs/result_file.hpp"
#include "jobs/study.hpp"
#include "solver/build_stamp.hpp"

namespace porodem {
namespace {

using nlohmann::json;

constexpr double kHalvedViscosityPaS = 5.01e-4;  // half the default mu_q = 10.02e-4 Pa s
constexpr std::int64_t kMaxSeed = 9'000'000'000'000'000;

std::string fmt(double v, int significant = 3) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

// A difference as a reader takes it: two significant digits, whole numbers from 100 up
// (870, not 8.7e+02).
std::string diff_fmt(double v) {
  if (std::abs(v) < 100) return fmt(v, 2);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.0f", v);
  return buf;
}

std::string signed_fmt(double v) {
  std::string s = diff_fmt(v);
  return v > 0 ? "+" + s : s;
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

double param(const JobRecord& j, const char* name, double fallback = 0) {
  const auto it = j.params.find(name);
  return it != j.params.end() && it->is_number() ? it->get<double>() : fallback;
}

bool finished(JobStatus s) {
  return s == JobStatus::succeeded || s == JobStatus::failed || s == JobStatus::cancelled;
}

std::string rate_key(double rate) { return rate < 0.1 ? "0.01" : "1.0"; }
std::string rate_label(double rate) { return fmt(rate) + " 1/s"; }

// ---- rows -----------------------------------------------------------------------------

enum class Compare { relative, range, factor, points, share };

struct SeedValue {
  std::int64_t seed;
  std::int64_t job_id;
  double value;
};

struct Cases {
  const std::vector<ReproductionJob>& jobs;

  // Jobs of the study at this saturation and rate (any when the value is NaN).
  std::vector<const JobRecord*> find(const std::string& study, double saturation, double rate) const {
    std::vector<const JobRecord*> out;
    for (const auto& j : jobs) {
      if (j.study != study) continue;
      if (!std::isnan(saturation) && !same(param(j.job, "saturation"), saturation)) continue;
      if (!std::isnan(rate) && !same(param(j.job, "strain_rate_per_s"), rate)) continue;
      out.push_back(&j.job);
    }
    std::sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->seed < b->seed; });
    return out;
  }
};

std::optional<double> figure_of(const JobRecord& j, const std::string& key) {
  if (j.status != JobStatus::succeeded || !j.summary.is_object()) return std::nullopt;
  const auto it = j.summary.find(key);
  if (it == j.summary.end()) return std::nullopt;
  if (it->is_boolean()) return it->get<bool>() ? 1.0 : 0.0;
  if (!it->is_number()) return std::nullopt;
  const double v = it->get<double>();
  return std::isfinite(v) ? std::optional(v) : std::nullopt;
}

struct Row {
  std::string id, figure, case_text, quantity, unit;
  json case_json;
  Compare compare = Compare::relative;
  double value = 0, lo = 0, hi = 0;  // the paper's single value, or its range
  std::string paper_text, source;
  double tolerance = 0;              // relative, factor, points or share
  std::vector<const JobRecord*> involved;
  std::vector<SeedValue> values;
};

std::vector<SeedValue> singles(const std::vector<const JobRecord*>& js, const std::string& key, double scale) {
  std::vector<SeedValue> out;
  for (const auto* j : js)
    if (auto v = figure_of(*j, key)) out.push_back({j->seed, j->id, *v * scale});
  return out;
}

// Per seed, (a / b - 1) in per cent, where both succeeded; job_id is a's.
std::vector<SeedValue> changes(const std::vector<const JobRecord*>& a, const std::vector<const JobRecord*>& b,
                               const std::string& key) {
  std::vector<SeedValue> out;
  for (const auto* x : a)
    for (const auto* y : b)
      if (x->seed == y->seed) {
        auto vx = figure_of(*x, key), vy = figure_of(*y, key);
        if (vx && vy && *vy != 0) out.push_back({x->seed, x->id, (*vx / *vy - 1.0) * 100.0});
      }
  return out;
}

std::vector<const JobRecord*> both(std::vector<const JobRecord*> a, const std::vector<const JobRecord*>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

json stats_json(const std::vector<SeedValue>& v) {
  if (v.empty()) return nullptr;
  double sum = 0, lo = v.front().value, hi = v.front().value;
  for (const auto& s : v) {
    sum += s.value;
    lo = std::min(lo, s.value);
    hi = std::max(hi, s.value);
  }
  const double mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (const auto& s : v) ss += (s.value - mean) * (s.value - mean);
  const double sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  json values = json::array();
  for (const auto& s : v) values.push_back({{"seed", s.seed}, {"job_id", s.job_id}, {"value", s.value}});
  return {{"mean", mean}, {"std", sd}, {"min", lo}, {"max", hi},
          {"n", v.size()}, {"values", values}};
}

json row_json(const Row& r) {
  json paper = {{"text", r.paper_text}, {"source", r.source}};
  std::string rule;
  switch (r.compare) {
    case Compare::relative:
      paper["value"] = r.value;
      rule = "within " + fmt(r.tolerance * 100) + " % of the paper's value";
      break;
    case Compare::range:
      paper["min"] = r.lo;
      paper["max"] = r.hi;
      rule = "inside the paper's range";
      break;
    case Compare::factor:
      paper["value"] = r.value;
      rule = "within a factor " + fmt(r.tolerance) + " of the paper's value";
      break;
    case Compare::points:
      paper["value"] = r.value;
      rule = "within " + fmt(r.tolerance) + " percentage points of the paper's change";
      break;
    case Compare::share:
      paper["value"] = r.value != 0;
      rule = "on at least " + fmt(r.tolerance * 100) + " % of the seeds";
      break;
  }
  json ids = json::array();
  bool pending = false;
  for (const auto* j : r.involved) {
    ids.push_back(j->id);
    pending = pending || !finished(j->status);
  }
  json out = {{"id", r.id}, {"figure", r.figure}, {"case", r.case_json}, {"case_text", r.case_text},
              {"quantity", r.quantity}, {"unit", r.unit}, {"paper", paper}, {"rule", rule},
              {"ours", stats_json(r.values)}, {"job_ids", ids}, {"difference", nullptr},
              {"difference_text", ""}};
  if (r.involved.empty()) {
    out["verdict"] = "not_run";
    out["difference_text"] = "not in this reproduction's cases";
    return out;
  }
  if (r.values.empty()) {
    out["verdict"] = pending ? "pending" : "no_result";
    out["difference_text"] = pending ? "jobs still running" : "no job of this row succeeded";
    return out;
  }
  const double mean = out["ours"]["mean"].get<double>();
  bool agrees = false;
  double diff = 0;
  std::string text;
  switch (r.compare) {
    case Compare::relative:
      diff = mean / r.value - 1.0;
      agrees = std::abs(diff) <= r.tolerance + 1e-12;
      text = signed_fmt(diff * 100) + " %";
      diff *= 100;
      break;
    case Compare::range:
      if (mean < r.lo) diff = (mean / r.lo - 1.0) * 100;
      else if (mean > r.hi) diff = (mean / r.hi - 1.0) * 100;
      agrees = diff == 0;
      text = agrees ? "inside the range"
                    : signed_fmt(diff) + " % " + (mean < r.lo ? "below " + fmt(r.lo, 4) : "above " + fmt(r.hi, 4));
      break;
    case Compare::factor:
      diff = mean / r.value;
      agrees = diff <= r.tolerance && diff >= 1.0 / r.tolerance;
      text = diff_fmt(diff) + "x the paper's";
      break;
    case Compare::points:
      diff = mean - r.value;
      agrees = std::abs(diff) <= r.tolerance + 1e-12;
      text = signed_fmt(diff) + " percentage points";
      break;
    case Compare::share: {
      std::size_t yes = 0;
      for (const auto& v : r.values) yes += v.value > 0.5 ? 1 : 0;
      diff = mean;
      agrees = mean >= r.tolerance - 1e-12;
      text = std::to_string(yes) + " of " + std::to_string(r.values.size()) + " seeds";
      break;
    }
  }
  out["difference"] = diff;
  out["difference_text"] = text + (pending ? " (so far)" : "");
  out["verdict"] = pending ? "pending" : agrees ? "agrees" : "differs";
  return out;
}

json case_of(const std::string& study, std::optional<double> saturation, std::optional<double> rate) {
  json c = {{"study", study}};
  if (saturation) c["saturation"] = *saturation;
  if (rate) c["strain_rate_per_s"] = *rate;
  return c;
}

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

// ---- rows ---------------------------------------------------------------------------------

json reproduction_rows(const std::vector<ReproductionJob>& jobs, const json& ref) {
  const Cases cases{jobs};
  const json& dry = ref.at("dry");
  const json& wet = ref.at("wet_vs_dry_saturated");
  const json& partly = ref.at("partly_saturated").at("mean_pore_pressure_peak_mpa");
  const json& rule = ref.at("verdict_rule");
  const double rel = rule.at("relative_tolerance").get<double>();
  const double points = rule.at("change_tolerance_percent_points").get<double>();
  const double share = rule.at("single_macro_crack_share").get<double>();
  const double speed_factor = rule.at("fluid_speed_factor").get<double>();
  const double perm_factor = rule.at("permeability_factor").get<double>();
  const double nan = std::nan("");

  std::vector<Row> rows;
  auto add = [&](Row r) { rows.push_back(std::move(r)); };

  for (double rate : {0.01, 1.0}) {
    const std::string rk = rate_key(rate);
    const auto dry_jobs = cases.find("tension", 0.0, rate);
    const std::string dry_case = "dry, " + rate_label(rate);
    auto dry_row = [&](const std::string& id, const std::string& figure, const std::string& key, const char* summary_key,
                       double scale, const std::string& quantity, const std::string& unit, Compare how) {
      Row r;
      r.id = "dry_" + id + "_" + (rate < 0.1 ? "qs" : "dyn");
      r.figure = figure;
      r.case_text = dry_case;
      r.case_json = case_of("tension", 0.0, rate);
      r.quantity = quantity;
      r.unit = unit;
      r.compare = how;
      const json& f = dry.at(key);
      r.source = f.value("source", "");
      if (how == Compare::range) {
        r.lo = f.at("min").get<double>();
        r.hi = f.at("max").get<double>();
        r.paper_text = fmt(r.lo, 4) + "-" + fmt(r.hi, 4) + " " + unit;
      } else if (how == Compare::share) {
        r.value = f.at("value").get<bool>() ? 1 : 0;
        r.tolerance = share;
        r.paper_text = f.at("value").get<bool>() ? "one macro-crack between the flaws" : "none";
      } else {
        r.value = f.at("value").get<double>();
        r.tolerance = rel;
        r.paper_text = fmt(r.value, 4) + " " + unit;
      }
      r.involved = dry_jobs;
      r.values = singles(dry_jobs, summary_key, scale);
      add(std::move(r));
    };
    dry_row("tensile_strength", "Fig. 2: tensile strength f_t", "tensile_strength_mpa", "tensile_strength_mpa", 1,
            "f_t", "MPa", Compare::relative);
    dry_row("elastic_modulus", "Fig. 2: elastic modulus E (extensometer)", "elastic_modulus_gpa",
            "elastic_modulus_gpa", 1, "E", "GPa", Compare::relative);
    dry_row("strain_at_peak", "Fig. 2: strain at peak", "strain_at_peak_percent", "strain_at_peak_percent", 1,
            "strain at peak", "%", Compare::range);
    dry_row("damage_onset", "Fig. 7: onset of micro-cracks", "damage_onset_strain_percent",
            "damage_onset_strain_percent", 1, "strain at damage onset", "%", Compare::relative);
    dry_row("broken_at_peak", "Fig. 7: broken contacts at the peak", "broken_fraction_at_peak_percent",
            "broken_fraction_at_peak", 100, "broken fraction at peak", "%", Compare::relative);
    dry_row("single_macro_crack", "Figs. 3-6: a single macro-crack", "single_macro_crack", "single_macro_crack", 1,
            "single macro-crack", "", Compare::share);

    const auto sat_jobs = cases.find("tension", 1.0, rate);
    auto change_row = [&](const std::string& id, const std::string& figure, const std::string& key,
                          const std::vector<const JobRecord*>& a, const std::vector<const JobRecord*>& b,
                          const char* summary_key, const std::string& quantity, const std::string& case_text,
                          const json& case_json) {
      Row r;
      r.id = id + "_" + (rate < 0.1 ? "qs" : "dyn");
      r.figure = figure;
      r.case_text = case_text;
      r.case_json = case_json;
      r.quantity = quantity;
      r.unit = "%";
      r.compare = Compare::points;
      const json& f = wet.at(key);
      r.value = f.at(rate < 0.1 ? "quasi_static" : "dynamic").get<double>();
      r.paper_text = f.at("text").value(rk, signed_fmt(r.value) + " %");
      r.source = f.value("source", "");
      r.tolerance = points;
      // A change needs both of its cases: with one of them not planned, the row is not run.
      if (!a.empty() && !b.empty()) r.involved = both(a, b);
      r.values = changes(a, b, summary_key);
      add(std::move(r));
    };
    change_row("saturated_strength_change", "Fig. 10: f_t, saturated against dry", "tensile_strength_change_percent",
               sat_jobs, dry_jobs, "tensile_strength_mpa", "f_t change", "alpha_q 1 against dry, " + rate_label(rate),
               case_of("tension", 1.0, rate));
    change_row("saturated_strain_change", "Fig. 10: strain at peak, saturated against dry",
               "strain_at_peak_change_percent", sat_jobs, dry_jobs, "strain_at_peak_percent", "strain at peak change",
               "alpha_q 1 against dry, " + rate_label(rate), case_of("tension", 1.0, rate));
    const auto halved_jobs = cases.find("halved_viscosity", nan, rate);
    change_row("halved_viscosity_change", "Conclusions: f_t with mu_q halved", "halved_viscosity_strength_change_percent",
               halved_jobs, sat_jobs, "tensile_strength_mpa", "f_t change",
               "alpha_q 1, mu_q 5.01e-4 against 10.02e-4 Pa s, " + rate_label(rate),
               case_of("halved_viscosity", 1.0, rate));

    // Mean pore pressure of the saturated specimen (Fig. 16).
    const json& p = wet.at("mean_pore_pressure_mpa");
    auto pressure_row = [&](const std::string& id, const char* summary_key, const std::string& quantity) {
      Row r;
      r.id = id;
      r.figure = "Fig. 16: " + quantity;
      r.case_text = "alpha_q 1, " + rate_label(rate);
      r.case_json = case_of("tension", 1.0, rate);
      r.quantity = quantity;
      r.unit = "MPa";
      r.source = p.value("source", "");
      r.paper_text = p.at("text").value(rk, "");
      if (rate < 0.1) {
        r.compare = Compare::relative;
        r.value = p.at("quasi_static").get<double>();
        r.tolerance = rel;
      } else {
        r.compare = Compare::range;
        r.lo = p.at("dynamic_min").get<double>();
        r.hi = p.at("dynamic_max").get<double>();
      }
      r.involved = sat_jobs;
      r.values = singles(sat_jobs, summary_key, 1);
      add(std::move(r));
    };
    if (rate < 0.1) {
      pressure_row("saturated_mean_pressure_max_qs", "mean_pressure_max_mpa", "largest mean pore pressure");
    } else {
      pressure_row("saturated_mean_pressure_min_dyn", "mean_pressure_min_mpa", "smallest mean pore pressure");
      pressure_row("saturated_mean_pressure_max_dyn", "mean_pressure_max_mpa", "largest mean pore pressure");
    }
    for (const auto& [key, label] : {std::pair<const char*, const char*>{"mean_fluid_speed_max_m_s", "largest mean fluid speed"},
                                     {"max_fluid_speed_at_peak_m_s", "largest fluid speed at the peak"}}) {
      const json& f = wet.at(key);
      Row r;
      r.id = std::string("saturated_") + key + "_" + (rate < 0.1 ? "qs" : "dyn");
      r.figure = std::string("Figs. 17-18: ") + label;
      r.case_text = "alpha_q 1, " + rate_label(rate);
      r.case_json = case_of("tension", 1.0, rate);
      r.quantity = label;
      r.unit = "m/s";
      r.compare = Compare::factor;
      r.value = f.at(rate < 0.1 ? "quasi_static" : "dynamic").get<double>();
      r.tolerance = speed_factor;
      r.paper_text = f.at("text").value(rk, "");
      r.source = f.value("source", "");
      r.involved = sat_jobs;
      r.values = singles(sat_jobs, key, 1);
      add(std::move(r));
    }
    for (const char* sat_key : {"0.3", "0.7"}) {
      const double sat = std::stod(sat_key);
      const auto js = cases.find("tension", sat, rate);
      Row r;
      r.id = std::string("partly_saturated_mean_pressure_max_") + (sat < 0.5 ? "03" : "07") + "_" +
             (rate < 0.1 ? "qs" : "dyn");
      r.figure = "Section 5: mean pore pressure, partly saturated (rate not stated in the paper)";
      r.case_text = "alpha_q " + std::string(sat_key) + ", " + rate_label(rate);
      r.case_json = case_of("tension", sat, rate);
      r.quantity = "largest mean pore pressure";
      r.unit = "MPa";
      r.compare = Compare::relative;
      r.value = partly.at(sat_key).get<double>();
      r.tolerance = rel;
      r.paper_text = partly.at("text").value(sat_key, fmt(r.value, 5) + " MPa");
      r.source = partly.value("source", "");
      r.involved = js;
      r.values = singles(js, "mean_pressure_max_mpa", 1);
      add(std::move(r));
    }
  }
  {
    const json& f = ref.at("permeability").at("permeability_m2");
    const auto js = cases.find("permeability", nan, nan);
    Row r;
    r.id = "permeability";
    r.figure = "Section 3: permeability (Darcy), rigid 10 x 10 mm";
    r.case_text = "pure fluid, Table 1's channels";
    r.case_json = case_of("permeability", std::nullopt, std::nullopt);
    r.quantity = "permeability";
    r.unit = "m2";
    r.compare = Compare::factor;
    r.value = f.at("value").get<double>();
    r.tolerance = perm_factor;
    r.paper_text = fmt(r.value, 2) + " m2";
    r.source = f.value("source", "");
    r.involved = js;
    r.values = singles(js, "permeability_m2", 1);
    add(std::move(r));
  }
  json out = json::array();
  for (const auto& r : rows) out.push_back(row_json(r));
  return out;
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
