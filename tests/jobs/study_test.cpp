// Study expansion: the cartesian product in table order, lists in base as axes, refusals.
#include "jobs/study.hpp"

#include <gtest/gtest.h>

#include "jobs/job_input.hpp"

namespace porodem {
namespace {

std::string refusal(const nlohmann::json& base, const nlohmann::json& sweep, std::size_t max = 500) {
  try {
    expand_study(base.is_null() ? nlohmann::json::object() : base, sweep, max);
  } catch (const InputError& e) {
    return e.code() + ":" + e.field();
  }
  return "accepted";
}

TEST(Study, ExpandsTheCartesianProductLastAxisFastest) {
  const auto s = expand_study({{"width_mm", 8}, {"height_mm", 8}},
                              {{"strain_rate_per_s", {0.01, 1.0}}, {"saturation", {0, 0.5, 1}}}, 500);
  ASSERT_EQ(s.jobs.size(), 6u);
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[0].field, "strain_rate_per_s");  // table order: loading before fluid
  EXPECT_EQ(s.axes[1].field, "saturation");
  EXPECT_DOUBLE_EQ(s.jobs[0].strain_rate_per_s, 0.01);
  EXPECT_DOUBLE_EQ(s.jobs[1].saturation, 0.5);
  EXPECT_DOUBLE_EQ(s.jobs[3].strain_rate_per_s, 1.0);
  EXPECT_DOUBLE_EQ(s.jobs[3].saturation, 0.0);
  for (const auto& p : s.jobs) EXPECT_DOUBLE_EQ(p.width_mm, 8);
  EXPECT_EQ(s.sweep()["saturation"].size(), 3u);
}

TEST(Study, AListInTheBaseIsAnAxis) {
  const auto s = expand_study({{"seed", {1, 2, 3}}, {"liquid_viscosity_pa_s", {1e-3, 1e-2}}}, nlohmann::json::object(), 500);
  EXPECT_EQ(s.jobs.size(), 6u);
  EXPECT_EQ(s.jobs[5].seed, 3);
}

TEST(Study, RefusesBadAxes) {
  EXPECT_EQ(refusal({}, {{"bogus", {1}}}), "unknown_field:sweep.bogus");
  EXPECT_EQ(refusal({}, {{"saturation", 0.5}}), "wrong_type:sweep.saturation");
  EXPECT_EQ(refusal({}, {{"saturation", nlohmann::json::array()}}), "invalid_value:sweep.saturation");
  EXPECT_EQ(refusal({}, {{"saturation", {0.5, 0.5}}}), "invalid_value:sweep.saturation");
  EXPECT_EQ(refusal({}, {{"saturation", {0.5, 2.0}}}), "out_of_range:sweep.saturation");
  EXPECT_EQ(refusal({}, {{"saturation", {"dry"}}}), "wrong_type:sweep.saturation");
  EXPECT_EQ(refusal({{"saturation", 0.2}}, {{"saturation", {0.5}}}), "invalid_value:sweep.saturation");
  EXPECT_EQ(refusal({{"bogus", 1}}, {{"seed", {1}}}), "unknown_field:base.bogus");
  EXPECT_EQ(refusal({}, {{"seed", {1, 2, 3}}, {"saturation", {0, 0.5}}}, 5), "too_many_jobs:sweep");
  EXPECT_EQ(refusal({}, "x"), "wrong_type:sweep");
  EXPECT_EQ(refusal({}, {{"d_min_mm", {1.0, 1.7}}, {"d_max_mm", {1.2}}}), "invalid_value:d_min_mm");
}

TEST(Study, SummaryHandlesUnfinishedJobs) {
  StudyRecord study;
  study.id = 1;
  study.sweep = {{"saturation", {0.0, 1.0}}};
  JobRecord a, b;
  a.id = 1;
  a.status = JobStatus::succeeded;
  a.params = {{"saturation", 0.0}};
  a.summary = {{"tensile_strength_mpa", 2.0}, {"strain_at_peak_percent", 0.01}, {"elastic_modulus_gpa", 30}};
  b.id = 2;
  b.status = JobStatus::running;
  b.params = {{"saturation", 1.0}};
  const auto s = study_summary(study, {a, b});
  ASSERT_EQ(s["groups"].size(), 2u);
  EXPECT_EQ(s["groups"][0]["succeeded"].get<int>(), 1);
  EXPECT_TRUE(s["groups"][1]["tensile_strength_mpa"].is_null());
  EXPECT_EQ(s["counts"]["running"].get<int>(), 1);
  const auto csv = study_summary_csv(s);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "job_id,status,saturation,tensile_strength_mpa,strain_at_peak_percent,elastic_modulus_gpa");
  EXPECT_NE(csv.find("\n2,running,1,,,"), std::string::npos);
}

}  // namespace
}  // namespace porodem
