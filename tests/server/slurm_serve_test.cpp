// `porodem serve --executor slurm` end to end, over real HTTP on loopback, against a one-node
// Slurm (tests/jobs/slurm_cluster.sh) running the real porodem binary on tiny specimens:
// a study survives a SIGKILL of the service mid-way with every job run exactly once, a
// cancel through the API reaches scancel, and a task killed on the cluster shows as failed
// with its reason. Skips, saying why, where Slurm cannot start or the binary lacks the
// Slurm executor.
#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "jobs/execution/process.hpp"
#include "jobs/execution/slurm_executor.hpp"
#include "jobs/slurm_test_cluster.hpp"

extern char** environ;

namespace porodem {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;
using testing::wait_for;

const auto* g_cluster = ::testing::AddGlobalTestEnvironment(new testing::SlurmTestCluster);

// A `porodem serve` child process, its output in a log file; SIGKILLed when destroyed.
class Service {
 public:
  Service(const fs::path& data, const fs::path& log) : log_(log) {
    const std::vector<std::string> argv = {
        PORODEM_BINARY, "serve", "--port", "0", "--data", data.string(), "--executor", "slurm",
        "--slurm-throttle", "2", "--slurm-poll", "0.3",
        "--slurm-results", (data / "shared-results").string()};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    const std::regex listening(R"(listening on (http://127\.0\.0\.1:[0-9]+))");
    wait_for([&] {
      std::ifstream in(log_);
      std::stringstream text;
      text << in.rdbuf();
      std::smatch m;
      const std::string s = text.str();
      if (std::regex_search(s, m, listening)) url_ = m[1];
      return !url_.empty() || !alive();
    }, 20s);
  }
  ~Service() { kill_now(); }
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  const std::string& url() const { return url_; }
  bool alive() const { return pid_ > 0 && ::kill(pid_, 0) == 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }
  void kill_now() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  fs::path log_;
  pid_t pid_ = -1;
  std::string url_;
};

struct Reply {
  int status = 0;
  std::string body;
  json data() const { return json::parse(body, nullptr, false); }
};

Reply http(const std::string& method, const std::string& url, const std::string& body = "") {
  std::vector<std::string> argv = {"curl", "-s", "-X", method, "-w", "\n%{http_code}", url};
  if (!body.empty()) argv.insert(argv.end(), {"-H", "Content-Type: application/json", "--data-binary", body});
  const auto r = run_process(argv, 30);
  Reply out;
  const auto nl = r.out.rfind('\n');
  if (nl == std::string::npos) return out;
  out.status = std::atoi(r.out.c_str() + nl + 1);
  out.body = r.out.substr(0, nl);
  return out;
}

class SlurmServeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto help = run_process({PORODEM_BINARY, "serve", "--help"}, 30);
    PORODEM_REQUIRE_PIECE(help.out.find("--executor") != std::string::npos,
                          PORODEM_BINARY << " serve has no --executor flag in this build");
    PORODEM_REQUIRE_PIECE(run_process({PORODEM_BINARY, "run", "--help"}, 30).exit_status == 0,
                          PORODEM_BINARY << " run is not available in this build");
    PORODEM_REQUIRE_SLURM();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(PORODEM_TEST_OUTPUT) / "slurm-serve" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  json job(const Service& s, std::int64_t id) { return http("GET", s.url() + "/api/v1/jobs/" + std::to_string(id)).data(); }

  // The job's Slurm task as the job folder records it.
  std::string slurm_id(std::int64_t id) {
    std::ifstream in(dir_ / "data" / "shared-results" / ("job-" + std::to_string(id)) / "slurm_id");
    std::string s;
    in >> s;
    return s;
  }

  // Waits until the study has left queued and running; false after `limit`.
  static bool wait_for_study(const Service& s, std::int64_t study, std::chrono::seconds limit) {
    return wait_for([&] {
      const std::string status =
          http("GET", s.url() + "/api/v1/studies/" + std::to_string(study)).data().value("status", "");
      return status != "queued" && status != "running";
    }, limit);
  }
  // Submits `params` and waits until it runs; its id, or 0 with a test failure.
  std::int64_t submit_running(const Service& s, const char* params) {
    const Reply created = http("POST", s.url() + "/api/v1/jobs", params);
    EXPECT_EQ(created.status, 201) << created.body;
    if (created.status != 201) return 0;
    const auto id = created.data()["id"].get<std::int64_t>();
    if (wait_for([&] { return job(s, id).value("status", "") == "running"; }, 60s)) return id;
    ADD_FAILURE() << "job " << id << " did not start running: " << job(s, id).dump();
    return 0;
  }
  static std::string slurm_state(const std::string& slurm_id) {
    const auto r = run_process({"squeue", "-h", "-r", "-t", "all", "-j", slurm_id, "-o", "%T"}, 30);
    return r.out.substr(0, r.out.find('\n'));
  }

  fs::path dir_;
};

const char* kTinyStudy = R"({"base": {"width_mm": 10, "height_mm": 10, "notch_depth_mm": 1.0,
  "max_strain_percent": 0.03, "snapshot_interval_strain_percent": 0.01},
  "sweep": {"seed": [1, 2, 3, 4, 5, 6]}})";

TEST_F(SlurmServeTest, ServiceKilledMidStudyFinishesEveryJobExactlyOnce) {
  std::int64_t study = 0;
  std::vector<std::int64_t> ids;
  std::map<std::int64_t, std::string> tasks;
  {
    Service first(dir_ / "data", dir_ / "serve-1.log");
    ASSERT_FALSE(first.url().empty()) << "serve did not start; see " << dir_ / "serve-1.log";
    const Reply created = http("POST", first.url() + "/api/v1/studies", kTinyStudy);
    ASSERT_EQ(created.status, 201) << created.body;
    const json body = created.data();
    study = body["id"].get<std::int64_t>();
    for (const auto& id : body["job_ids"]) ids.push_back(id.get<std::int64_t>());
    ASSERT_EQ(ids.size(), 6u);
    // Kill it while the study is under way: some done or running, some still waiting.
    ASSERT_TRUE(wait_for([&] {
      const json c = http("GET", first.url() + "/api/v1/studies/" + std::to_string(study)).data()["counts"];
      return c.is_object() && c["running"].get<int>() + c["succeeded"].get<int>() >= 1 &&
             c["queued"].get<int>() >= 2;
    }, 60s));
    for (auto id : ids) tasks[id] = slurm_id(id);
    first.kill_now();
  }
  for (auto id : ids) ASSERT_FALSE(tasks[id].empty()) << "job " << id << " was not submitted";

  Service second(dir_ / "data", dir_ / "serve-2.log");
  ASSERT_FALSE(second.url().empty()) << "serve did not restart; see " << dir_ / "serve-2.log";
  ASSERT_TRUE(wait_for_study(second, study, 120s));
  const json listed = http("GET", second.url() + "/api/v1/jobs?study=" + std::to_string(study)).data();
  ASSERT_EQ(listed["total"].get<int>(), 6) << listed.dump();
  std::set<std::string> arrays;
  for (const auto& j : listed["jobs"]) {
    const auto id = j["id"].get<std::int64_t>();
    EXPECT_EQ(j["status"], "succeeded") << j.dump();
    ASSERT_TRUE(j["summary"].is_object()) << j.dump();
    EXPECT_GT(j["summary"].value("tensile_strength_mpa", 0.0), 0.0) << j.dump();
    EXPECT_EQ(slurm_id(id), tasks[id]) << "job " << id << " was submitted again";
    arrays.insert(tasks[id].substr(0, tasks[id].find('_')));
  }
  ASSERT_EQ(arrays.size(), 1u);
  // The cluster ran the array's six tasks and nothing else for this study.
  const auto q = run_process({"squeue", "-h", "-r", "-t", "all", "-j", *arrays.begin(), "-o", "%i %T"}, 30);
  std::istringstream rows(q.out);
  int completed = 0, rows_seen = 0;
  for (std::string line; std::getline(rows, line);) {
    ++rows_seen;
    completed += line.find("COMPLETED") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(rows_seen, 6) << q.out;
  EXPECT_EQ(completed, 6) << q.out;
  // The results are served from the shared folder.
  const Reply h5 = http("GET", second.url() + "/api/v1/jobs/" + std::to_string(ids[0]) + "/result.h5");
  EXPECT_EQ(h5.status, 200);
  EXPECT_EQ(h5.body.substr(0, 4), "\x89HDF");
  EXPECT_EQ(http("GET", second.url() + "/api/v1/jobs/" + std::to_string(ids[5]) + "/curve").status, 200);
}

// A default specimen runs for minutes on this machine: long enough to act on it.
const char* kLongJob = R"({"seed": 5})";

TEST_F(SlurmServeTest, CancelThroughTheApiReachesScancel) {
  Service s(dir_ / "data", dir_ / "serve.log");
  ASSERT_FALSE(s.url().empty());
  const std::int64_t id = submit_running(s, kLongJob);
  ASSERT_GT(id, 0);
  const std::string task = slurm_id(id);
  ASSERT_EQ(slurm_state(task), "RUNNING");
  const Reply cancelled = http("DELETE", s.url() + "/api/v1/jobs/" + std::to_string(id));
  EXPECT_LT(cancelled.status, 300) << cancelled.body;
  EXPECT_EQ(job(s, id).value("status", ""), "cancelled");
  EXPECT_TRUE(wait_for([&] { return slurm_state(task) == "CANCELLED"; }, 10s)) << slurm_state(task);
}

TEST_F(SlurmServeTest, TaskKilledOnTheClusterShowsAsFailedWithItsReason) {
  Service s(dir_ / "data", dir_ / "serve.log");
  ASSERT_FALSE(s.url().empty());
  const std::int64_t id = submit_running(s, kLongJob);
  ASSERT_GT(id, 0);
  // The OOM killer, or an administrator on the node: SIGKILL to every process of the task.
  const fs::path started = dir_ / "data" / "shared-results" / ("job-" + std::to_string(id)) / "started";
  ASSERT_TRUE(wait_for([&] { return fs::exists(started); }, 10s));
  std::ifstream in(started);
  std::string task, raw, host, pid;
  in >> task >> raw >> host >> pid;
  ASSERT_EQ(::kill(-getpgid(std::stoi(pid)), SIGKILL), 0) << std::strerror(errno);
  ASSERT_TRUE(wait_for([&] { return job(s, id).value("status", "") == "failed"; }, 30s))
      << job(s, id).dump();
  const std::string error = job(s, id).value("error", "");
  EXPECT_NE(error.find("FAILED"), std::string::npos) << error;
  EXPECT_NE(error.find("SIGKILL"), std::string::npos) << error;
  EXPECT_NE(error.find("Slurm task " + task), std::string::npos) << error;
}

// Issue 22: a study sweeping the test runs both kinds on the cluster, and the compression
// job comes back through the shared folder as the tension job does: its summary in
// compression's words, its curve and its result file.
TEST_F(SlurmServeTest, StudySweepingTheTestRunsCompressionOnTheCluster) {
  Service s(dir_ / "data", dir_ / "serve.log");
  ASSERT_FALSE(s.url().empty()) << "serve did not start; see " << dir_ / "serve.log";
  const Reply created = http("POST", s.url() + "/api/v1/studies", R"({"base": {"width_mm": 10,
    "height_mm": 10, "notch_depth_mm": 1.0, "strain_rate_per_s": 1.0, "max_strain_percent": 0.3,
    "snapshot_interval_strain_percent": 0.1},
    "sweep": {"test": ["tension", "compression"]}})");
  ASSERT_EQ(created.status, 201) << created.body;
  const auto study = created.data()["id"].get<std::int64_t>();
  ASSERT_TRUE(wait_for_study(s, study, 120s));
  const json listed = http("GET", s.url() + "/api/v1/jobs?study=" + std::to_string(study)).data();
  ASSERT_EQ(listed["total"].get<int>(), 2) << listed.dump();
  std::set<std::string> tests;
  for (const auto& j : listed["jobs"]) {
    ASSERT_EQ(j["status"], "succeeded") << j.dump();
    const auto id = j["id"].get<std::int64_t>();
    EXPECT_FALSE(slurm_id(id).empty()) << "job " << id << " did not run on the cluster";
    const std::string test = j["params"].value("test", "tension");
    tests.insert(test);
    const json& summary = j["summary"];
    if (test == "compression") {
      EXPECT_GT(summary.value("compressive_strength_mpa", 0.0), 0.0) << summary.dump();
      EXPECT_GT(summary.value("elastic_modulus_gpa", 0.0), 0.0) << summary.dump();
    } else {
      EXPECT_GT(summary.value("tensile_strength_mpa", 0.0), 0.0) << summary.dump();
    }
    const Reply curve = http("GET", s.url() + "/api/v1/jobs/" + std::to_string(id) + "/curve");
    EXPECT_EQ(curve.status, 200) << curve.body;
    const Reply h5 = http("GET", s.url() + "/api/v1/jobs/" + std::to_string(id) + "/result.h5");
    EXPECT_EQ(h5.body.substr(0, 4), "\x89HDF") << "job " << id;
  }
  EXPECT_EQ(tests, (std::set<std::string>{"compression", "tension"}));
}

}  // namespace
}  // namespace porodem
