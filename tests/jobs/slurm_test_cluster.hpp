// The one-node Slurm cluster of a test program (tests/jobs/slurm_cluster.sh), started by the
// first test that needs it (start(); the other tests of the program pay nothing) and stopped
// after the last test. SLURM_CONF then points every Slurm command of the process, and the
// tasks (which inherit the environment), at it. Where the cluster cannot start (not root,
// packages missing and no apt, daemons refusing), or with PORODEM_NO_SLURM set, start()
// returns why, and the tests GTEST_SKIP with it.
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
  // Empty when the cluster runs; else why it does not. Starts it on the first call.
  static const std::string& start() {
    static const std::string reason = [] {
      if (std::getenv("PORODEM_NO_SLURM")) return std::string("PORODEM_NO_SLURM is set");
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
