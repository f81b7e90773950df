// Checkpoint files (jobs/execution/checkpoint_file.hpp) and the checkpointed run
// (jobs/execution/checkpointed_run.hpp): a file reads back whole; a foreign, truncated, corrupt or
// unrelated file is refused with its reason; a write that fails (a file-size limit as a full
// disk gives it) leaves the previous checkpoint intact; a run resumes its checkpoint, says
// why when it cannot, and goes on to a complete result when checkpoints cannot be written.
#include "jobs/execution/checkpoint_file.hpp"

#include <csignal>
#include <fstream>
#include <sstream>

#include <sys/resource.h>

#include <gtest/gtest.h>

#include "jobs/execution/checkpointed_run.hpp"
#include "jobs/temp_dir.hpp"
#include "simulation.hpp"

namespace porodem {
namespace {

namespace fs = std::filesystem;

RunCheckpoint sample(std::size_t state_bytes = 1000) {
  RunCheckpoint c;
  c.step = 4096;
  c.time = 1.5e-4;
  c.strain = 1.5e-6;
  c.wall_time = 2.5;
  c.state.resize(state_bytes);
  for (std::size_t i = 0; i < state_bytes; ++i) c.state[i] = static_cast<char>(i * 7 + 3);
  return c;
}

void write_all(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

TEST(CheckpointFile, ReadsBackWhatWasWritten) {
  const fs::path p = fs::path(testing::fresh_dir("ckpt")) / "r.h5.checkpoint";
  const Parameters params;
  write_checkpoint_file(p, sample(), params);
  const CheckpointRead r = read_checkpoint_file(p, params);
  ASSERT_TRUE(r.checkpoint) << r.refused;
  EXPECT_EQ(r.checkpoint->step, 4096);
  EXPECT_EQ(r.checkpoint->wall_time, 2.5);
  EXPECT_FALSE(r.checkpoint->final);
  EXPECT_EQ(r.checkpoint->state, sample().state);
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  // No file: nothing to resume, and nothing refused.
  const CheckpointRead none = read_checkpoint_file(p.string() + ".absent", params);
  EXPECT_FALSE(none.checkpoint);
  EXPECT_EQ(none.refused, "");
}

TEST(CheckpointFile, OtherInputsAreRefusedNamingTheField) {
  const fs::path p = fs::path(testing::fresh_dir("ckpt")) / "c";
  Parameters params;
  write_checkpoint_file(p, sample(), params);
  Parameters other = params;
  other.saturation = 0.5;
  const CheckpointRead r = read_checkpoint_file(p, other);
  EXPECT_FALSE(r.checkpoint);
  EXPECT_NE(r.refused.find("other inputs (saturation differs)"), std::string::npos) << r.refused;
  // The end condition is not an input a continuation must share.
  Parameters longer = params;
  longer.max_strain_percent = 2 * params.max_strain_percent;
  EXPECT_TRUE(read_checkpoint_file(p, longer).checkpoint);
}

TEST(CheckpointFile, ForeignTruncatedCorruptAndUnrelatedFilesAreRefused) {
  const fs::path dir = testing::fresh_dir("ckpt");
  const Parameters params;
  const fs::path good = dir / "good";
  write_checkpoint_file(good, sample(), params);
  const std::string bytes = testing::file_contents(good);
  const auto header_end = bytes.find('\n');
  auto refused = [&](const std::string& content) {
    const fs::path p = dir / "bad";
    write_all(p, content);
    const CheckpointRead r = read_checkpoint_file(p, params);
    EXPECT_FALSE(r.checkpoint);
    return r.refused;
  };
  std::string foreign = bytes;
  const auto at = foreign.find(solver_identity());
  ASSERT_NE(at, std::string::npos);
  foreign[at] = foreign[at] == '0' ? '1' : '0';
  EXPECT_NE(refused(foreign).find("written by solver"), std::string::npos);
  EXPECT_NE(refused(bytes.substr(0, bytes.size() - 10)).find("truncated"), std::string::npos);
  std::string flipped = bytes;
  flipped[header_end + 100] ^= 0x10;
  EXPECT_NE(refused(flipped).find("checksum"), std::string::npos);
  EXPECT_NE(refused("CHECKPOINT? no\n").find("not JSON"), std::string::npos);
  EXPECT_NE(refused("{\"format\": \"something-else\"}\n").find("not a PoroDEM checkpoint"), std::string::npos);
  EXPECT_NE(refused("").find("empty"), std::string::npos);
}

TEST(CheckpointFile, AFailedWriteLeavesThePreviousCheckpointIntact) {
  const fs::path p = fs::path(testing::fresh_dir("ckpt")) / "c";
  const Parameters params;
  write_checkpoint_file(p, sample(1000), params);
  // A file-size limit fails the write part-way, as a full disk does (EFBIG instead of
  // ENOSPC); ignored SIGXFSZ so that the process survives it.
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  auto previous = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 64 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  try {
    write_checkpoint_file(p, sample(1 << 20), params);
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous);
  EXPECT_NE(error.find("cannot write"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  const CheckpointRead r = read_checkpoint_file(p, params);
  ASSERT_TRUE(r.checkpoint) << r.refused;
  EXPECT_EQ(r.checkpoint->state.size(), 1000u);
}

// --- The checkpointed run -------------------------------------------------------------

Parameters small_run() {
  Parameters p;
  p.width_mm = p.height_mm = 20;
  p.strain_rate_per_s = 1.0;
  return p;
}

TEST(CheckpointedRun, ResumesItsCheckpointAndDeletesItWhenComplete) {
  const fs::path dir = testing::fresh_dir("ckrun");
  const Parameters p = small_run();
  NullResultSink null;
  const Summary whole = run_tension_test(p, nullptr, null, RunControl{});
  // A run stopped by a cancel: its state is written first.
  std::atomic<bool> cancel{false};
  RunControl control;
  control.cancel = &cancel;
  control.report_interval_s = 0;
  control.report = [&](const Progress& pr) {
    if (pr.steps >= whole.steps / 2) cancel = true;
  };
  CheckpointPlan plan;
  plan.checkpoint = dir / "r.h5.checkpoint";
  EXPECT_THROW(run_checkpointed(p, nullptr, null, control, plan, {}), RunCancelled);
  const CheckpointRead saved = read_checkpoint_file(plan.checkpoint, p);
  ASSERT_TRUE(saved.checkpoint) << saved.refused;
  EXPECT_GE(saved.checkpoint->step, whole.steps / 2);
  const CheckpointedRun resumed = run_checkpointed(p, nullptr, null, RunControl{}, plan, {});
  EXPECT_EQ(resumed.resumed_from_step, saved.checkpoint->step);
  EXPECT_EQ(resumed.resumed_from, "checkpoint");
  EXPECT_EQ(resumed.summary.steps, whole.steps);
  EXPECT_EQ(resumed.summary.tensile_strength, whole.tensile_strength);
  EXPECT_FALSE(fs::exists(plan.checkpoint));
}

TEST(CheckpointedRun, ACheckpointOfOtherInputsIsDeletedAndTheRunStartsFromZeroSayingWhy) {
  const fs::path dir = testing::fresh_dir("ckrun");
  Parameters p = small_run();
  CheckpointPlan plan;
  plan.checkpoint = dir / "r.h5.checkpoint";
  Parameters other = p;
  other.seed = 9;
  write_checkpoint_file(plan.checkpoint, sample(), other);
  std::vector<std::string> log;
  NullResultSink null;
  const CheckpointedRun run = run_checkpointed(p, nullptr, null, RunControl{}, plan,
                                               [&](const std::string& line) { log.push_back(line); });
  EXPECT_EQ(run.resumed_from_step, -1);
  EXPECT_NE(run.refused.find("seed differs"), std::string::npos) << run.refused;
  ASSERT_EQ(log.size(), 1u);
  EXPECT_NE(log[0].find("starting from step 0"), std::string::npos) << log[0];
  EXPECT_EQ(run.summary.steps, run_tension_test(p, nullptr, null, RunControl{}).steps);
}

TEST(CheckpointedRun, CheckpointsThatCannotBeWrittenLeaveThePreviousOneAndTheRunFinishes) {
  const fs::path dir = testing::fresh_dir("ckrun");
  const Parameters p = small_run();
  CheckpointPlan plan;
  plan.checkpoint = dir / "r.h5.checkpoint";
  NullResultSink null;
  // A first segment leaves a checkpoint.
  std::atomic<bool> cancel{false};
  RunControl first;
  first.cancel = &cancel;
  first.report_interval_s = 0;
  first.report = [&](const Progress& pr) {
    if (pr.steps >= 1000) cancel = true;
  };
  EXPECT_THROW(run_checkpointed(p, nullptr, null, first, plan, {}), RunCancelled);
  const auto before = read_checkpoint_file(plan.checkpoint, p);
  ASSERT_TRUE(before.checkpoint);
  // Every later write fails: its temporary name is taken by a folder.
  fs::create_directories(plan.checkpoint.string() + ".tmp");
  RunControl second;
  second.checkpoint_every_steps = 256;
  int failures_seen = 0;
  bool previous_intact = true;
  const CheckpointedRun run = run_checkpointed(p, nullptr, null, second, plan, [&](const std::string& line) {
    if (line.find("the previous checkpoint kept") == std::string::npos) return;
    ++failures_seen;
    const auto now = read_checkpoint_file(plan.checkpoint, p);
    previous_intact = previous_intact && now.checkpoint && now.checkpoint->step == before.checkpoint->step;
  });
  EXPECT_GT(failures_seen, 1);
  EXPECT_EQ(run.checkpoint_write_failures, failures_seen);
  EXPECT_TRUE(previous_intact);
  EXPECT_EQ(run.resumed_from_step, before.checkpoint->step);
  EXPECT_EQ(run.summary.steps, run_tension_test(p, nullptr, null, RunControl{}).steps);
}

}  // namespace
}  // namespace porodem
