// tests/jobs/slurm_cluster.sh probe against stand-in daemons that fail as slurmd does in a
// root without a cgroup file system: the verdict carries slurmd's own reason, the probe
// passes (the Slurm tests then skip with it) except under CI=true, where it fails; and the
// tests read that verdict instead of trying the cluster again.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "jobs/slurm_test_cluster.hpp"
#include "jobs/temp_dir.hpp"

namespace porodem {
namespace {

namespace fs = std::filesystem;

class SlurmProbe : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "the probe reaches the daemons only as root";
    if (std::system("dpkg-query -W -f='${Status}' slurmd 2>/dev/null | grep -q 'install ok installed'") != 0)
      GTEST_SKIP() << "slurmd is not installed (the script would install it)";
    dir_ = testing::fresh_dir("slurm-probe");
    fs::create_directories(dir_ + "/bin");
    stub("slurmctld", "exit 0");
    stub("slurmd",
         "echo 'slurmd: error: cannot find cgroup plugin for cgroup/v2' >&2\n"
         "echo 'slurmd: fatal: slurmd initialization failed' >&2\nexit 1");
  }
  void stub(const std::string& name, const std::string& body) {
    const auto p = dir_ + "/bin/" + name;
    std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
    fs::permissions(p, fs::perms::owner_all);
  }
  int probe(const std::string& env) {
    const std::string script = (fs::path(__FILE__).parent_path() / "slurm_cluster.sh").string();
    const std::string cmd = "env " + env + " PATH=" + dir_ + "/bin:$PATH bash " + script + " probe " +
                            dir_ + "/probe >" + dir_ + "/out 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string dir_;
};

TEST_F(SlurmProbe, VerdictNamesSlurmdsReasonAndOnlyCiFails) {
  EXPECT_EQ(probe("-u CI"), 0) << testing::file_contents(dir_ + "/out");
  const std::string verdict = testing::file_contents(dir_ + "/probe/verdict");
  EXPECT_EQ(verdict.rfind("unavailable: slurmd did not start", 0), 0u) << verdict;
  EXPECT_NE(verdict.find("slurmd initialization failed"), std::string::npos) << verdict;

  EXPECT_EQ(probe("CI=true"), 1) << testing::file_contents(dir_ + "/out");
  EXPECT_NE(testing::file_contents(dir_ + "/out").find("CI=true and the cluster did not start"), std::string::npos);
  EXPECT_NE(testing::file_contents(dir_ + "/out").find("slurmd initialization failed"), std::string::npos);
}

TEST(SlurmProbeVerdict, UnavailableIsTakenAsItIsOkAndMissingAreNot) {
  const auto dir = testing::fresh_dir("slurm-verdict");
  const auto file = dir + "/verdict";
  setenv("PORODEM_SLURM_PROBE", file.c_str(), 1);
  EXPECT_FALSE(testing::SlurmTestCluster::probe_verdict()) << "no verdict: try the cluster";
  std::ofstream(file) << "ok\n";
  EXPECT_FALSE(testing::SlurmTestCluster::probe_verdict());
  std::ofstream(file) << "unavailable: slurmd did not start: slurmd initialization failed\n";
  const auto why = testing::SlurmTestCluster::probe_verdict();
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("slurmd initialization failed"), std::string::npos) << *why;
  unsetenv("PORODEM_SLURM_PROBE");
  EXPECT_FALSE(testing::SlurmTestCluster::probe_verdict());
}

}  // namespace
}  // namespace porodem
