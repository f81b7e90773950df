// The result-reuse identity: the reuse key of the inputs, and the solver identity stamped at
// build time by cmake/build_stamp.cmake (run here on a scratch tree, as the build runs it).
#include "jobs/job_input.hpp"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "jobs/temp_dir.hpp"

namespace porodem {
namespace {

namespace fs = std::filesystem;

class BuildStamp : public ::testing::Test {
 protected:
  void SetUp() override {
    tree_ = fs::path(testing::fresh_dir("stamp"));
    fs::create_directories(tree_ / "solver" / "dem");
    fs::create_directories(tree_ / "jobs");
    std::ofstream(tree_ / "solver" / "dem" / "step.cpp") << "int step() { return 1; }\n";
    std::ofstream(tree_ / "jobs" / "queue.cpp") << "int queue() { return 1; }\n";
  }
  // Runs the stamp script; returns the solver identity header's text.
  std::string stamp(const std::string& config = "GNU 12 Release") {
    const std::string script =
        (fs::path(__FILE__).parent_path().parent_path().parent_path() / "cmake" / "build_stamp.cmake").string();
    const std::string cmd = "cmake -DSOURCE_DIR=" + tree_.string() + " -DOUT_DIR=" + (tree_ / "out").string() +
                            " -DPROJECT_VERSION=9.9.9 '-DBUILD_CONFIG=" + config + "' -P " + script;
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return testing::file_contents(tree_ / "out" / "porodem" / "solver_identity.hpp");
  }
  fs::path tree_;
};

TEST_F(BuildStamp, SolverIdentityFollowsTheSolverSourcesOnly) {
  const std::string first = stamp();
  EXPECT_NE(first.find("#define PORODEM_SOLVER_ID \""), std::string::npos) << first;
  EXPECT_NE(testing::file_contents(tree_ / "out" / "porodem" / "version.hpp").find("\"9.9.9+"), std::string::npos);
  // Outside the solver: same identity, results stay shareable.
  std::ofstream(tree_ / "jobs" / "queue.cpp") << "int queue() { return 2; }\n";
  EXPECT_EQ(stamp(), first);
  // Any change of a solver source, or of how it is compiled: another identity.
  std::ofstream(tree_ / "solver" / "dem" / "step.cpp") << "int step() { return 2; }\n";
  const std::string changed = stamp();
  EXPECT_NE(changed, first);
  EXPECT_NE(stamp("GNU 12 Debug"), changed);
  std::ofstream(tree_ / "solver" / "dem" / "new.hpp") << "#pragma once\n";
  EXPECT_NE(stamp(), changed);
}

TEST_F(BuildStamp, UnchangedTreeRewritesNothing) {
  stamp();
  const auto header = tree_ / "out" / "porodem" / "solver_identity.hpp";
  const auto before = fs::last_write_time(header);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  stamp();
  EXPECT_EQ(fs::last_write_time(header), before) << "a rewrite would recompile what includes it";
}

TEST(ReuseKey, InputsDecideNotTheVersionString) {
  Parameters a, b;
  b.saturation = 0.5;
  EXPECT_EQ(reuse_key(JobKind::tension, to_json(a)), reuse_key(JobKind::tension, to_json(a)));
  EXPECT_NE(reuse_key(JobKind::tension, to_json(a)), reuse_key(JobKind::tension, to_json(b)));
  EXPECT_NE(reuse_key(JobKind::tension, to_json(a)), reuse_key(JobKind::permeability, to_json(a)));
  EXPECT_EQ(std::string(solver_identity()).size(), 16u);
}

TEST(RelativeRunCost, RanksTheStudysKindsAsMeasured) {
  auto cost = [](double saturation, const char* boundary, double rate, double width_mm = 50) {
    Parameters p;
    p.saturation = saturation;
    p.boundary = boundary;
    p.strain_rate_per_s = rate;
    p.width_mm = width_mm;
    return relative_run_cost(JobKind::tension, p);
  };
  // bench/README.md (wet_study.sh): drained saturated > sealed saturated > partly > dry.
  EXPECT_GT(cost(1.0, "drained", 0.01), cost(1.0, "sealed", 0.01));
  EXPECT_GT(cost(1.0, "sealed", 0.01), cost(0.5, "drained", 0.01));
  EXPECT_EQ(cost(0.5, "drained", 0.01), cost(0.5, "sealed", 0.01));
  EXPECT_GT(cost(0.3, "sealed", 0.01), cost(0.0, "sealed", 0.01));
  // A hundred times the strain rate, a hundredth of the steps; twice the width, twice the
  // particles.
  EXPECT_NEAR(cost(1.0, "drained", 0.01) / cost(1.0, "drained", 1.0), 100.0, 1e-9);
  EXPECT_NEAR(cost(0.0, "sealed", 0.01, 100) / cost(0.0, "sealed", 0.01), 2.0, 1e-9);
}

}  // namespace
}  // namespace porodem
