// The reproduction's request, plan and rows from known inputs: defaults and refusals naming
// the field, the cases of the full and quick plans, and each kind of verdict (relative,
// range, factor, change in points, share of seeds; pending, not_run, no_result).
#include "jobs/reproduction/reproduction.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "jobs/job_input.hpp"
#include "jobs/study.hpp"

namespace porodem {
namespace {

using nlohmann::json;

std::string refusal(const json& body) {
  try {
    parse_reproduction_request(body);
  } catch (const InputError& e) {
    return e.code() + " " + e.field();
  }
  return "accepted";
}

TEST(ReproductionRequest, DefaultsAndRefusals) {
  auto full = parse_reproduction_request(json::object());
  EXPECT_FALSE(full.quick);
  EXPECT_EQ(full.seeds, (std::vector<std::int64_t>{1, 2, 3}));
  auto quick = parse_reproduction_request({{"quick", true}});
  EXPECT_EQ(quick.seeds, (std::vector<std::int64_t>{1}));
  EXPECT_EQ(parse_reproduction_request({{"seeds", {4, 5}}}).seeds, (std::vector<std::int64_t>{4, 5}));

  EXPECT_EQ(refusal({{"quick", 1}}), "wrong_type quick");
  EXPECT_EQ(refusal({{"recompute", "yes"}}), "wrong_type recompute");
  EXPECT_EQ(refusal({{"seeds", 3}}), "wrong_type seeds");
  EXPECT_EQ(refusal({{"seeds", json::array()}}), "out_of_range seeds");
  EXPECT_EQ(refusal({{"seeds", {1, 2, 3, 4, 5, 6}}}), "out_of_range seeds");
  EXPECT_EQ(refusal({{"seeds", {1, 1.5}}}), "wrong_type seeds[1]");
  EXPECT_EQ(refusal({{"seeds", {-1}}}), "out_of_range seeds[0]");
  EXPECT_EQ(refusal({{"seeds", {2, 2}}}), "invalid_value seeds[1]");
  EXPECT_EQ(refusal({{"fast", true}}), "unknown_field fast");
}

std::size_t job_count(const ReproductionStudy& s) { return expand_study(s.base, s.sweep, 1000).jobs.size(); }

TEST(ReproductionPlan, FullAndQuickCases) {
  const auto full = reproduction_plan(parse_reproduction_request(json::object()));
  ASSERT_EQ(full.size(), 3u);
  EXPECT_EQ(full[0].name, "tension");
  EXPECT_EQ(job_count(full[0]), 5u * 2u * 3u);  // alpha_q x rates x seeds
  EXPECT_EQ(full[1].name, "halved_viscosity");
  EXPECT_EQ(full[1].base["liquid_viscosity_pa_s"], 5.01e-4);
  EXPECT_EQ(job_count(full[1]), 2u * 3u);
  EXPECT_EQ(full[2].kind, JobKind::permeability);
  EXPECT_EQ(full[2].base["width_mm"], 10.0);
  EXPECT_EQ(job_count(full[2]), 3u);
  EXPECT_FALSE(full[0].base.contains("width_mm"));  // the paper's 50 x 50 mm default

  const auto quick = reproduction_plan(parse_reproduction_request({{"quick", true}}));
  EXPECT_EQ(quick[0].base["width_mm"], kQuickSpecimenMm);
  EXPECT_EQ(quick[0].sweep["strain_rate_per_s"], json({1.0}));
  EXPECT_EQ(job_count(quick[0]) + job_count(quick[1]) + job_count(quick[2]), 3u + 1u + 1u);
}

ReproductionJob job(std::int64_t id, const std::string& study, double saturation, double rate, std::int64_t seed,
                    json summary, JobStatus status = JobStatus::succeeded) {
  ReproductionJob j;
  j.study = study;
  j.job.id = id;
  j.job.seed = seed;
  j.job.status = status;
  j.job.kind = study == "permeability" ? JobKind::permeability : JobKind::tension;
  j.job.params = {{"saturation", saturation}, {"strain_rate_per_s", rate}, {"seed", seed}};
  if (status == JobStatus::succeeded) j.job.summary = std::move(summary);
  return j;
}

const json& row(const json& rows, const std::string& id) {
  for (const auto& r : rows)
    if (r["id"] == id) return r;
  static const json none;
  ADD_FAILURE() << "no row " << id;
  return none;
}

TEST(ReproductionRows, VerdictsFromKnownFigures) {
  std::vector<ReproductionJob> jobs = {
      // Dry, 1.0 1/s, seeds 1 and 2: f_t 2.7 and 2.8 (mean 2.75, +1.9 %), E 12 (-25 %),
      // strain at peak 0.020 and 0.021 (inside 0.018-0.022), a macro-crack on one of two.
      job(1, "tension", 0, 1.0, 1, {{"tensile_strength_mpa", 2.7}, {"elastic_modulus_gpa", 12.0},
                                    {"strain_at_peak_percent", 0.020}, {"single_macro_crack", true},
                                    {"broken_fraction_at_peak", 0.006}}),
      job(2, "tension", 0, 1.0, 2, {{"tensile_strength_mpa", 2.8}, {"elastic_modulus_gpa", 12.0},
                                    {"strain_at_peak_percent", 0.021}, {"single_macro_crack", false},
                                    {"broken_fraction_at_peak", 0.006}}),
      // Saturated, 1.0 1/s: f_t +10 % and +0 % per seed (mean +5 %: the paper's +5 %).
      job(3, "tension", 1.0, 1.0, 1, {{"tensile_strength_mpa", 2.97}, {"mean_pressure_min_mpa", 0.0023},
                                      {"mean_pressure_max_mpa", 0.1}}),
      job(4, "tension", 1.0, 1.0, 2, {{"tensile_strength_mpa", 2.8}, {"mean_pressure_min_mpa", 0.0023},
                                      {"mean_pressure_max_mpa", 0.1}}),
      // mu_q halved, 1.0 1/s: one seed done, one queued: pending.
      job(5, "halved_viscosity", 1.0, 1.0, 1, {{"tensile_strength_mpa", 2.97}}),
      job(6, "halved_viscosity", 1.0, 1.0, 2, nullptr, JobStatus::queued),
      // Quasi-static dry: failed, no figure.
      job(7, "tension", 0, 0.01, 1, nullptr, JobStatus::failed),
      // Permeability 2e-15 m2: 5x the paper's 4e-16.
      job(8, "permeability", 0, 0.01, 1, {{"permeability_m2", 2e-15}}),
  };
  const json rows = reproduction_rows(jobs);

  const json& ft = row(rows, "dry_tensile_strength_dyn");
  EXPECT_EQ(ft["verdict"], "agrees");
  EXPECT_NEAR(ft["ours"]["mean"].get<double>(), 2.75, 1e-12);
  EXPECT_NEAR(ft["ours"]["std"].get<double>(), std::sqrt(0.005), 1e-12);
  EXPECT_NEAR(ft["difference"].get<double>(), (2.75 / 2.7 - 1) * 100, 1e-9);
  EXPECT_EQ(ft["job_ids"], json({1, 2}));
  EXPECT_EQ(ft["paper"]["value"], 2.7);
  EXPECT_FALSE(ft["paper"]["source"].get<std::string>().empty());
  EXPECT_EQ(ft["ours"]["values"][1]["seed"], 2);
  EXPECT_EQ(ft["ours"]["values"][1]["job_id"], 2);

  EXPECT_EQ(row(rows, "dry_elastic_modulus_dyn")["verdict"], "differs");
  EXPECT_NEAR(row(rows, "dry_elastic_modulus_dyn")["difference"].get<double>(), -25.0, 1e-9);
  EXPECT_EQ(row(rows, "dry_strain_at_peak_dyn")["verdict"], "agrees");
  EXPECT_EQ(row(rows, "dry_strain_at_peak_dyn")["difference_text"], "inside the range");
  EXPECT_EQ(row(rows, "dry_single_macro_crack_dyn")["verdict"], "differs");  // 1 of 2 < 80 %
  EXPECT_EQ(row(rows, "dry_single_macro_crack_dyn")["difference_text"], "1 of 2 seeds");
  EXPECT_EQ(row(rows, "dry_broken_at_peak_dyn")["verdict"], "agrees");  // 0.6 % as a fraction 0.006

  const json& change = row(rows, "saturated_strength_change_dyn");
  EXPECT_NEAR(change["ours"]["mean"].get<double>(), 5.0, 1e-9);
  EXPECT_EQ(change["verdict"], "agrees");
  EXPECT_EQ(change["job_ids"], json({3, 4, 1, 2}));

  // Dynamic mean pore pressure: the paper's 0.098-0.103 MPa; ours falls to the vapour pressure.
  EXPECT_EQ(row(rows, "saturated_mean_pressure_min_dyn")["verdict"], "differs");
  EXPECT_EQ(row(rows, "saturated_mean_pressure_max_dyn")["verdict"], "agrees");

  const json& halved = row(rows, "halved_viscosity_change_dyn");
  EXPECT_EQ(halved["verdict"], "pending");
  EXPECT_EQ(halved["ours"]["n"], 1);

  EXPECT_EQ(row(rows, "dry_tensile_strength_qs")["verdict"], "no_result");
  EXPECT_EQ(row(rows, "saturated_strength_change_qs")["verdict"], "not_run");
  EXPECT_TRUE(row(rows, "saturated_strength_change_qs")["ours"].is_null());

  const json& perm = row(rows, "permeability");
  EXPECT_EQ(perm["verdict"], "differs");
  EXPECT_NEAR(perm["difference"].get<double>(), 5.0, 1e-9);

  for (const auto& r : rows) {
    EXPECT_FALSE(r["figure"].get<std::string>().empty()) << r["id"];
    EXPECT_FALSE(r["rule"].get<std::string>().empty()) << r["id"];
  }
}

TEST(ReproductionRows, ReferenceIsTheFileInTheTree) {
  // The embedded copy is the docs/ file as built, with a source for every figure.
  const json& ref = paper_reference();
  EXPECT_EQ(ref["dry"]["tensile_strength_mpa"]["value"], 2.7);
  EXPECT_EQ(ref["permeability"]["permeability_m2"]["value"], 4e-16);
  EXPECT_EQ(ref["verdict_rule"]["relative_tolerance"], 0.1);
  EXPECT_EQ(ref["verdict_rule"]["permeability_factor"], 2.0);
  EXPECT_NE(reproduction_verdict_rule().find("within 10 %"), std::string::npos);
}

}  // namespace
}  // namespace porodem
