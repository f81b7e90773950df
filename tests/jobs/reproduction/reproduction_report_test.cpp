// The HTML report from a known reproduction and known figure data: self-contained (no
// http:// or https://, no script, no external stylesheet or image), one <svg> per figure,
// the rows with their verdicts, the model version and solver identity, text escaped.
#include "jobs/reproduction/reproduction_report.hpp"


#include <gtest/gtest.h>

#include "jobs/reproduction/reproduction.hpp"

namespace porodem {
namespace {

using nlohmann::json;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

ReproductionJob job(std::int64_t id, const std::string& study, double saturation, double rate, double ft) {
  ReproductionJob j;
  j.study = study;
  j.job.id = id;
  j.job.seed = 1;
  j.job.status = JobStatus::succeeded;
  j.job.solver_id = "abc123";
  j.job.code_version = "0.1.0+test";
  j.job.params = {{"saturation", saturation}, {"strain_rate_per_s", rate}, {"seed", 1},
                  {"liquid_viscosity_pa_s", 10.02e-4}};
  j.job.summary = {{"tensile_strength_mpa", ft}, {"elastic_modulus_gpa", 15.0}, {"strain_at_peak_percent", 0.02}};
  return j;
}

json known_reproduction() {
  ReproductionRecord rec;
  rec.id = 7;
  rec.request = {{"quick", true}, {"seeds", {1}}, {"recompute", false}};
  rec.studies = {{"tension", 1}, {"halved_viscosity", 2}, {"permeability", 3}};
  rec.created_at = "2026-12-17T17:00:00.000Z";
  const std::vector<ReproductionJob> jobs = {job(1, "tension", 0.0, 1.0, 2.6), job(2, "tension", 1.0, 1.0, 2.9),
                                             job(3, "halved_viscosity", 1.0, 1.0, 2.8)};
  return reproduction_to_json(rec, jobs, true);
}

json known_figures() {
  json curve = {{"job_id", 1}, {"label", "dry, 1 1/s, seed 1 <b>"}, {"study", "tension"}, {"saturation", 0.0},
                {"strain_rate_per_s", 1.0}, {"seed", 1}, {"strain_percent", {0.0, 0.01, 0.02, 0.03}},
                {"stress_mpa", {0.0, 1.5, 2.6, 1.0}}, {"mean_pressure_mpa", {0.0, 0.0, 0.0, 0.0}}};
  json wet = curve;
  wet["job_id"] = 2;
  wet["label"] = "alpha_q 1, 1 1/s, seed 1";
  wet["saturation"] = 1.0;
  wet["mean_pressure_mpa"] = {0.1, 0.05, 0.003, 0.2};
  json crack = {{"job_id", 1}, {"label", "dry, 1 1/s, seed 1"}, {"width_mm", 25.0}, {"height_mm", 25.0},
                {"segments", {{1.0, 12.0, 2.0, 12.5, 0}, {2.0, 12.5, 3.0, 12.4, 1}}},
                {"weak", {{0.7, 12.5, 0.6}}}, {"broken", 2}, {"drawn", 2}};
  return {{"curves", {curve, wet}}, {"cracks", {crack}}, {"missing", {"job 9: its result files were purged"}}};
}

TEST(ReproductionReport, SelfContainedWithOneSvgPerFigure) {
  const json r = known_reproduction();
  const std::string html = reproduction_report_html(r, known_figures());
  ASSERT_GT(html.size(), 1000u);
  EXPECT_EQ(html.rfind("<!doctype html>", 0), 0u);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);

  // Five figures, each a <figure> with exactly one <svg>.
  const std::vector<std::string> ids = {"fig-stress-strain", "fig-strength", "fig-pressure", "fig-cracks", "fig-spread"};
  EXPECT_EQ(count(html, "<svg"), ids.size());
  EXPECT_EQ(count(html, "<figure"), ids.size());
  for (const auto& id : ids) {
    const auto at = html.find("<figure id=\"" + id + "\">");
    ASSERT_NE(at, std::string::npos) << id;
    const auto end = html.find("</figure>", at);
    const std::string fig = html.substr(at, end - at);
    EXPECT_EQ(count(fig, "<svg"), 1u) << id;
    EXPECT_EQ(count(fig, "</svg>"), 1u) << id;
    EXPECT_EQ(fig.find("no result to draw yet"), std::string::npos) << id;
  }
  // The crack pattern: a macro-crack path and an ordinary one.
  EXPECT_NE(html.find("stroke=\"#7a0d0d\""), std::string::npos);
  EXPECT_NE(html.find("stroke=\"#e0413a\""), std::string::npos);
  // Labels are escaped.
  EXPECT_EQ(html.find("seed 1 <b>"), std::string::npos);
  EXPECT_NE(html.find("seed 1 &lt;b&gt;"), std::string::npos);

  // A row per reference figure with its verdict; identity and rule shown.
  for (const auto& row : r["rows"]) EXPECT_NE(html.find("id=\"row-" + row["id"].get<std::string>() + "\""), std::string::npos);
  EXPECT_NE(html.find("<td class=\"ok\">agrees</td>"), std::string::npos);  // dry f_t 2.6: -3.7 %
  EXPECT_NE(html.find("<td class=\"bad\">differs</td>"), std::string::npos);
  EXPECT_NE(html.find("not_run"), std::string::npos);
  EXPECT_NE(html.find(r["solver"]["solver_id"].get<std::string>()), std::string::npos);
  EXPECT_NE(html.find(r["solver"]["code_version"].get<std::string>()), std::string::npos);
  EXPECT_NE(html.find("abc123"), std::string::npos);  // the jobs' solver
  EXPECT_NE(html.find("within 10 %"), std::string::npos);
  EXPECT_NE(html.find("job 9: its result files were purged"), std::string::npos);
  EXPECT_NE(html.find("href=\"/#/jobs/2\""), std::string::npos);
}

TEST(ReproductionReport, WithoutResultsStillOneSvgPerFigure) {
  ReproductionRecord rec;
  rec.id = 1;
  rec.request = {{"quick", false}, {"seeds", {1, 2, 3}}};
  rec.studies = json::object();
  const std::string html = reproduction_report_html(reproduction_to_json(rec, {}, true),
                                                    {{"curves", json::array()}, {"cracks", json::array()}});
  EXPECT_EQ(count(html, "<svg"), 5u);
  EXPECT_EQ(count(html, "no result to draw yet"), 5u);
  EXPECT_EQ(html.find("http"), std::string::npos);
}

TEST(ReproductionReport, RowsAsMarkdown) {
  const json r = known_reproduction();
  const std::string text = reproduction_rows_markdown(r);
  EXPECT_EQ(text.rfind("Reproduction 7 (quick), seeds 1, succeeded; version `", 0), 0u) << text;
  std::size_t ran = 0, not_run = 0;
  for (const auto& row : r["rows"]) (row["verdict"] == "not_run" ? not_run : ran)++;
  ASSERT_GT(ran, 0u);
  ASSERT_GT(not_run, 0u);
  EXPECT_EQ(count(text, "\n| "), ran + 2);  // header, rule, one line per row run
  EXPECT_NE(text.find("| Fig. 2: tensile strength f_t | dry, 1 1/s | 2.7 MPa | 2.6 MPa (1) | -3.7 % | agrees |"),
            std::string::npos) << text;
  EXPECT_NE(text.find(std::to_string(not_run) + " rows not run"), std::string::npos);
}

}  // namespace
}  // namespace porodem
