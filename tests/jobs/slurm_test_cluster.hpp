// The one-node Slurm cluster of a test program (tests/jobs/slurm_cluster.sh), started once
// before the first test and stopped after the last. SLURM_CONF then points every Slurm
// command of the process, and the tasks (which inherit the environment), at it. Where the
// cluster cannot start (not root, packages missing and no apt, daemons refusing), or with
// PORODEM_NO_SLURM set, skip_reason() says why and the tests GTEST_SKIP with it.
#pragma once

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>

#include "jobs/slurm_executor.hpp"

namespace porodem::testing {

class SlurmTestCluster : public ::testing::Environment {
 public:
  static std::string& skip_reason() {
    static std::string reason;
    return reason;
  }
  static std::string script() {
    return (std::filesystem::path(__FILE__).parent_path() / "slurm_cluster.sh").string();
  }

  void SetUp() override {
    if (std::getenv("PORODEM_NO_SLURM")) {
      skip_reason() = "PORODEM_NO_SLURM is set";
      return;
    }
    dir_ = std::filesystem::path(PORODEM_TEST_OUTPUT) / ("slurm-cluster-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    const auto r = run_process({"bash", script(), "start", dir_.string(), "4"}, 180);
    if (r.exit_status != 0) {
      skip_reason() = "Slurm did not start: " + r.err;
      return;
    }
    setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
  }
  void TearDown() override {
    if (dir_.empty()) return;
    run_process({"bash", script(), "stop", dir_.string()}, 60);
    if (!::testing::UnitTest::GetInstance()->Failed()) std::filesystem::remove_all(dir_);
  }

 private:
  std::filesystem::path dir_;
};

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
