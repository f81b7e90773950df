// The rows of a reproduction: each of the paper's figures (docs/paper_reference.json) beside
// ours over the seeds, with a verdict by the reference file's rule (reproduction.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "jobs/reproduction/reproduction.hpp"
#include "jobs/reproduction/reproduction_values.hpp"

namespace porodem {
namespace {

using nlohmann::json;
using namespace reproduction_detail;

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

// The rows of reproduction_rows(), built section by section in the order the header fixes.
class RowBuilder {
 public:
  RowBuilder(const std::vector<ReproductionJob>& jobs, const json& ref)
      : cases_{jobs}, ref_(ref), dry_(ref.at("dry")), wet_(ref.at("wet_vs_dry_saturated")),
        partly_(ref.at("partly_saturated").at("mean_pore_pressure_peak_mpa")) {
    const json& rule = ref.at("verdict_rule");
    rel_ = rule.at("relative_tolerance").get<double>();
    points_ = rule.at("change_tolerance_percent_points").get<double>();
    share_ = rule.at("single_macro_crack_share").get<double>();
    speed_factor_ = rule.at("fluid_speed_factor").get<double>();
    perm_factor_ = rule.at("permeability_factor").get<double>();
  }

  json rows() {
    for (double rate : {0.01, 1.0}) {
      dry_rows(rate);
      change_rows(rate);
      pressure_rows(rate);
      speed_rows(rate);
      partly_saturated_rows(rate);
    }
    permeability_row();
    json out = json::array();
    for (const auto& r : rows_) out.push_back(row_json(r));
    return out;
  }

 private:
  static constexpr double kAny = std::numeric_limits<double>::quiet_NaN();
  static const char* rate_suffix(double rate) { return rate < 0.1 ? "qs" : "dyn"; }

  // A row of one case at one rate (its id, figure and case set by the caller).
  Row case_row(const std::string& case_text, const json& case_json, const std::string& quantity,
               const std::string& unit, Compare how) const {
    Row r;
    r.case_text = case_text;
    r.case_json = case_json;
    r.quantity = quantity;
    r.unit = unit;
    r.compare = how;
    return r;
  }

  void dry_row(double rate, const std::string& id, const std::string& figure, const std::string& key,
               const char* summary_key, double scale, const std::string& quantity, const std::string& unit,
               Compare how) {
    const auto dry_jobs = cases_.find("tension", 0.0, rate);
    Row r = case_row("dry, " + rate_label(rate), case_of("tension", 0.0, rate), quantity, unit, how);
    r.id = "dry_" + id + "_" + rate_suffix(rate);
    r.figure = figure;
    const json& f = dry_.at(key);
    r.source = f.value("source", "");
    if (how == Compare::range) {
      r.lo = f.at("min").get<double>();
      r.hi = f.at("max").get<double>();
      r.paper_text = fmt(r.lo, 4) + "-" + fmt(r.hi, 4) + " " + unit;
    } else if (how == Compare::share) {
      r.value = f.at("value").get<bool>() ? 1 : 0;
      r.tolerance = share_;
      r.paper_text = f.at("value").get<bool>() ? "one macro-crack between the flaws" : "none";
    } else {
      r.value = f.at("value").get<double>();
      r.tolerance = rel_;
      r.paper_text = fmt(r.value, 4) + " " + unit;
    }
    r.involved = dry_jobs;
    r.values = singles(dry_jobs, summary_key, scale);
    rows_.push_back(std::move(r));
  }

  void dry_rows(double rate) {
    dry_row(rate, "tensile_strength", "Fig. 2: tensile strength f_t", "tensile_strength_mpa", "tensile_strength_mpa",
            1, "f_t", "MPa", Compare::relative);
    dry_row(rate, "elastic_modulus", "Fig. 2: elastic modulus E (extensometer)", "elastic_modulus_gpa",
            "elastic_modulus_gpa", 1, "E", "GPa", Compare::relative);
    dry_row(rate, "strain_at_peak", "Fig. 2: strain at peak", "strain_at_peak_percent", "strain_at_peak_percent", 1,
            "strain at peak", "%", Compare::range);
    dry_row(rate, "damage_onset", "Fig. 7: onset of micro-cracks", "damage_onset_strain_percent",
            "damage_onset_strain_percent", 1, "strain at damage onset", "%", Compare::relative);
    dry_row(rate, "broken_at_peak", "Fig. 7: broken contacts at the peak", "broken_fraction_at_peak_percent",
            "broken_fraction_at_peak", 100, "broken fraction at peak", "%", Compare::relative);
    dry_row(rate, "single_macro_crack", "Figs. 3-6: a single macro-crack", "single_macro_crack",
            "single_macro_crack", 1, "single macro-crack", "", Compare::share);
  }

  // The change of a figure from case b to case a, in per cent, against the paper's.
  void change_row(double rate, const std::string& id, const std::string& figure, const std::string& key,
                  const std::vector<const JobRecord*>& a, const std::vector<const JobRecord*>& b,
                  const char* summary_key, const std::string& quantity, const std::string& case_text,
                  const json& case_json) {
    Row r = case_row(case_text, case_json, quantity, "%", Compare::points);
    r.id = id + "_" + rate_suffix(rate);
    r.figure = figure;
    const json& f = wet_.at(key);
    r.value = f.at(rate < 0.1 ? "quasi_static" : "dynamic").get<double>();
    r.paper_text = f.at("text").value(rate_key(rate), signed_fmt(r.value) + " %");
    r.source = f.value("source", "");
    r.tolerance = points_;
    // A change needs both of its cases: with one of them not planned, the row is not run.
    if (!a.empty() && !b.empty()) r.involved = both(a, b);
    r.values = changes(a, b, summary_key);
    rows_.push_back(std::move(r));
  }

  void change_rows(double rate) {
    const auto dry_jobs = cases_.find("tension", 0.0, rate);
    const auto sat_jobs = cases_.find("tension", 1.0, rate);
    const std::string against_dry = "alpha_q 1 against dry, " + rate_label(rate);
    change_row(rate, "saturated_strength_change", "Fig. 10: f_t, saturated against dry",
               "tensile_strength_change_percent", sat_jobs, dry_jobs, "tensile_strength_mpa", "f_t change",
               against_dry, case_of("tension", 1.0, rate));
    change_row(rate, "saturated_strain_change", "Fig. 10: strain at peak, saturated against dry",
               "strain_at_peak_change_percent", sat_jobs, dry_jobs, "strain_at_peak_percent", "strain at peak change",
               against_dry, case_of("tension", 1.0, rate));
    const auto halved_jobs = cases_.find("halved_viscosity", kAny, rate);
    change_row(rate, "halved_viscosity_change", "Conclusions: f_t with mu_q halved",
               "halved_viscosity_strength_change_percent", halved_jobs, sat_jobs, "tensile_strength_mpa", "f_t change",
               "alpha_q 1, mu_q 5.01e-4 against 10.02e-4 Pa s, " + rate_label(rate),
               case_of("halved_viscosity", 1.0, rate));
  }

  // Mean pore pressure of the saturated specimen (Fig. 16).
  void pressure_row(double rate, const std::string& id, const char* summary_key, const std::string& quantity) {
    const json& p = wet_.at("mean_pore_pressure_mpa");
    const auto sat_jobs = cases_.find("tension", 1.0, rate);
    Row r = case_row("alpha_q 1, " + rate_label(rate), case_of("tension", 1.0, rate), quantity, "MPa",
                     rate < 0.1 ? Compare::relative : Compare::range);
    r.id = id;
    r.figure = "Fig. 16: " + quantity;
    r.source = p.value("source", "");
    r.paper_text = p.at("text").value(rate_key(rate), "");
    if (rate < 0.1) {
      r.value = p.at("quasi_static").get<double>();
      r.tolerance = rel_;
    } else {
      r.lo = p.at("dynamic_min").get<double>();
      r.hi = p.at("dynamic_max").get<double>();
    }
    r.involved = sat_jobs;
    r.values = singles(sat_jobs, summary_key, 1);
    rows_.push_back(std::move(r));
  }

  void pressure_rows(double rate) {
    if (rate < 0.1) {
      pressure_row(rate, "saturated_mean_pressure_max_qs", "mean_pressure_max_mpa", "largest mean pore pressure");
    } else {
      pressure_row(rate, "saturated_mean_pressure_min_dyn", "mean_pressure_min_mpa", "smallest mean pore pressure");
      pressure_row(rate, "saturated_mean_pressure_max_dyn", "mean_pressure_max_mpa", "largest mean pore pressure");
    }
  }

  // Fluid speeds of the saturated specimen (Figs. 17-18).
  void speed_rows(double rate) {
    const auto sat_jobs = cases_.find("tension", 1.0, rate);
    for (const auto& [key, label] : {std::pair<const char*, const char*>{"mean_fluid_speed_max_m_s", "largest mean fluid speed"},
                                     {"max_fluid_speed_at_peak_m_s", "largest fluid speed at the peak"}}) {
      const json& f = wet_.at(key);
      Row r = case_row("alpha_q 1, " + rate_label(rate), case_of("tension", 1.0, rate), label, "m/s", Compare::factor);
      r.id = std::string("saturated_") + key + "_" + rate_suffix(rate);
      r.figure = std::string("Figs. 17-18: ") + label;
      r.value = f.at(rate < 0.1 ? "quasi_static" : "dynamic").get<double>();
      r.tolerance = speed_factor_;
      r.paper_text = f.at("text").value(rate_key(rate), "");
      r.source = f.value("source", "");
      r.involved = sat_jobs;
      r.values = singles(sat_jobs, key, 1);
      rows_.push_back(std::move(r));
    }
  }

  void partly_saturated_rows(double rate) {
    for (const char* sat_key : {"0.3", "0.7"}) {
      const double sat = std::stod(sat_key);
      const auto js = cases_.find("tension", sat, rate);
      Row r = case_row("alpha_q " + std::string(sat_key) + ", " + rate_label(rate), case_of("tension", sat, rate),
                       "largest mean pore pressure", "MPa", Compare::relative);
      r.id = std::string("partly_saturated_mean_pressure_max_") + (sat < 0.5 ? "03" : "07") + "_" + rate_suffix(rate);
      r.figure = "Section 5: mean pore pressure, partly saturated (rate not stated in the paper)";
      r.value = partly_.at(sat_key).get<double>();
      r.tolerance = rel_;
      r.paper_text = partly_.at("text").value(sat_key, fmt(r.value, 5) + " MPa");
      r.source = partly_.value("source", "");
      r.involved = js;
      r.values = singles(js, "mean_pressure_max_mpa", 1);
      rows_.push_back(std::move(r));
    }
  }

  void permeability_row() {
    const json& f = ref_.at("permeability").at("permeability_m2");
    const auto js = cases_.find("permeability", kAny, kAny);
    Row r = case_row("pure fluid, Table 1's channels", case_of("permeability", std::nullopt, std::nullopt),
                     "permeability", "m2", Compare::factor);
    r.id = "permeability";
    r.figure = "Section 3: permeability (Darcy), rigid 10 x 10 mm";
    r.value = f.at("value").get<double>();
    r.tolerance = perm_factor_;
    r.paper_text = fmt(r.value, 2) + " m2";
    r.source = f.value("source", "");
    r.involved = js;
    r.values = singles(js, "permeability_m2", 1);
    rows_.push_back(std::move(r));
  }

  const Cases cases_;
  const json& ref_;
  const json& dry_;
  const json& wet_;
  const json& partly_;
  double rel_ = 0, points_ = 0, share_ = 0, speed_factor_ = 0, perm_factor_ = 0;
  std::vector<Row> rows_;
};

}  // namespace

json reproduction_rows(const std::vector<ReproductionJob>& jobs, const json& ref) {
  return RowBuilder(jobs, ref).rows();
}

}  // namespace porodem
