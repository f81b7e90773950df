// Checkpoints of a tension run (run_control.hpp, state_archive.hpp): a run interrupted at a
// checkpoint and resumed gives the uninterrupted run's curve, breaks, snapshots, force
// networks and summary to the bit (dry, saturated with cavities open, partly saturated,
// drained, multi-rate, residual initial state, one and two threads); writing checkpoints
// changes nothing; a state of other inputs, a truncated one or a corrupt one is refused; a
// finished run continues to a larger strain as one longer run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>

#include "parameters.hpp"
#include "simulation.hpp"
#include "solver/test_support.hpp"
#include "state_archive.hpp"
#include "tension_states.hpp"

namespace porodem {
namespace {

Parameters small_run() {
  Parameters p = test::reference_specimen(3);
  p.snapshot_interval_strain_percent = 0.01;  // periodic snapshots before and after the checkpoint
  return p;
}

// Everything a sink received, each kind as one byte string (the encoding of a checkpoint),
// the summary without its wall-clock figures; equal only when equal to the bit.
struct Outputs {
  std::map<std::string, std::string> parts;
  bool operator==(const Outputs&) const = default;
};
template <class T>
std::string encoded(const T& value) {
  StateWriter w;
  w("value", value);
  return w.take();
}
Outputs outputs(const test::MemorySink& s) {
  nlohmann::json summary = summary_to_json(s.summary);
  for (const char* k : {"wall_s", "wall_dem_s", "wall_fluid_s", "wall_remesh_s"}) summary.erase(k);
  return {{{"header", encoded(s.header.parameters)}, {"curve", encoded(s.curve)},
           {"breaks", encoded(s.breaks)}, {"snapshots", encoded(s.snapshots)},
           {"networks", encoded(s.networks)}, {"summary", summary.dump()}}};
}
// Names the parts that differ (printing them whole would bury the message).
std::string differing(const Outputs& a, const Outputs& b) {
  std::string names;
  for (const auto& [k, v] : a.parts)
    if (b.parts.at(k) != v) names += (names.empty() ? "" : ", ") + k;
  return names.empty() ? "none" : names;
}
#define EXPECT_SAME_OUTPUTS(a, b) \
  EXPECT_TRUE((a) == (b)) << "differing parts: " << differing((a), (b))

test::MemorySink run(const Parameters& p, const RunControl& control = {}) {
  test::MemorySink sink;
  run_tension_test(p, nullptr, sink, control);
  return sink;
}

// A run that keeps the first checkpoint written at or after `at_step` (one is offered every
// 256 steps), and the number offered.
struct Checkpointed {
  test::MemorySink sink;
  RunCheckpoint kept;
  int offered = 0;
};
Checkpointed run_keeping(const Parameters& p, std::int64_t at_step) {
  Checkpointed out;
  RunControl control;
  control.checkpoint_every_steps = 256;
  control.checkpoint = [&](const RunCheckpoint& c) {
    ++out.offered;
    if (out.kept.state.empty() && c.step >= at_step) out.kept = c;
  };
  run_tension_test(p, nullptr, out.sink, control);
  return out;
}

test::MemorySink resume(const Parameters& p, const RunCheckpoint& c) {
  RunControl control;
  control.resume = &c;
  return run(p, control);
}

// The step of the first curve point at or after `strain`.
std::int64_t step_at(const test::MemorySink& s, double strain) {
  const double dt = s.summary.dt;
  const double rate = s.header.parameters["strain_rate_per_s"].get<double>();
  return static_cast<std::int64_t>(strain / (rate * dt));
}

void expect_resumed_identical(const Parameters& p, double at_fraction_of_steps, std::int64_t min_remeshes = 0) {
  const test::MemorySink whole = run(p);
  ASSERT_GE(whole.summary.remeshes, min_remeshes);
  const auto at = static_cast<std::int64_t>(at_fraction_of_steps * static_cast<double>(whole.summary.steps));
  const Checkpointed cut = run_keeping(p, at);
  ASSERT_FALSE(cut.kept.state.empty()) << "no checkpoint at or after step " << at;
  EXPECT_SAME_OUTPUTS(outputs(cut.sink), outputs(whole)) << " (writing checkpoints changed the run)";
  const test::MemorySink resumed = resume(p, cut.kept);
  EXPECT_EQ(resumed.summary.steps, whole.summary.steps);
  EXPECT_EQ(resumed.curve.size(), whole.curve.size());
  EXPECT_EQ(resumed.breaks.size(), whole.breaks.size());
  EXPECT_SAME_OUTPUTS(outputs(resumed), outputs(whole)) << " (resumed at step " << cut.kept.step << ")";
}

TEST(RunCheckpoint, DryRunResumesBitIdentical) { expect_resumed_identical(small_run(), 0.5); }

TEST(RunCheckpoint, DryRunOnTwoThreadsResumesBitIdentical) {
  Parameters p = small_run();
  p.threads = 2;
  expect_resumed_identical(p, 0.6);
}

TEST(RunCheckpoint, ResidualInitialStateResumesBitIdentical) {
  Parameters p = small_run();
  p.initial_state = "residual";
  p.bonding_stress_mpa = -2.0;
  expect_resumed_identical(p, 0.4);
}

TEST(RunCheckpoint, CompressionRunBetweenRoughPlatensResumesBitIdentical) {
  // Issue 22: the platens' friction and the lateral gauges come from the specimen, not the
  // checkpoint; the resumed run is the uninterrupted one bit for bit.
  Parameters p = small_run();
  p.test = "compression";
  p.platen_friction = 0.5;
  p.max_strain_percent = 0.3;
  expect_resumed_identical(p, 0.5);
}

TEST(RunCheckpoint, SaturatedRunWithOpenCavitiesResumesBitIdentical) {
  Parameters p = small_run();
  p.saturation = 1.0;
  const test::MemorySink whole = run(p);
  // The first recorded instant with vapour in the pores: the checkpoint comes after it.
  auto cavity = std::find_if(whole.curve.begin(), whole.curve.end(), [](const CurvePoint& c) { return c.vapour_mass > 0; });
  ASSERT_NE(cavity, whole.curve.end()) << "the saturated run never cavitates";
  const Checkpointed cut = run_keeping(p, step_at(whole, cavity->strain) + 1);
  ASSERT_FALSE(cut.kept.state.empty());
  EXPECT_SAME_OUTPUTS(outputs(cut.sink), outputs(whole));
  EXPECT_SAME_OUTPUTS(outputs(resume(p, cut.kept)), outputs(whole)) << " (resumed at step " << cut.kept.step << ")";
}

TEST(RunCheckpoint, PartlySaturatedRunThroughRemeshesResumesBitIdentical) {
  Parameters p = small_run();
  p.saturation = 0.5;
  p.remesh_distance_mm = 0.002;  // remeshes before and after the checkpoint
  expect_resumed_identical(p, 0.5, 4);
}

TEST(RunCheckpoint, DrainedSaturatedRunOnTwoThreadsResumesBitIdentical) {
  Parameters p = small_run();
  p.saturation = 1.0;
  p.boundary = "drained";
  p.threads = 2;
  expect_resumed_identical(p, 0.7);
}

TEST(RunCheckpoint, MultiRateCouplingResumesBitIdentical) {
  for (const char* between : {"none", "linear"}) {
    SCOPED_TRACE(between);
    Parameters p = small_run();
    p.saturation = 1.0;
    p.flow_solve_steps = 10;  // undrained tracking state at the checkpoint
    p.flow_between_solves = between;
    expect_resumed_identical(p, 0.55);
  }
}

TEST(RunCheckpoint, ResumedRunReportsTheWallTimeOfBothSegments) {
  Parameters p = small_run();
  const test::MemorySink whole = run(p);
  const Checkpointed cut = run_keeping(p, whole.summary.steps / 2);
  EXPECT_GT(cut.offered, 2);
  EXPECT_GT(cut.kept.wall_time, 0.0);
  EXPECT_GE(resume(p, cut.kept).summary.wall_time, cut.kept.wall_time);
}

TEST(RunCheckpoint, RefusesAStateOfOtherInputs) {
  Parameters p = small_run();
  const Checkpointed cut = run_keeping(p, 300);
  Parameters other = p;
  other.seed = p.seed + 1;
  try {
    resume(other, cut.kept);
    FAIL() << "a checkpoint of another seed was resumed";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("seed"), std::string::npos) << e.what();
  }
}

TEST(RunCheckpoint, RefusesATruncatedOrCorruptState) {
  Parameters p = small_run();
  RunCheckpoint c = run_keeping(p, 300).kept;
  RunCheckpoint truncated = c;
  truncated.state.resize(c.state.size() / 2);
  EXPECT_THROW(resume(p, truncated), CheckpointError);
  RunCheckpoint longer = c;
  longer.state += "x";
  EXPECT_THROW(resume(p, longer), CheckpointError);
  // A field name overwritten: the layout check refuses it.
  RunCheckpoint renamed = c;
  const auto at = renamed.state.find("loaded_specimen");
  ASSERT_NE(at, std::string::npos);
  renamed.state[at] = 'X';
  EXPECT_THROW(resume(p, renamed), CheckpointError);
}

TEST(RunCheckpoint, FinishedRunContinuesToALargerStrainAsOneLongerRun) {
  Parameters shorter = small_run();
  shorter.stop_stress_fraction = 0;  // stops at max_strain only
  shorter.max_strain_percent = 0.012;
  Parameters longer = shorter;
  longer.max_strain_percent = 0.02;
  RunCheckpoint final_state;
  RunControl keep;
  keep.keep_final_state = true;
  keep.checkpoint = [&](const RunCheckpoint& c) {
    if (c.final) final_state = c;
  };
  run(shorter, keep);
  ASSERT_TRUE(final_state.final);
  EXPECT_SAME_OUTPUTS(outputs(resume(longer, final_state)), outputs(run(longer)));
  // Not to where it already is.
  EXPECT_THROW(resume(shorter, final_state), ParameterError);
}

}  // namespace
}  // namespace porodem
