// The one-node Slurm cluster of a test program (tests/jobs/slurm_cluster.sh), started by the
// first test that needs it (start(); the other tests of the program pay nothing) and stopped
// after the last test. SLURM_CONF then points every Slurm command of the process, and the
// tasks (which inherit the environment), at it. Where the cluster cannot start (not root,
// packages missing and no apt, daemons refusing), or with PORODEM_NO_SLURM set, start()
// returns why, and PORODEM_REQUIRE_SLURM() skips the test with it, or fails it under CI=true
// (a CI run that cannot reach Slurm must not report the Slurm path as passed).
// Under CTest every test is its own process: the slurm_cluster_probe fixture tries the
// cluster once and leaves its verdict in the file PORODEM_SLURM_PROBE names; an
// "unavailable" verdict is taken as it is, without trying again in every test.
#pragma once

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>

#include "jobs/execution/process.hpp"
#include "jobs/execution/slurm_executor.hpp"

namespace porodem::testing {

class SlurmTestCluster : public ::testing::Environment {
 public:
  // Empty when the cluster runs; else why it does not. Starts it on the first call.
  static const std::string& start() {
    static const std::string reason = [] {
      if (std::getenv("PORODEM_NO_SLURM")) return std::string("PORODEM_NO_SLURM is set");
      if (auto verdict = probe_verdict()) return *verdict;
      dir() = std::filesystem::path(PORODEM_TEST_OUTPUT) / ("slurm-cluster-" + std::to_string(getpid()));
      std::filesystem::remove_all(dir());
      const auto r = run_process({"bash", script(), "start", dir().string(), "4"}, 180);
      if (r.exit_status != 0) {
        dir().clear();
        return "Slurm did not start: " + r.err;
      }
      setenv("SLURM_CONF", (dir() / "slurm.conf").c_str(), 1);
      return std::string();
    }();
    return reason;
  }

  // The probe fixture's reason why the cluster does not start; none when it started, when
  // there is no verdict (run outside CTest), or PORODEM_SLURM_PROBE is unset.
  static std::optional<std::string> probe_verdict() {
    const char* path = std::getenv("PORODEM_SLURM_PROBE");
    if (!path || !*path) return std::nullopt;
    std::ifstream in(path);
    std::string line;
    if (!std::getline(in, line) || line.rfind("unavailable: ", 0) != 0) return std::nullopt;
    return "Slurm did not start (slurm_cluster_probe, tried once for every test): " + line.substr(13);
  }

  // Under CI a cluster that does not start fails the Slurm tests instead of skipping them.
  static bool required() {
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) == "true";
  }

  void TearDown() override {
    if (dir().empty()) return;
    run_process({"bash", script(), "stop", dir().string()}, 60);
    if (!::testing::UnitTest::GetInstance()->Failed()) std::filesystem::remove_all(dir());
  }

 private:
  static std::string script() {
    return (std::filesystem::path(__FILE__).parent_path() / "slurm_cluster.sh").string();
  }
  static std::filesystem::path& dir() {
    static std::filesystem::path d;
    return d;
  }
};

// First thing of a test that needs the cluster: skips it (or fails it under CI=true) with
// the reason the cluster does not run.
#define PORODEM_REQUIRE_SLURM()                                                                 \
  do {                                                                                          \
    if (const auto& why = ::porodem::testing::SlurmTestCluster::start(); !why.empty()) {        \
      if (::porodem::testing::SlurmTestCluster::required()) GTEST_FAIL() << "CI=true: " << why; \
      GTEST_SKIP() << why;                                                                      \
    }                                                                                           \
  } while (false)

// A piece of the build a test needs (a flag of the binary, a subcommand): skips the test
// without it, or fails it under CI=true, where a missing piece is a broken build.
#define PORODEM_REQUIRE_PIECE(present, why)                                                     \
  do {                                                                                          \
    if (!(present)) {                                                                           \
      if (::porodem::testing::SlurmTestCluster::required()) GTEST_FAIL() << "CI=true: " << why; \
      GTEST_SKIP() << why;                                                                      \
    }                                                                                           \
  } while (false)

// Polls `pred` every 50 ms until it holds or `timeout` passes; returns its last value.
template <typename Pred>
bool wait_for(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return pred();
}

}  // namespace porodem::testing
