// Study expansion: the cartesian product in table order, lists in base as axes, refusals.
#include "jobs/study.hpp"

#include <chrono>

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

std::string message_of_refusal(const nlohmann::json& sweep, std::size_t max) {
  try {
    expand_study(nlohmann::json::object(), sweep, max);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

// Seeds 1..n, then `tail` (what a client sends as {"sweep": {"seed": [...]}}).
nlohmann::json seeds(int n, const nlohmann::json& tail = nlohmann::json::array()) {
  nlohmann::json list = nlohmann::json::array();
  for (int s = 1; s <= n; ++s) list.push_back(s);
  for (const auto& v : tail) list.push_back(v);
  return list;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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

TEST(Study, SweepsTheTestAndSummarisesEachStrength) {
  // Issue 22: `test` is an axis like any field; a compression group reports f_c.
  const auto s = expand_study({{"width_mm", 8}, {"height_mm", 8}}, {{"test", {"tension", "compression"}}}, 500);
  ASSERT_EQ(s.jobs.size(), 2u);
  EXPECT_EQ(s.jobs[0].test, "tension");
  EXPECT_EQ(s.jobs[1].test, "compression");
  StudyRecord study;
  study.sweep = {{"test", {"tension", "compression"}}};
  JobRecord a, b;
  a.id = 1;
  a.status = b.status = JobStatus::succeeded;
  a.params = {{"test", "tension"}};
  a.summary = {{"tensile_strength_mpa", 2.7}};
  b.id = 2;
  b.params = {{"test", "compression"}};
  b.summary = {{"compressive_strength_mpa", 22.0}, {"test", "compression"}};
  const auto sum = study_summary(study, {a, b});
  ASSERT_EQ(sum["groups"].size(), 2u);
  EXPECT_EQ(sum["groups"][1]["compressive_strength_mpa"]["mean"].get<double>(), 22.0);
  EXPECT_TRUE(sum["groups"][1]["tensile_strength_mpa"].is_null());
  EXPECT_EQ(sum["jobs"][1]["compressive_strength_mpa"].get<double>(), 22.0);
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

TEST(Study, RefusesAValueListedTwiceNamingIt) {
  EXPECT_EQ(message_of_refusal({{"saturation", {0.5, 0.25, 0.5}}}, 500),
            "sweep.saturation lists 0.5 twice");
  // The solver reads every number as a double: 3 and 3.0 (0 and -0.0) would be the same job.
  EXPECT_EQ(message_of_refusal({{"seed", {1, 3, 3.0}}}, 500), "sweep.seed lists 3.0 twice");
  EXPECT_EQ(refusal({}, {{"saturation", {0, -0.0}}}), "invalid_value:sweep.saturation");
  EXPECT_EQ(refusal({}, {{"boundary", {"sealed", "sealed"}}}), "invalid_value:sweep.boundary");
  EXPECT_EQ(refusal({}, {{"saturation", {0.25, 0.5}}, {"seed", {1, 2}}}), "accepted");
}

TEST(Study, TheJobLimitComesBeforeAnyValueIsChecked) {
  // An axis longer than the limit, and a product over it, whatever their values.
  EXPECT_EQ(refusal({}, {{"seed", {1, 1, 2}}}, 2), "too_many_jobs:sweep");
  EXPECT_EQ(refusal({}, {{"seed", {1, 2, 3}}, {"saturation", {0.5, 2.0}}}, 5), "too_many_jobs:sweep");
  EXPECT_EQ(refusal({{"seed", {1, 2, 3}}}, {{"saturation", {"dry", 0.5}}}, 5), "too_many_jobs:sweep");
  EXPECT_EQ(refusal({}, {{"seed", {1, 2, 3}}, {"saturation", {0.5, 0.75}}}, 6), "accepted");
}

TEST(Study, AOneMebibyteSweepIsRefusedAtOnce) {
  // 150,000 seeds: about what a 1 MiB body holds. Each value checked against every earlier
  // one took tens of seconds of server CPU before the refusal; the limit is a count.
  const auto huge = seeds(150000);
  ASSERT_GT(nlohmann::json({{"sweep", {{"seed", huge}}}}).dump().size(), 900000u);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(refusal({}, {{"seed", huge}}, 500), "too_many_jobs:sweep");
  EXPECT_LT(seconds_since(start), 1.0);
}

TEST(Study, ADuplicateInALongAxisIsFoundAtOnce) {
  // Within a (raised) limit, the duplicate check is one pass, not every pair.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(message_of_refusal({{"seed", seeds(150000, {7})}}, 200000), "sweep.seed lists 7 twice");
  EXPECT_LT(seconds_since(start), 1.0);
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
            "job_id,status,saturation,tensile_strength_mpa,strain_at_peak_percent,elastic_modulus_gpa,"
            "compressive_strength_mpa");
  EXPECT_NE(csv.find("\n2,running,1,,,,"), std::string::npos);
}

}  // namespace
}  // namespace porodem
