// The field table's rules that span two fields: a notch given by its depth or by its count,
// and the extensometer's length; its leading fields and the paper's cases (presets).
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "model_parameters.hpp"
#include "parameters.hpp"
#include "solver/test_support.hpp"
#include "specimen/initial_state.hpp"

namespace porodem {
namespace {

TEST(Parameters, LeadingFieldsAreNumberedOnceEachWithThePapersValue) {
  std::vector<int> order;
  for (const auto& f : parameter_fields())
    if (f.primary > 0) {
      order.push_back(f.primary);
      EXPECT_FALSE(f.paper.empty()) << f.name;
    }
  std::sort(order.begin(), order.end());
  ASSERT_EQ(order.size(), 7u);
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], static_cast<int>(i) + 1);
  EXPECT_EQ(find_field("saturation")->primary, 1);
  EXPECT_EQ(find_field("remesh_distance_mm")->primary, 0);
}

TEST(Parameters, PresetsAreValidJobsAndSweeps) {
  ASSERT_EQ(parameter_presets().size(), 3u);
  for (const auto& preset : parameter_presets()) {
    Parameters p = parameters_from_json(preset.params);
    for (const auto& [field, values] : preset.sweep.items())
      for (const auto& v : values) EXPECT_NO_THROW(set_field(p, field, v)) << preset.name << " " << field;
  }
  EXPECT_EQ(parameters_from_json(parameter_presets()[1].params).saturation, 1.0);
}

TEST(Parameters, DefaultNotchIsFiveParticles) {
  EXPECT_EQ(Parameters{}.notch_particles, 5);
  EXPECT_EQ(parameters_from_json(nlohmann::json::object()).notch_particles, 5);
}

TEST(Parameters, NotchDepthAloneSelectsTheDepthNotch) {
  const Parameters p = parameters_from_json({{"notch_depth_mm", 2.0}});
  EXPECT_EQ(p.notch_particles, 0);
  EXPECT_DOUBLE_EQ(p.notch_depth_mm, 2.0);
  EXPECT_EQ(to_model(p).specimen.notch_particles, 0);
}

TEST(Parameters, NotchParticlesGivenBesideTheDepthWins) {
  EXPECT_EQ(parameters_from_json({{"notch_depth_mm", 2.0}, {"notch_particles", 3}}).notch_particles, 3);
  // In either order of setting, one field at a time (a study's sweep applies them so).
  Parameters p;
  set_field(p, "notch_particles", 3);
  set_field(p, "notch_depth_mm", 2.0);
  EXPECT_EQ(p.notch_particles, 0);  // the later depth asks for the depth notch
  set_field(p, "notch_particles", 4);
  EXPECT_EQ(p.notch_particles, 4);
}

TEST(Parameters, StoredParametersRoundTrip) {
  // A stored job holds every field; parsing it back must give the same notch.
  Parameters p;
  p.notch_particles = 7;
  EXPECT_EQ(parameters_from_json(to_json(p)).notch_particles, 7);
  p.notch_particles = 0;
  p.notch_depth_mm = 3.0;
  EXPECT_EQ(parameters_from_json(to_json(p)).notch_particles, 0);
}

TEST(Parameters, GaugeLengthMustFitBetweenTheBoundaryRows) {
  EXPECT_DOUBLE_EQ(to_model(Parameters{}).loading.gauge_length, 25e-3);  // 0 = H0 / 2
  EXPECT_DOUBLE_EQ(to_model(parameters_from_json({{"gauge_length_mm", 30.0}})).loading.gauge_length, 30e-3);
  // A gauge longer than the specimen allows: above 50 - 2 x 1.8.
  test::expect_parameter_error([] { parameters_from_json({{"gauge_length_mm", 47.0}}); }, "gauge_length_mm",
                               "46.4");
}

// The estimate a job's time limit uses is the solver's rule applied to the extreme sizes:
// never longer than the step of a built specimen (whose lightest particle is no lighter and
// whose stiffest pair no softer), and equal to it under a cap both reach.
TEST(Parameters, EstimatedTimeStepBoundsTheSolversStep) {
  Parameters p;
  p.width_mm = 12;
  p.height_mm = 12;
  const ModelParameters m = to_model(p);
  const double built = specimen_time_step(generate_specimen(m.specimen), m);
  const double estimate = estimated_time_step(p);
  EXPECT_GT(estimate, 0);
  EXPECT_LE(estimate, built);
  EXPECT_GT(estimate, 0.25 * built);
  p.dt_cap_s = 1e-3 * estimate;
  const ModelParameters capped = to_model(p);
  EXPECT_EQ(estimated_time_step(p), specimen_time_step(generate_specimen(capped.specimen), capped));
}

}  // namespace
}  // namespace porodem
