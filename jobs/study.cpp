#include "jobs/study.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_set>

#include "jobs/job_input.hpp"

namespace porodem {
namespace {

// The figures a study summary reports, as named in summary_to_json().
const std::vector<std::string> kFigures = {"tensile_strength_mpa", "strain_at_peak_percent",
                                           "elastic_modulus_gpa", "compressive_strength_mpa"};

int field_order(const std::string& name) {
  const auto& fields = parameter_fields();
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == name) return static_cast<int>(i);
  return std::numeric_limits<int>::max();
}

InputError too_many_jobs(std::size_t max_jobs) {
  return InputError("too_many_jobs", "sweep",
                    "the sweep expands to more than " + std::to_string(max_jobs) +
                        " jobs (the limit per study)");
}

// The limit is a count of the lists' lengths, applied before any value is checked: a 1 MiB
// body holds 150,000 seeds, and checking those costs the server far more than counting them.
// What is not a non-empty list is left to add_axis, which refuses it naming its field.
void check_job_count(const nlohmann::json& base, const nlohmann::json& sweep,
                     std::size_t max_jobs) {
  std::size_t count = 1;
  auto multiply = [&](const nlohmann::json& list) {
    if (!list.is_array() || list.empty()) return;
    if (list.size() > max_jobs / count) throw too_many_jobs(max_jobs);  // count * size > max
    count *= list.size();
  };
  for (const auto& [k, v] : base.items()) multiply(v);
  for (const auto& [k, v] : sweep.items()) multiply(v);
}

// Two values are the same job when the solver reads them alike: it reads every number as a
// double (3 and 3.0 are one seed, 0 and -0.0 one saturation); a double's dump is its shortest
// round trip, so equal keys mean equal doubles.
std::string job_value_key(const nlohmann::json& v) {
  if (!v.is_number()) return v.dump();
  const double d = v.get<double>();
  return nlohmann::json(d == 0 ? 0.0 : d).dump();
}

void add_axis(std::vector<StudyAxis>& axes, const std::string& name, const nlohmann::json& list,
              const std::string& shown) {
  if (!find_field(name))
    throw InputError("unknown_field", shown,
                     "unknown parameter \"" + name + "\" in " + shown.substr(0, shown.find('.')));
  if (!list.is_array())
    throw InputError("wrong_type", shown, shown + " must be a list of values, got " +
                                              list.dump().substr(0, 60));
  if (list.empty()) throw InputError("invalid_value", shown, shown + " must not be empty");
  for (const auto& a : axes)
    if (a.field == name)
      throw InputError("invalid_value", shown, name + " is given both in base and in sweep");
  StudyAxis axis{name, {}};
  Parameters scratch;
  std::unordered_set<std::string> seen;
  for (const auto& v : list) {
    set_checked_field(scratch, name, v, shown);
    if (!seen.insert(job_value_key(v)).second)
      throw InputError("invalid_value", shown, shown + " lists " + v.dump() + " twice");
    axis.values.push_back(v);
  }
  axes.push_back(std::move(axis));
}

struct Stats {
  std::size_t n = 0;
  double mean = 0, spread = 0, min = 0, max = 0;
};

Stats stats_of(const std::vector<double>& v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.spread = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

nlohmann::json stats_json(const Stats& s) {
  if (s.n == 0) return nullptr;
  return {{"mean", s.mean}, {"std", s.spread}, {"min", s.min}, {"max", s.max}, {"n", s.n}};
}

}  // namespace

nlohmann::json ExpandedStudy::sweep() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& a : axes) j[a.field] = a.values;
  return j;
}

ExpandedStudy expand_study(const nlohmann::json& base, const nlohmann::json& sweep,
                           std::size_t max_jobs) {
  if (!base.is_object())
    throw InputError("wrong_type", "base", "base must be a JSON object of parameter fields");
  if (!sweep.is_object())
    throw InputError("wrong_type", "sweep", "sweep must be a JSON object: field -> list of values");
  check_job_count(base, sweep, max_jobs);
  ExpandedStudy out;
  out.base = nlohmann::json::object();
  Parameters scratch;
  for (const auto& [k, v] : base.items()) {
    if (v.is_array()) {
      add_axis(out.axes, k, v, "base." + k);
    } else {
      set_checked_field(scratch, k, v, "base." + k);
      out.base[k] = v;
    }
  }
  for (const auto& [k, v] : sweep.items()) {
    if (base.contains(k) && !base[k].is_array())
      throw InputError("invalid_value", "sweep." + k, k + " is given both in base and in sweep");
    add_axis(out.axes, k, v, "sweep." + k);
  }
  std::stable_sort(out.axes.begin(), out.axes.end(), [](const StudyAxis& a, const StudyAxis& b) {
    return field_order(a.field) < field_order(b.field);
  });

  std::size_t count = 1;  // at most max_jobs (check_job_count)
  for (const auto& a : out.axes) count *= a.values.size();

  std::vector<std::size_t> index(out.axes.size(), 0);
  for (std::size_t n = 0; n < count; ++n) {
    nlohmann::json fields = out.base;
    std::string where;
    for (std::size_t a = 0; a < out.axes.size(); ++a) {
      fields[out.axes[a].field] = out.axes[a].values[index[a]];
      where += (where.empty() ? "" : ", ") + out.axes[a].field + "=" +
               out.axes[a].values[index[a]].dump();
    }
    try {
      out.jobs.push_back(parse_parameters(fields));
    } catch (const InputError& e) {
      throw InputError(e.code(), e.field(),
                       std::string(e.what()) + (where.empty() ? "" : " (at " + where + ")"));
    }
    for (std::size_t a = out.axes.size(); a-- > 0;) {
      if (++index[a] < out.axes[a].values.size()) break;
      index[a] = 0;
    }
  }
  return out;
}

nlohmann::json study_summary(const StudyRecord& study, const std::vector<JobRecord>& jobs) {
  std::vector<std::string> axes;
  if (study.sweep.is_object())
    for (const auto& [k, v] : study.sweep.items()) axes.push_back(k);
  std::sort(axes.begin(), axes.end(), [](const std::string& a, const std::string& b) {
    return field_order(a) < field_order(b);
  });
  // Groups: every axis but the seed. Series: every axis but the seed and the saturation.
  std::vector<std::string> group_axes, series_axes;
  for (const auto& a : axes) {
    if (a != "seed") group_axes.push_back(a);
    if (a != "seed" && a != "saturation") series_axes.push_back(a);
  }
  auto key_of = [](const JobRecord& j, const std::vector<std::string>& names) {
    nlohmann::json k = nlohmann::json::object();
    for (const auto& n : names) k[n] = j.params.value(n, nlohmann::json());
    return k;
  };

  nlohmann::json rows = nlohmann::json::array();
  std::map<std::string, std::pair<nlohmann::json, std::vector<const JobRecord*>>> groups;
  std::vector<std::string> group_order;
  StatusCounts counts;
  for (const auto& j : jobs) {
    nlohmann::json row = {{"job_id", j.id}, {"status", to_string(j.status)}};
    for (const auto& a : axes) row[a] = j.params.value(a, nlohmann::json());
    for (const auto& f : kFigures)
      row[f] = j.summary.is_object() ? j.summary.value(f, nlohmann::json()) : nlohmann::json();
    rows.push_back(row);
    auto gk = key_of(j, group_axes);
    auto [it, fresh] = groups.try_emplace(gk.dump(), gk, std::vector<const JobRecord*>{});
    if (fresh) group_order.push_back(gk.dump());
    it->second.second.push_back(&j);
    switch (j.status) {
      case JobStatus::queued: ++counts.queued; break;
      case JobStatus::running: ++counts.running; break;
      case JobStatus::succeeded: ++counts.succeeded; break;
      case JobStatus::failed: ++counts.failed; break;
      case JobStatus::cancelled: ++counts.cancelled; break;
    }
  }

  nlohmann::json group_rows = nlohmann::json::array();
  // Series key -> points (saturation, f_t stats), in group order.
  std::map<std::string, std::pair<nlohmann::json, nlohmann::json>> series;
  std::vector<std::string> series_order;
  for (const auto& gkey : group_order) {
    const auto& [key, members] = groups[gkey];
    nlohmann::json g = key;
    g["jobs"] = members.size();
    std::size_t done = 0;
    std::map<std::string, Stats> figure_stats;
    for (const auto& f : kFigures) {
      std::vector<double> values;
      for (const auto* j : members)
        if (j->status == JobStatus::succeeded && j->summary.is_object() &&
            j->summary.contains(f) && j->summary[f].is_number())
          values.push_back(j->summary[f].get<double>());
      done = std::max(done, values.size());
      figure_stats[f] = stats_of(values);
      g[f] = stats_json(figure_stats[f]);
    }
    g["succeeded"] = done;
    group_rows.push_back(g);

    nlohmann::json skey = nlohmann::json::object();
    for (const auto& a : series_axes) skey[a] = key.value(a, nlohmann::json());
    auto [it, fresh] = series.try_emplace(skey.dump(), skey, nlohmann::json::array());
    if (fresh) series_order.push_back(skey.dump());
    const auto& ft = figure_stats["tensile_strength_mpa"];
    const JobRecord* first = members.front();
    it->second.second.push_back(
        {{"saturation", first->params.value("saturation", 0.0)},
         {"tensile_strength_mpa", ft.n ? nlohmann::json(ft.mean) : nlohmann::json()},
         {"tensile_strength_mpa_std", ft.n ? nlohmann::json(ft.spread) : nlohmann::json()},
         {"n", ft.n}});
    // A compression group (issue 22) has f_c instead of f_t.
    if (const auto& fc = figure_stats["compressive_strength_mpa"]; fc.n) {
      it->second.second.back()["compressive_strength_mpa"] = fc.mean;
      it->second.second.back()["compressive_strength_mpa_std"] = fc.spread;
      it->second.second.back()["n"] = fc.n;
    }
  }
  nlohmann::json series_rows = nlohmann::json::array();
  for (const auto& skey : series_order) {
    auto& [key, points] = series[skey];
    std::vector<nlohmann::json> sorted(points.begin(), points.end());
    std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
      return a["saturation"].template get<double>() < b["saturation"].template get<double>();
    });
    nlohmann::json s = key;
    s["points"] = sorted;
    series_rows.push_back(s);
  }
  return {{"study_id", study.id},
          {"axes", axes},
          {"counts", {{"queued", counts.queued}, {"running", counts.running},
                      {"succeeded", counts.succeeded}, {"failed", counts.failed},
                      {"cancelled", counts.cancelled}}},
          {"jobs", rows},
          {"groups", group_rows},
          {"series", series_rows},
          {"spread", "sample standard deviation over the seeds (n - 1); 0 for one job"}};
}

std::string study_summary_csv(const nlohmann::json& summary) {
  std::ostringstream out;
  out.precision(10);
  std::vector<std::string> columns = {"job_id", "status"};
  for (const auto& a : summary.at("axes")) columns.push_back(a.get<std::string>());
  for (const auto& f : kFigures) columns.push_back(f);
  for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << "\n";
  for (const auto& row : summary.at("jobs")) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const auto& v = row.value(columns[i], nlohmann::json());
      out << (i ? "," : "");
      if (v.is_string()) out << v.get<std::string>();
      else if (v.is_number_float()) out << v.get<double>();
      else if (!v.is_null()) out << v.dump();
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace porodem
