// The reproduction report as one self-contained HTML file: inline CSS, inline SVG drawn
// here (line plots with the paper's figures as reference marks, crack patterns), tables
// (reproduction_report.hpp).
#include "jobs/reproduction/reproduction_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "jobs/reproduction/svg_panel.hpp"
#include "jobs/text_utilities.hpp"

namespace porodem {
namespace {

using nlohmann::json;

using svg::Band;
using svg::colour;
using svg::HLine;
using svg::kPaper;
using svg::Legend;
using svg::Line;
using svg::Marker;
using svg::num;
using svg::Panel;
using svg::px;
using svg::svg_of;

// ---- text ---------------------------------------------------------------------------------

std::string text_of(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return "";
  return it->is_string() ? it->get<std::string>() : it->dump();
}

double number_of(const json& j, const char* key, double fallback = NAN) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

std::vector<double> doubles(const json& a) {
  std::vector<double> out;
  if (!a.is_array()) return out;
  for (const auto& v : a) out.push_back(v.is_number() ? v.get<double>() : NAN);
  return out;
}

std::string rate_title(double rate) {
  return (rate < 0.1 ? "quasi-static, " : "dynamic, ") + num(rate, 3) + " 1/s";
}

std::vector<double> rates_of(const json& items, const char* key = "strain_rate_per_s") {
  std::vector<double> rates;
  for (const auto& c : items) {
    const double r = number_of(c, key);
    if (std::isfinite(r) && std::find(rates.begin(), rates.end(), r) == rates.end()) rates.push_back(r);
  }
  std::sort(rates.begin(), rates.end());
  return rates;
}

// ---- the figures --------------------------------------------------------------------------

// The job curves of `curves` at `rate` as lines of `p` against the strain (y: the column
// `y_key`), each in the legend by its label and job; the halved viscosity's dashed.
void add_job_curves(Panel& p, const json& curves, double rate, const char* y_key) {
  std::size_t i = 0;
  for (const auto& c : curves) {
    if (number_of(c, "strain_rate_per_s") != rate) continue;
    Line l{text_of(c, "label") + " (job " + text_of(c, "job_id") + ")", colour(i++), doubles(c.at("strain_percent")),
           doubles(c.at(y_key))};
    if (text_of(c, "study") == "halved_viscosity") l.dashed = true;
    p.legend.push_back({l.label, l.colour, l.dashed});
    p.lines.push_back(std::move(l));
  }
}

std::string stress_strain_svg(const json& figures, const json& ref) {
  const json& dry = ref.at("dry");
  const double ft = dry.at("tensile_strength_mpa").at("value").get<double>();
  const double e_gpa = dry.at("elastic_modulus_gpa").at("value").get<double>();
  const double lo = dry.at("strain_at_peak_percent").at("min").get<double>();
  const double hi = dry.at("strain_at_peak_percent").at("max").get<double>();
  std::vector<Panel> panels;
  for (double rate : rates_of(figures.at("curves"))) {
    Panel p;
    p.title = "sigma_y against eps_y, " + rate_title(rate);
    p.x_label = "vertical strain eps_y [%]";
    p.y_label = "vertical stress sigma_y [MPa]";
    p.y_min = 0;
    p.x_min = 0;
    add_job_curves(p, figures.at("curves"), rate, "stress_mpa");
    // The paper's Fig. 2 as its numbers: f_t, E (a line from the origin to f_t), the
    // strain-at-peak range.
    p.hlines.push_back({ft, kPaper});
    p.bands.push_back({true, lo, hi, kPaper});
    const double eps_at_ft = ft / (e_gpa * 1e3) * 100.0;  // [%]
    p.lines.push_back({"paper: E", kPaper, {0.0, eps_at_ft}, {0.0, ft}, true, 1.3});
    p.legend.push_back({"paper: f_t = " + num(ft) + " MPa (dashed), E = " + num(e_gpa) + " GPa (dashed from 0)", kPaper, true});
    p.legend.push_back({"paper: strain at peak " + num(lo) + "-" + num(hi) + " %", kPaper, false, true});
    panels.push_back(std::move(p));
  }
  return svg_of(panels, "stress-strain curves, ours and the paper's figures");
}

std::string strength_svg(const json& reproduction, const json& ref) {
  const json& jobs = reproduction.value("jobs", json::array());
  const double ft = ref.at("dry").at("tensile_strength_mpa").at("value").get<double>();
  const json& change = ref.at("wet_vs_dry_saturated").at("tensile_strength_change_percent");
  std::vector<Panel> panels;
  json tension = json::array();
  for (const auto& j : jobs)
    if (text_of(j, "study") != "permeability") tension.push_back(j);
  for (double rate : rates_of(tension)) {
    Panel p;
    p.title = "f_t against alpha_q, " + rate_title(rate);
    p.x_label = "initial fluid volume fraction alpha_q [-]";
    p.y_label = "tensile strength f_t [MPa]";
    p.x_min = -0.05;
    p.x_max = 1.1;
    std::map<double, std::vector<double>> by_sat;
    std::vector<double> halved;
    for (const auto& j : tension) {
      if (number_of(j, "strain_rate_per_s") != rate) continue;
      const double v = number_of(j, "tensile_strength_mpa");
      if (!std::isfinite(v)) continue;
      const bool is_halved = text_of(j, "study") == "halved_viscosity";
      const double sat = number_of(j, "saturation");
      (is_halved ? halved : by_sat[sat]).push_back(v);
      p.markers.push_back({sat + (is_halved ? 0.04 : 0.0), v, NAN, NAN, is_halved ? colour(2) : "#8aa2c8",
                           "job " + text_of(j, "job_id") + ", seed " + text_of(j, "seed") + ": " + num(v) + " MPa",
                           true, 2.5});
    }
    Line mean{"ours: mean over seeds", colour(0), {}, {}};
    for (const auto& [sat, vs] : by_sat) {
      double m = 0, lo = vs.front(), hi = vs.front();
      for (double v : vs) m += v, lo = std::min(lo, v), hi = std::max(hi, v);
      m /= static_cast<double>(vs.size());
      mean.x.push_back(sat);
      mean.y.push_back(m);
      p.markers.push_back({sat, m, lo, hi, colour(0),
                           "alpha_q " + num(sat) + ": mean " + num(m) + " MPa, seeds " + num(lo) + "-" + num(hi)});
    }
    p.lines.push_back(mean);
    p.legend.push_back({"ours: mean over the seeds, bar: seed range", colour(0), false, false, true});
    p.legend.push_back({"ours: each seed (hollow)", "#8aa2c8", false, false, true});
    if (!halved.empty()) p.legend.push_back({"ours: mu_q halved, alpha_q 1 (green)", colour(2), false, false, true});
    const double ch = change.at(rate < 0.1 ? "quasi_static" : "dynamic").get<double>();
    p.markers.push_back({0.0, ft, NAN, NAN, kPaper, "paper: dry " + num(ft) + " MPa", false, 5});
    p.markers.push_back({1.0, ft * (1 + ch / 100), NAN, NAN, kPaper,
                         "paper: saturated " + num(ch, 2) + " % against dry", false, 5});
    p.legend.push_back({"paper: dry " + num(ft) + " MPa and saturated " + (ch > 0 ? "+" : "") + num(ch, 2) +
                            " % (section 5, Fig. 10)", kPaper, false, false, true});
    panels.push_back(std::move(p));
  }
  return svg_of(panels, "tensile strength against saturation, ours and the paper's");
}

std::string pressure_svg(const json& figures, const json& ref) {
  const json& p_ref = ref.at("wet_vs_dry_saturated").at("mean_pore_pressure_mpa");
  std::vector<Panel> panels;
  json wet = json::array();
  for (const auto& c : figures.at("curves"))
    if (number_of(c, "saturation") > 0) wet.push_back(c);
  for (double rate : rates_of(wet)) {
    Panel p;
    p.title = "mean pore pressure against eps_y, " + rate_title(rate);
    p.x_label = "vertical strain eps_y [%]";
    p.y_label = "mean pore pressure [MPa]";
    p.x_min = 0;
    add_job_curves(p, wet, rate, "mean_pressure_mpa");
    p.hlines.push_back({0.1, "#888888", true});
    p.legend.push_back({"P0 = 0.1 MPa (initial pressure)", "#888888", true});
    if (rate < 0.1) {
      const double v = p_ref.at("quasi_static").get<double>();
      p.hlines.push_back({v, kPaper, true});
      p.legend.push_back({"paper: " + p_ref.at("text").value("0.01", num(v)) + " (Fig. 16a)", kPaper, true});
    } else {
      p.bands.push_back({false, p_ref.at("dynamic_min").get<double>(), p_ref.at("dynamic_max").get<double>(), kPaper});
      p.legend.push_back({"paper: " + p_ref.at("text").value("1.0", "") + " (Fig. 16b)", kPaper, false, true});
    }
    panels.push_back(std::move(p));
  }
  return svg_of(panels, "mean pore pressure against strain, ours and the paper's");
}

std::string cracks_svg(const json& figures) {
  const json& cracks = figures.at("cracks");
  constexpr double kSide = 250, kGap = 22, kHead = 34, kFoot = 30;
  const std::size_t n = cracks.size();
  const std::size_t per_row = std::min<std::size_t>(n == 0 ? 1 : n, 3);
  const std::size_t rows = n == 0 ? 1 : (n + per_row - 1) / per_row;
  const double cell_w = kSide + kGap, cell_h = kHead + kSide + kFoot;
  const double W = cell_w * static_cast<double>(per_row) + kGap, H = cell_h * static_cast<double>(rows) + 10;
  std::string s = "<svg role=\"img\" aria-label=\"crack patterns: broken bonds\" viewBox=\"0 0 " + px(W) + " " + px(H) +
                  "\" width=\"" + px(W) + "\" height=\"" + px(H) + "\">";
  if (n == 0) s += "<text class=\"legend\" x=\"10\" y=\"24\">no result to draw yet</text>";
  for (std::size_t k = 0; k < n; ++k) {
    const json& c = cracks[k];
    const double wmm = number_of(c, "width_mm", 1), hmm = number_of(c, "height_mm", 1);
    const double scale = kSide / std::max(wmm, hmm);
    const double ox = kGap + cell_w * static_cast<double>(k % per_row), oy = cell_h * static_cast<double>(k / per_row);
    const double bx = ox, by = oy + kHead;
    auto X = [&](double x) { return bx + x * scale; };
    auto Y = [&](double y) { return by + (hmm - y) * scale; };  // y up in the specimen
    s += "<text class=\"ptitle\" x=\"" + px(ox) + "\" y=\"" + px(oy + 14) + "\">" + markup_escape(text_of(c, "label")) + "</text>";
    s += "<text class=\"legend\" x=\"" + px(ox) + "\" y=\"" + px(oy + 28) + "\">job " + markup_escape(text_of(c, "job_id")) + ", " +
         markup_escape(text_of(c, "broken")) + " broken bonds" +
         (number_of(c, "drawn", 0) < number_of(c, "broken", 0) ? " (first " + markup_escape(text_of(c, "drawn")) + " drawn)" : "") +
         "</text>";
    s += "<rect class=\"specimen\" x=\"" + px(bx) + "\" y=\"" + px(by) + "\" width=\"" + px(wmm * scale) + "\" height=\"" +
         px(hmm * scale) + "\"/>";
    for (const auto& w : c.value("weak", json::array()))
      if (w.is_array() && w.size() >= 3)
        s += "<circle cx=\"" + px(X(w[0].get<double>())) + "\" cy=\"" + px(Y(w[1].get<double>())) + "\" r=\"" +
             px(std::max(0.8, w[2].get<double>() * scale)) + "\" fill=\"#bbbbbb\"/>";
    std::string normal, macro;
    for (const auto& g : c.value("segments", json::array())) {
      if (!g.is_array() || g.size() < 5) continue;
      std::string& d = g[4].get<int>() ? macro : normal;
      d += "M" + px(X(g[0].get<double>())) + " " + px(Y(g[1].get<double>())) + "L" + px(X(g[2].get<double>())) + " " +
           px(Y(g[3].get<double>()));
    }
    if (!normal.empty()) s += "<path d=\"" + normal + "\" stroke=\"#e0413a\" stroke-width=\"1.6\" fill=\"none\"/>";
    if (!macro.empty()) s += "<path d=\"" + macro + "\" stroke=\"#7a0d0d\" stroke-width=\"2.4\" fill=\"none\"/>";
    s += "<text class=\"legend\" x=\"" + px(ox) + "\" y=\"" + px(by + kSide + 18) + "\">" + num(wmm, 3) + " x " +
         num(hmm, 3) + " mm; grey: notch particles</text>";
  }
  return s + "</svg>";
}

std::string spread_svg(const json& reproduction, const json& ref) {
  const double ft = ref.at("dry").at("tensile_strength_mpa").at("value").get<double>();
  // Categories: every tension case in plan order (study, rate, saturation).
  struct Key {
    std::string study;
    double rate, sat;
    int rank() const { return study == "tension" ? 0 : 1; }  // the saturation series, then mu_q halved
    bool operator<(const Key& o) const {
      return std::make_tuple(rate, rank(), sat, study) < std::make_tuple(o.rate, o.rank(), o.sat, o.study);
    }
  };
  std::map<Key, std::vector<std::pair<double, std::string>>> cases;
  for (const auto& j : reproduction.value("jobs", json::array())) {
    if (text_of(j, "study") == "permeability") continue;
    const double v = number_of(j, "tensile_strength_mpa");
    auto& list = cases[{text_of(j, "study"), number_of(j, "strain_rate_per_s"), number_of(j, "saturation")}];
    if (std::isfinite(v)) list.push_back({v, "job " + text_of(j, "job_id") + ", seed " + text_of(j, "seed")});
  }
  Panel p;
  p.title = "f_t of every seed, per tension case";
  p.x_label = "";
  p.y_label = "tensile strength f_t [MPa]";
  std::size_t i = 0;
  for (const auto& [k, vs] : cases) {
    p.categories.push_back((k.sat == 0 ? std::string("dry") : "a " + num(k.sat, 2)) +
                           (k.study == "halved_viscosity" ? " mu/2" : "") + (k.rate < 0.1 ? " QS" : " dyn"));
    for (const auto& [v, title] : vs)
      p.markers.push_back({static_cast<double>(i), v, NAN, NAN, colour(k.rate < 0.1 ? 0 : 1), title + ": " + num(v) + " MPa",
                           true, 3});
    ++i;
  }
  p.x_min = -0.6;
  p.x_max = static_cast<double>(std::max<std::size_t>(1, cases.size())) - 0.4;
  p.hlines.push_back({ft, kPaper});
  p.bands.push_back({false, ft * 0.9, ft * 1.1, kPaper});
  p.legend.push_back({"ours, quasi-static: one circle per seed", colour(0), false, false, true});
  p.legend.push_back({"ours, dynamic: one circle per seed", colour(1), false, false, true});
  p.legend.push_back({"paper: dry f_t " + num(ft) + " MPa, band: 10 % either side", kPaper, true});
  std::vector<Panel> panels;
  if (!cases.empty()) panels.push_back(std::move(p));
  return svg_of(panels, "seed spread of the tensile strength");
}

// ---- tables -------------------------------------------------------------------------------

std::string ours_cell(const json& row) {
  const json& o = row.value("ours", json());
  if (!o.is_object()) return "-";
  const bool share = row.value("quantity", "") == "single macro-crack";
  std::string s;
  if (share) {
    s = num(o.value("mean", 0.0) * 100, 3) + " % of seeds";
  } else {
    s = num(o.value("mean", 0.0));
    if (o.value("n", 0) > 1) s += " &plusmn; " + num(o.value("std", 0.0), 2);
    s += " " + markup_escape(row.value("unit", ""));
  }
  s += "<br><small>n = " + std::to_string(o.value("n", 0));
  std::string seeds;
  for (const auto& v : o.value("values", json::array()))
    seeds += (seeds.empty() ? "" : ", ") + std::string("seed ") + text_of(v, "seed") + ": " +
             (share ? std::string(v.value("value", 0.0) > 0.5 ? "yes" : "no") : num(v.value("value", 0.0)));
  if (!seeds.empty()) s += "; " + markup_escape(seeds);
  return s + "</small>";
}

std::string paper_cell(const json& row) {
  const json& p = row.value("paper", json::object());
  return markup_escape(text_of(p, "text")) + "<br><small>" + markup_escape(text_of(p, "source")) + "</small>";
}

std::string jobs_cell(const json& row) {
  std::string s;
  for (const auto& id : row.value("job_ids", json::array()))
    s += "<a href=\"/#/jobs/" + id.dump() + "\">" + id.dump() + "</a> ";
  return s.empty() ? "-" : s;
}

std::string verdict_class(const std::string& v) {
  return v == "agrees" ? "ok" : v == "differs" ? "bad" : "open";
}

const char* kCss = R"css(
body{font:14px/1.45 system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;color:#1b1b1b;margin:0 auto;max-width:1100px;padding:18px 22px}
h1{font-size:1.6em;margin:.2em 0}h2{font-size:1.2em;margin:1.6em 0 .4em;border-bottom:1px solid #ddd}
table{border-collapse:collapse;width:100%;font-size:13px}th,td{border:1px solid #d8d8d8;padding:4px 6px;vertical-align:top;text-align:left}
th{background:#f2f2f2}small{color:#555}code{background:#f4f4f4;padding:0 3px}
.ok{background:#e3f4e6;font-weight:600}.bad{background:#fbe3e0;font-weight:600}.open{background:#f4f1e2}
figure{margin:1em 0;border:1px solid #e2e2e2;padding:8px;overflow-x:auto}figcaption{font-size:13px;color:#333;margin-top:4px}
svg text{font-family:system-ui,sans-serif}.ptitle{font-size:13px;font-weight:600}.tick{font-size:10px;fill:#333}
.alabel{font-size:11px;fill:#222}.legend{font-size:11px;fill:#222}.frame{fill:none;stroke:#999}
.grid{stroke:#ececec}.specimen{fill:#fafafa;stroke:#666}.facts td:first-child{width:28%;font-weight:600}
.summary span{display:inline-block;margin-right:12px;padding:2px 8px;border-radius:3px}
)css";

// ---- the report's sections, in page order -------------------------------------------------

// The document head with the CSS, the title, the status and verdict counts, and what a quick
// reproduction is not.
std::string head_html(const json& r, const std::string& id) {
  const bool quick = r.value("quick", false);
  std::string h = "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>PoroDEM reproduction " + markup_escape(id) +
       "</title><style>" + std::string(kCss) + "</style></head><body>\n";
  h += "<h1>Reproduction " + markup_escape(id) + (quick ? " (quick)" : " (full)") +
       ": Krzaczek, Tejchman and Nitka, wet concrete in tension</h1>\n";
  const json& progress = r.value("progress", json::object());
  const json& verdicts = r.value("verdicts", json::object());
  h += "<p class=\"summary\"><span>status: <b>" + markup_escape(text_of(r, "status")) + "</b></span><span>jobs " +
       text_of(progress, "jobs_done") + " of " + text_of(progress, "jobs_total") + " done</span>";
  for (const char* v : {"agrees", "differs", "pending", "not_run", "no_result"})
    h += "<span class=\"" + verdict_class(v) + "\">" + std::string(v) + ": " + text_of(verdicts, v) + "</span>";
  h += "</p>\n";
  if (quick)
    h += "<p><b>Quick reproduction</b>: a smoke check on small specimens (25 x 25 mm instead of the paper's 50 x 50 "
         "mm), the dynamic rate only and one seed by default. Its figures are not the paper's cases; the rows it did "
         "not run say <code>not_run</code>. The full reproduction is the comparison.</p>\n";
  return h;
}

// The facts a reader needs to trust the numbers: model, versions and solver identities, seeds,
// the studies that ran.
std::string model_and_solver_html(const json& r) {
  const json& solver = r.value("solver", json::object());
  auto list_text = [](const json& a) {
    std::string s;
    for (const auto& v : a) s += (s.empty() ? "" : ", ") + (v.is_string() ? v.get<std::string>() : v.dump());
    return s.empty() ? std::string("-") : s;
  };
  std::string h = "<h2>Model and solver</h2>\n<table class=\"facts\">";
  h += "<tr><td>model</td><td>coupled DEM/CFD of Krzaczek, Tejchman and Nitka as implemented in PoroDEM (docs/MODEL.md), "
       "paper constants (Table 1), nothing fitted to these figures</td></tr>";
  h += "<tr><td>version of the service that built this report</td><td><code>" + markup_escape(text_of(solver, "code_version")) +
       "</code></td></tr>";
  h += "<tr><td>solver identity of this build</td><td><code>" + markup_escape(text_of(solver, "solver_id")) + "</code></td></tr>";
  h += "<tr><td>solver identities of the jobs</td><td><code>" + markup_escape(list_text(solver.value("job_solver_ids", json::array()))) +
       "</code></td></tr>";
  h += "<tr><td>versions of the jobs</td><td><code>" + markup_escape(list_text(solver.value("job_code_versions", json::array()))) +
       "</code></td></tr>";
  h += "<tr><td>seeds</td><td>" + markup_escape(list_text(r.value("seeds", json::array()))) + "</td></tr>";
  h += "<tr><td>created</td><td>" + markup_escape(text_of(r, "created_at")) + "</td></tr>";
  std::string studies;
  const json study_ids = r.value("studies", json::object());  // named: items() of a temporary dangles
  std::vector<std::string> names = {"tension", "halved_viscosity", "permeability"};  // plan order
  for (const auto& [name, sid] : study_ids.items())
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  for (const auto& name : names) {
    if (!study_ids.contains(name)) continue;
    const std::string sid = study_ids[name].dump();
    studies += (studies.empty() ? "" : ", ") + markup_escape(name) + ": study <a href=\"/#/studies/" + sid + "\">" + sid + "</a>";
  }
  h += "<tr><td>studies</td><td>" + studies + "</td></tr></table>\n";
  return h;
}

std::string verdict_rule_html(const json& ref) {
  return "<h2>Verdict rule</h2>\n<p>" + markup_escape(text_of(ref.value("verdict_rule", json::object()), "text")) + "</p><p><small>" +
       markup_escape(text_of(ref.value("verdict_rule", json::object()), "source")) +
       ". A row whose jobs have not all finished is <code>pending</code>; one not in this reproduction's cases "
       "<code>not_run</code>; one without a succeeded job <code>no_result</code>. The paper's values come from "
       "docs/paper_reference.json, each with the figure or section it is read from.</small></p>\n";
}

// The rows this reproduction ran, then (folded, no script needed) the ones it did not.
std::string rows_html(const json& r) {
  const std::string head = "<table><thead><tr><th>figure</th><th>case</th><th>paper</th>"
                           "<th>ours (mean &plusmn; sd over seeds)</th><th>rule</th><th>difference</th><th>verdict</th>"
                           "<th>jobs</th></tr></thead><tbody>\n";
  auto row_html = [&](const json& row) {
    const std::string v = text_of(row, "verdict");
    return "<tr id=\"row-" + markup_escape(text_of(row, "id")) + "\"><td>" + markup_escape(text_of(row, "figure")) + "<br><small>" +
           markup_escape(text_of(row, "quantity")) + "</small></td><td>" + markup_escape(text_of(row, "case_text")) + "</td><td>" +
           paper_cell(row) + "</td><td>" + ours_cell(row) + "</td><td>" + markup_escape(text_of(row, "rule")) + "</td><td>" +
           markup_escape(text_of(row, "difference_text")) + "</td><td class=\"" + verdict_class(v) + "\">" + markup_escape(v) + "</td><td>" +
           jobs_cell(row) + "</td></tr>\n";
  };
  std::string ran, not_ran;
  std::size_t n_not_ran = 0;
  for (const auto& row : r.value("rows", json::array())) {
    if (text_of(row, "verdict") == "not_run") {
      not_ran += row_html(row);
      ++n_not_ran;
    } else {
      ran += row_html(row);
    }
  }
  std::string h = "<h2>Rows: the paper's numbers beside ours</h2>\n";
  h += ran.empty() ? "<p>No row of this reproduction has run.</p>\n" : head + ran + "</tbody></table>\n";
  if (n_not_ran)
    h += "<details><summary>" + std::to_string(n_not_ran) +
         " rows whose cases this reproduction did not run (the paper's value shown)</summary>" + head + not_ran +
         "</tbody></table></details>\n";
  return h;
}

// The five figures (reproduction_report.hpp lists them), then the results that could not be drawn.
std::string figures_html(const json& r, const json& figures, const json& ref) {
  std::string h = "<h2>Figures</h2>\n<p>The paper's curves are not digitised: each plot draws the paper's stated numbers "
       "(dark red) over our curves, so a reader compares shapes with the paper's figures beside this page. Curves are "
       "of the first seed, thinned to at most 400 points each.</p>\n";
  h += "<figure id=\"fig-stress-strain\">" + stress_strain_svg(figures, ref) +
       "<figcaption>Stress against strain (the paper's Figs. 2 and 9), one curve per saturation; dashed: mu_q "
       "halved.</figcaption></figure>\n";
  h += "<figure id=\"fig-strength\">" + strength_svg(r, ref) +
       "<figcaption>Tensile strength against the initial fluid volume fraction (the paper's Fig. 10): our mean with the "
       "seed range, every seed, and the paper's dry and saturated strengths (its change at alpha_q = 1 applied to "
       "2.70 MPa).</figcaption></figure>\n";
  h += "<figure id=\"fig-pressure\">" + pressure_svg(figures, ref) +
       "<figcaption>Volume-weighted mean pore pressure against strain (the paper's Fig. 16), every wet case.</figcaption>"
       "</figure>\n";
  h += "<figure id=\"fig-cracks\">" + cracks_svg(figures) +
       "<figcaption>Crack patterns (the paper's Figs. 3-6 and 11-14): every broken bond as a line between its "
       "particles' initial centres; dark red: the macro-crack cluster. The paper: &quot;a single macrocrack of a "
       "sinusoidal shape between two opposing material flaws&quot; (section 4).</figcaption></figure>\n";
  h += "<figure id=\"fig-spread\">" + spread_svg(r, ref) +
       "<figcaption>Seed spread: the tensile strength of every seed per case (QS: 0.01 1/s, dyn: 1.0 1/s; a: "
       "alpha_q).</figcaption></figure>\n";
  const json& missing = figures.value("missing", json::array());
  if (!missing.empty()) {
    h += "<h2>Results not drawn</h2><ul>";
    for (const auto& m : missing) h += "<li>" + markup_escape(m.is_string() ? m.get<std::string>() : m.dump()) + "</li>";
    h += "</ul>\n";
  }
  return h;
}

// Every job of the reproduction with its parameters and the figures its summary gives.
std::string jobs_html(const json& r) {
  std::string h = "<h2>Every job</h2>\n<table><thead><tr><th>job</th><th>study</th><th>status</th><th>seed</th><th>alpha_q</th>"
       "<th>rate 1/s</th><th>mu_q Pa s</th><th>f_t MPa</th><th>strain at peak %</th><th>E GPa</th><th>largest mean "
       "pore pressure MPa</th><th>permeability m2</th></tr></thead><tbody>\n";
  for (const auto& j : r.value("jobs", json::array())) {
    const bool perm = text_of(j, "study") == "permeability";
    auto cell = [&](const char* k) { return num(number_of(j, k)); };
    h += "<tr><td><a href=\"/#/jobs/" + text_of(j, "job_id") + "\">" + text_of(j, "job_id") + "</a></td><td>" +
         markup_escape(text_of(j, "study")) + "</td><td>" + markup_escape(text_of(j, "status")) + "</td><td>" + markup_escape(text_of(j, "seed")) +
         "</td><td>" + (perm ? "-" : cell("saturation")) + "</td><td>" + (perm ? "-" : cell("strain_rate_per_s")) +
         "</td><td>" + (perm ? "-" : cell("liquid_viscosity_pa_s")) + "</td><td>" + cell("tensile_strength_mpa") +
         "</td><td>" + cell("strain_at_peak_percent") + "</td><td>" + cell("elastic_modulus_gpa") + "</td><td>" +
         cell("mean_pressure_max_mpa") + "</td><td>" + cell("permeability_m2") + "</td></tr>\n";
  }
  h += "</tbody></table>\n";
  return h;
}

// A Markdown table cell: no line breaks, pipes escaped.
std::string md(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

}  // namespace

std::string reproduction_rows_markdown(const json& r) {
  const json& solver = r.value("solver", json::object());
  std::string seeds;
  for (const auto& s : r.value("seeds", json::array())) seeds += (seeds.empty() ? "" : ", ") + s.dump();
  std::string out = "Reproduction " + text_of(r, "id") + (r.value("quick", false) ? " (quick)" : " (full)") +
                    ", seeds " + seeds + ", " + text_of(r, "status") + "; version `" + text_of(solver, "code_version") +
                    "`, solver `" + text_of(solver, "solver_id") + "`.\n\n";
  out += "| figure | case | paper | ours (mean ± sd, n) | difference | verdict |\n";
  out += "| --- | --- | --- | --- | --- | --- |\n";
  std::size_t not_run = 0;
  for (const auto& row : r.value("rows", json::array())) {
    if (text_of(row, "verdict") == "not_run") {
      ++not_run;
      continue;
    }
    const json& o = row.value("ours", json());
    std::string ours = "-";
    if (o.is_object()) {
      const bool share = row.value("quantity", "") == "single macro-crack";
      ours = share ? num(o.value("mean", 0.0) * 100, 3) + " % of seeds"
                   : num(o.value("mean", 0.0)) + (o.value("n", 0) > 1 ? " ± " + num(o.value("std", 0.0), 2) : "") +
                         " " + row.value("unit", "");
      ours += " (" + std::to_string(o.value("n", 0)) + ")";
    }
    out += "| " + md(text_of(row, "figure")) + " | " + md(text_of(row, "case_text")) + " | " +
           md(text_of(row.value("paper", json::object()), "text")) + " | " + md(ours) + " | " +
           md(text_of(row, "difference_text")) + " | " + md(text_of(row, "verdict")) + " |\n";
  }
  if (not_run) out += "\n" + std::to_string(not_run) + " rows not run (their cases are not in this reproduction).\n";
  return out;
}

std::string reproduction_report_html(const json& r, const json& figures, const json& ref) {
  const std::string id = text_of(r, "id");
  std::string h;
  h.reserve(200000);
  h += head_html(r, id);
  h += model_and_solver_html(r);
  h += verdict_rule_html(ref);
  h += rows_html(r);
  h += figures_html(r, figures, ref);
  h += jobs_html(r);
  h += "<p><small>Built by PoroDEM from the stored results (GET /api/v1/reproductions/" + markup_escape(id) +
       "/report.html or <code>porodem reproduce</code>). Links to jobs open in the service's browser front end.</small>"
       "</p>\n</body></html>\n";
  return h;
}

}  // namespace porodem
