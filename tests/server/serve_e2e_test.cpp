// End to end against the real `porodem serve` and the real solver over loopback HTTP:
// a small study of tiny specimens followed by SSE, curves, summary, HDF5 download read
// back with ResultFile; kill -9 mid-study and restart (every job finishes once); many
// concurrent clients; bad input; graceful SIGTERM; the CLI client.
#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "http/http_client.hpp"
#include "jobs/results/result_file.hpp"
#include "jobs/store/sqlite_database.hpp"
#include "jobs/service_fixture.hpp"
#include "server/serve_process.hpp"

namespace porodem::server {
namespace {

using nlohmann::json;
using porodem::testing::ServeProcess;
namespace fs = std::filesystem;

HttpClient client_of(const ServeProcess& p) { return HttpClient(ServerUrl::parse(p.url())); }

json study_body(double size_mm, const json& seeds, const json& rates) {
  return {{"base", {{"width_mm", size_mm}, {"height_mm", size_mm}, {"notch_depth_mm", 1.0}}},
          {"sweep", {{"strain_rate_per_s", rates}, {"seed", seeds}}}};
}

// Waits until every job of the study has finished; returns the study JSON.
json wait_study(const HttpClient& c, std::int64_t id, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  json s;
  while (std::chrono::steady_clock::now() < end) {
    s = c.request("GET", "/api/v1/studies/" + std::to_string(id)).json();
    const auto& n = s["counts"];
    if (n["queued"] == 0 && n["running"] == 0) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return s;
}

TEST(ServeEndToEnd, StudyFollowedBySseWithCurvesSummaryAndHdf5) {
  const auto dir = porodem::testing::fresh_dir("e2e");
  ServeProcess serve(dir + "/data", 2);
  const auto c = client_of(serve);
  // About half a second per job: long enough for progress reports (every 0.25 s).
  auto r = c.request("POST", "/api/v1/studies", study_body(16, {1, 2}, {0.2, 0.3}).dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const auto sid = r.json()["id"].get<std::int64_t>();
  ASSERT_EQ(r.json()["job_count"], 4);

  std::map<std::int64_t, std::string> status;
  int progress_events = 0;
  double last_fraction = -1;
  c.follow_events("/api/v1/events?study=" + std::to_string(sid), [&](const std::string& type, const std::string& data) {
    const auto e = json::parse(data);
    status[e["id"].get<std::int64_t>()] = e["status"].get<std::string>();
    if (type == "progress") {
      ++progress_events;
      last_fraction = e["progress"]["fraction"].get<double>();
      EXPECT_GE(last_fraction, 0.0);
      EXPECT_LE(last_fraction, 1.0);
    }
    int done = 0;
    for (const auto& [id, s] : status) done += s == "succeeded" || s == "failed" ? 1 : 0;
    return done < 4;
  });
  ASSERT_EQ(status.size(), 4u);
  for (const auto& [id, s] : status) EXPECT_EQ(s, "succeeded") << "job " << id;
  EXPECT_GT(progress_events, 0);

  const json summary = c.request("GET", "/api/v1/studies/" + std::to_string(sid) + "/summary").json();
  ASSERT_EQ(summary["jobs"].size(), 4u);
  ASSERT_EQ(summary["groups"].size(), 2u);
  for (const auto& g : summary["groups"]) {
    EXPECT_EQ(g["tensile_strength_mpa"]["n"], 2);
    EXPECT_GT(g["tensile_strength_mpa"]["mean"].get<double>(), 0.1);
  }
  ASSERT_EQ(summary["series"].size(), 2u);

  for (const auto& row : summary["jobs"]) {
    const std::string base = "/api/v1/jobs/" + std::to_string(row["job_id"].get<std::int64_t>());
    const auto job = c.request("GET", base).json();
    const auto curve = c.request("GET", base + "/curve");
    ASSERT_EQ(curve.status, 200);
    EXPECT_GT(curve.json()["count"].get<int>(), 5);
    const auto csv = c.request("GET", base + "/curve?format=csv");
    EXPECT_EQ(static_cast<long>(std::count(csv.body.begin(), csv.body.end(), '\n')), curve.json()["count"].get<long>() + 1);
    EXPECT_EQ(c.request("GET", base + "/breaks").status, 200);
    EXPECT_EQ(c.request("GET", base + "/snapshots").status, 200);
    EXPECT_DOUBLE_EQ(row["tensile_strength_mpa"].get<double>(), job["summary"]["tensile_strength_mpa"].get<double>());

    const std::string file = dir + "/job-" + std::to_string(job["id"].get<int>()) + ".h5";
    ASSERT_EQ(c.download(base + "/result.h5", file), 200);
    const auto result = ResultFile::open(file);
    EXPECT_TRUE(result.complete());
    EXPECT_DOUBLE_EQ(result.summary()["tensile_strength_mpa"].get<double>(), job["summary"]["tensile_strength_mpa"].get<double>());
    EXPECT_EQ(result.curve()["count"], curve.json()["count"]);
    EXPECT_EQ(result.parameters()["seed"], job["params"]["seed"]);
  }
}

TEST(ServeEndToEnd, KilledMidStudyEveryJobFinishesOnceAfterRestart) {
  const auto dir = porodem::testing::fresh_dir("e2e");
  const std::string data = dir + "/data";
  std::int64_t sid = 0;
  std::set<std::int64_t> ids;
  {
    ServeProcess serve(data, 2);
    const auto c = client_of(serve);
    auto r = c.request("POST", "/api/v1/studies", study_body(20, {1, 2, 3, 4}, {1.0, 1.5}).dump());
    ASSERT_EQ(r.status, 201) << r.body;
    const json created = r.json();
    sid = created["id"].get<std::int64_t>();
    for (const auto& id : created["job_ids"]) ids.insert(id.get<std::int64_t>());
    ASSERT_EQ(ids.size(), 8u);
    // Kill while jobs run: after the first has finished, before the last.
    ASSERT_TRUE(porodem::testing::wait_until([&] {
      const auto n = c.request("GET", "/api/v1/studies/" + std::to_string(sid)).json()["counts"];
      return n["succeeded"].get<int>() >= 1 && n["running"].get<int>() >= 1;
    }, 60));
    serve.kill9();
  }
  {
    // Between the lives: the store says some jobs are still running.
    Database db(data + "/porodem.db");
    auto q = db.prepare("SELECT COUNT(*) FROM jobs WHERE status = 'running'");
    ASSERT_TRUE(q.step());
    EXPECT_GE(q.integer(0), 1);
  }
  ServeProcess serve(data, 2);
  const auto c = client_of(serve);
  const json study = wait_study(c, sid, 120);
  EXPECT_EQ(study["counts"]["succeeded"], 8) << study.dump();
  const json list = c.request("GET", "/api/v1/jobs?limit=100").json();
  EXPECT_EQ(list["total"], 8);  // none duplicated, none lost
  std::set<std::int64_t> seen;
  int reruns = 0;
  for (const auto& j : list["jobs"]) {
    seen.insert(j["id"].get<std::int64_t>());
    EXPECT_EQ(j["status"], "succeeded");
    reruns += j["attempts"].get<int>() > 1 ? 1 : 0;
    const auto result = ResultFile::open(data + "/results/" + std::to_string(j["id"].get<int>()) + ".h5");
    EXPECT_TRUE(result.complete());
    EXPECT_EQ(result.parameters()["seed"], j["params"]["seed"]);
  }
  EXPECT_EQ(seen, ids);
  EXPECT_GE(reruns, 1);
  for (const auto& f : fs::directory_iterator(data + "/results"))
    EXPECT_NE(f.path().extension(), ".part") << f.path();
}

TEST(ServeEndToEnd, ConcurrentClientsAndBadInputKeepTheStoreConsistent) {
  const auto dir = porodem::testing::fresh_dir("e2e");
  ServeProcess serve(dir + "/data", 2);
  const auto c = client_of(serve);
  const json tiny = {{"width_mm", 8}, {"height_mm", 8}, {"strain_rate_per_s", 1.0}};
  const auto first = c.request("POST", "/api/v1/jobs", tiny.dump()).json()["id"].get<std::int64_t>();
  ASSERT_TRUE(porodem::testing::wait_until([&] {
    return c.request("GET", "/api/v1/jobs/" + std::to_string(first)).json()["status"] == "succeeded";
  }));

  constexpr int kClients = 16, kRequests = 15;
  std::atomic<int> created{0}, bad{0}, refused{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kClients; ++t) {
    threads.emplace_back([&, t] {
      const auto mine = client_of(serve);
      for (int i = 0; i < kRequests; ++i) {
        try {
          ClientResponse r;
          switch ((t + i) % 6) {
            case 0: {
              json j = tiny;
              j["seed"] = 100 + t * kRequests + i;
              r = mine.request("POST", "/api/v1/jobs", j.dump());
              created += r.status == 201;
              bad += r.status != 201;
              break;
            }
            case 1:  // bad input: must be refused with a JSON error, never stored
              r = mine.request("POST", "/api/v1/jobs", i % 2 ? "{\"saturation\": " : "{\"width_mm\": \"8\"}");
              refused += r.status == 400 && r.json()["error"].is_object();
              break;
            case 2: r = mine.request("GET", "/api/v1/jobs/" + std::to_string(first) + "/curve"); break;
            case 3: r = mine.request("GET", "/api/v1/jobs/" + std::to_string(first)); break;
            case 4: r = mine.request("GET", "/api/v1/jobs?limit=50"); break;
            default: r = mine.request("GET", "/api/v1/jobs/99999"); refused += r.status == 404; break;
          }
          if (r.status >= 500 || r.json().is_null()) ++bad;
        } catch (const std::exception&) {
          ++bad;
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(bad, 0);
  EXPECT_GT(refused, 0);
  EXPECT_TRUE(porodem::testing::wait_until([&] {
    return c.request("GET", "/api/v1/jobs?status=succeeded&limit=1").json()["total"] == created + 1;
  }, 120));

  // Hostile requests: the service answers 4xx and keeps running with every job.
  EXPECT_EQ(c.request("POST", "/api/v1/jobs", std::string(2 << 20, '{')).status, 413);
  EXPECT_EQ(c.request("POST", "/api/v1/jobs", std::string(2000, '[')).status, 400);
  EXPECT_EQ(c.request("POST", "/api/v1/jobs", json({{"width_mm", 1e9}}).dump()).status, 400);
  EXPECT_EQ(c.request("POST", "/api/v1/jobs", json({{"bogus_field", 1}}).dump()).json()["error"]["field"], "bogus_field");
  EXPECT_EQ(c.request("GET", "/../../etc/passwd").status / 100, 4);
  EXPECT_EQ(c.request("GET", "/%2e%2e/%2e%2e/etc/passwd").status / 100, 4);
  EXPECT_EQ(c.request("DELETE", "/api/v1/jobs/424242").status, 404);
  EXPECT_EQ(c.request("GET", "/healthz").status, 200);
  const json all = c.request("GET", "/api/v1/jobs?limit=1000").json();
  EXPECT_EQ(all["total"], created + 1);
  porodem::testing::expect_store_intact(dir + "/data/porodem.db");
}

TEST(ServeEndToEnd, SigtermStopsGracefullyAndTheJobRunsAgain) {
  const auto dir = porodem::testing::fresh_dir("e2e");
  std::int64_t id = 0;
  {
    ServeProcess serve(dir + "/data", 1);
    const auto c = client_of(serve);
    // Slow enough to be running when the signal comes.
    id = c.request("POST", "/api/v1/jobs", json({{"width_mm", 30}, {"height_mm", 30}, {"strain_rate_per_s", 0.5}}).dump())
             .json()["id"].get<std::int64_t>();
    ASSERT_TRUE(porodem::testing::wait_until([&] {
      return c.request("GET", "/api/v1/jobs/" + std::to_string(id)).json()["status"] == "running";
    }));
    EXPECT_EQ(serve.terminate(10), 0);
  }
  ServeProcess serve(dir + "/data", 1);
  const auto c = client_of(serve);
  ASSERT_TRUE(porodem::testing::wait_until([&] {
    return c.request("GET", "/api/v1/jobs/" + std::to_string(id)).json()["status"] == "succeeded";
  }, 120));
  EXPECT_EQ(c.request("GET", "/api/v1/jobs/" + std::to_string(id)).json()["attempts"], 2);
}

// A summary without what differs between two runs of the same inputs: wall times, and
// what a checkpoint said.
json comparable(json summary) {
  for (const char* k : {"wall_s", "wall_dem_s", "wall_fluid_s", "wall_remesh_s", "checkpoint_refused"}) summary.erase(k);
  return summary;
}

TEST(ServeEndToEnd, KillNineMidWetQuasiStaticJobResumesFromItsCheckpointBitIdentical) {
  const auto dir = porodem::testing::fresh_dir("e2e");
  const std::string data = dir + "/data";
  // Saturated and slow: about 8 s of run, checkpoints every half second.
  const json params = {{"width_mm", 20}, {"height_mm", 20}, {"strain_rate_per_s", 0.1}, {"saturation", 1.0}};
  std::int64_t id = 0;
  std::int64_t steps_at_kill = 0;
  {
    ServeProcess serve(data, 1, {"--checkpoint-interval", "0.5"});
    const auto c = client_of(serve);
    id = c.request("POST", "/api/v1/jobs", params.dump()).json()["id"].get<std::int64_t>();
    ASSERT_TRUE(porodem::testing::wait_until([&] {
      const json j = c.request("GET", "/api/v1/jobs/" + std::to_string(id)).json();
      steps_at_kill = j["progress"]["steps"].get<std::int64_t>();
      return j["progress"]["fraction"].get<double>() > 0.3;
    }, 120));
    ASSERT_TRUE(fs::exists(data + "/results/" + std::to_string(id) + ".h5.checkpoint"));
    serve.kill9();
  }
  ServeProcess serve(data, 1, {"--checkpoint-interval", "0.5"});
  const auto c = client_of(serve);
  json job;
  ASSERT_TRUE(porodem::testing::wait_until([&] {
    job = c.request("GET", "/api/v1/jobs/" + std::to_string(id)).json();
    return job["status"] == "succeeded" || job["status"] == "failed";
  }, 120));
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["attempts"], 2);
  EXPECT_EQ(job["resumes"], 1);
  ASSERT_TRUE(job["resumed_from_step"].is_number()) << job.dump();
  // Not from 0, and at most about one interval before the kill.
  EXPECT_GT(job["resumed_from_step"].get<std::int64_t>(), 0);
  EXPECT_LE(job["resumed_from_step"].get<std::int64_t>(), steps_at_kill + 256);
  EXPECT_FALSE(fs::exists(data + "/results/" + std::to_string(id) + ".h5.checkpoint"));
  const std::string metrics = c.request("GET", "/metrics").body;
  EXPECT_NE(metrics.find("porodem_job_resumes_total 1\n"), std::string::npos);
  // The same inputs computed without interruption.
  json again = params;
  again["recompute"] = true;
  const auto id2 = c.request("POST", "/api/v1/jobs", again.dump()).json()["id"].get<std::int64_t>();
  json whole;
  ASSERT_TRUE(porodem::testing::wait_until([&] {
    whole = c.request("GET", "/api/v1/jobs/" + std::to_string(id2)).json();
    return whole["status"] == "succeeded" || whole["status"] == "failed";
  }, 120));
  EXPECT_EQ(whole["resumes"], 0);
  EXPECT_EQ(comparable(job["summary"]), comparable(whole["summary"]));
  const auto curve = [&](std::int64_t j) { return c.request("GET", "/api/v1/jobs/" + std::to_string(j) + "/curve?format=csv").body; };
  EXPECT_EQ(curve(id), curve(id2));
  const auto breaks = [&](std::int64_t j) {
    json b = c.request("GET", "/api/v1/jobs/" + std::to_string(j) + "/breaks").json();
    b.erase("job_id");
    return b;
  };
  EXPECT_EQ(breaks(id), breaks(id2));
}

TEST(ServeEndToEnd, SecondServerOnTheDataFolderIsRefusedNamingFolderAndPid) {
  const auto dir = porodem::testing::fresh_dir("e2e");
  ServeProcess first(dir + "/data", 1);
  // `timeout`: without the lock the second server would run (and this test hang) forever.
  const std::string cmd = "timeout 20 " + std::string(PORODEM_BINARY) + " serve --port 0 --data '" +
                          dir + "/data' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string output;
  char buf[1024];
  while (const auto n = fread(buf, 1, sizeof buf, p)) output.append(buf, n);
  const int status = pclose(p);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;
  EXPECT_NE(output.find(dir + "/data is in use"), std::string::npos) << output;
  EXPECT_NE(output.find("PID " + std::to_string(first.pid())), std::string::npos) << output;
  // The first one still answers.
  EXPECT_EQ(client_of(first).request("GET", "/healthz").status, 200);
}

TEST(ServeEndToEnd, BackupWhileServingCopiesEveryJobAndRestores) {
  const auto dir = porodem::testing::fresh_dir("e2e");
  ServeProcess serve(dir + "/data", 1);
  const auto c = client_of(serve);
  for (int seed = 1; seed <= 3; ++seed)
    ASSERT_EQ(c.request("POST", "/api/v1/jobs", json({{"width_mm", 8}, {"height_mm", 8}, {"strain_rate_per_s", 1.0},
                                                      {"seed", seed}}).dump()).status, 201);
  std::string out;
  ASSERT_EQ(porodem::testing::run_porodem({"backup", "--data", dir + "/data", "--out", dir + "/copy.db"}, out), 0) << out;
  EXPECT_FALSE(fs::exists(dir + "/copy.db.part"));
  {
    porodem::Database copy(dir + "/copy.db");
    auto s = copy.prepare("SELECT COUNT(*) FROM jobs");
    ASSERT_TRUE(s.step());
    EXPECT_EQ(s.integer(0), 3);
  }
  // Refusals name what is wrong and change nothing.
  EXPECT_EQ(porodem::testing::run_porodem({"backup", "--data", dir + "/data", "--out", dir + "/copy.db"}, out), 2);
  EXPECT_NE(out.find("exists already"), std::string::npos) << out;
  EXPECT_EQ(porodem::testing::run_porodem({"backup", "--data", dir + "/nowhere", "--out", dir + "/x.db"}, out), 2);
  EXPECT_NE(out.find("holds no porodem.db"), std::string::npos) << out;
  serve.terminate();
  // Restore as docs/OPERATIONS.md says: service stopped, the copy in place of porodem.db.
  fs::create_directories(dir + "/restored");
  fs::copy_file(dir + "/copy.db", dir + "/restored/porodem.db");
  ServeProcess restored(dir + "/restored", 1);
  EXPECT_EQ(client_of(restored).request("GET", "/api/v1/jobs").json()["total"], 3);
}

TEST(ServeEndToEnd, PurgeOnTheWireAndRetentionDaysPurgesOnlyOldResults) {
  const auto dir = porodem::testing::fresh_dir("e2e");
  std::string out;
  EXPECT_EQ(porodem::testing::run_porodem({"serve", "--port", "0", "--data", dir + "/bad", "--retention-days", "-1"}, out), 2);
  EXPECT_NE(out.find("--retention-days must be a whole number in [0, 36500]"), std::string::npos) << out;
  const auto job = json({{"width_mm", 8}, {"height_mm", 8}, {"strain_rate_per_s", 1.0}});
  std::vector<std::int64_t> ids;
  {
    ServeProcess serve(dir + "/data", 1);
    const auto c = client_of(serve);
    for (int seed = 1; seed <= 3; ++seed) {
      json j = job;
      j["seed"] = seed;
      const auto r = c.request("POST", "/api/v1/jobs", j.dump());
      ASSERT_EQ(r.status, 201) << r.body;
      ids.push_back(r.json()["id"].get<std::int64_t>());
    }
    for (auto id : ids)
      ASSERT_TRUE(porodem::testing::wait_until([&] {
        return c.request("GET", "/api/v1/jobs/" + std::to_string(id)).json()["status"] == "succeeded";
      }, 120));
    const std::string base = "/api/v1/jobs/" + std::to_string(ids[2]);
    const auto purged = c.request("DELETE", base + "?purge=true");
    ASSERT_EQ(purged.status, 200) << purged.body;
    EXPECT_EQ(purged.json()["purged"], true);
    const auto gone = c.request("GET", base + "/curve");
    EXPECT_EQ(gone.status, 410);
    EXPECT_EQ(gone.json()["error"]["code"], "result_purged");
    serve.terminate();
  }
  {
    // Job 1 finished ten days ago, as far as the store knows.
    porodem::Database db(dir + "/data/porodem.db");
    db.prepare("UPDATE jobs SET finished_at = ?2 WHERE id = ?1")
        .bind(1, ids[0])
        .bind(2, porodem::utc_iso(std::chrono::system_clock::now() - std::chrono::hours(24 * 10)))
        .run();
  }
  ServeProcess serve(dir + "/data", 1, {"--retention-days", "7"});
  const auto c = client_of(serve);
  EXPECT_TRUE(porodem::testing::wait_until([&] {
    return c.request("GET", "/api/v1/jobs/" + std::to_string(ids[0])).json()["purged"] == true;
  }, 20)) << "the sweep at start purges a job finished 10 days ago";
  EXPECT_EQ(c.request("GET", "/api/v1/jobs/" + std::to_string(ids[0]) + "/curve").status, 410);
  EXPECT_FALSE(fs::exists(dir + "/data/results/" + std::to_string(ids[0]) + ".h5"));
  EXPECT_EQ(c.request("GET", "/api/v1/jobs/" + std::to_string(ids[1])).json()["purged"], false);
  EXPECT_EQ(c.request("GET", "/api/v1/jobs/" + std::to_string(ids[1]) + "/curve").status, 200);
}

TEST(ServeEndToEnd, CliClientSubmitsWaitsFetchesAndCancels) {
  const auto dir = porodem::testing::fresh_dir("e2e");
  ServeProcess serve(dir + "/data", 2);
  std::string out;
  ASSERT_EQ(porodem::testing::run_porodem({"submit", "--server", serve.url(), "--width_mm", "8", "--height_mm", "8",
                                           "--strain_rate_per_s", "1.0", "--wait", "--json"}, out), 0) << out;
  const json job = json::parse(out.substr(out.find('{')));
  EXPECT_EQ(job["status"], "succeeded");
  const std::string id = std::to_string(job["id"].get<int>());
  ASSERT_EQ(porodem::testing::run_porodem({"status", id, "--server", serve.url()}, out), 0);
  EXPECT_NE(out.find("succeeded"), std::string::npos);
  EXPECT_NE(out.find("f_t"), std::string::npos);
  ASSERT_EQ(porodem::testing::run_porodem({"fetch", id, "--server", serve.url(), "--curve", dir + "/c.csv", "--h5", dir + "/r.h5"}, out), 0) << out;
  EXPECT_TRUE(ResultFile::open(dir + "/r.h5").complete());
  EXPECT_EQ(std::ifstream(dir + "/c.csv").get(), 't');  // "time,strain,..."
  EXPECT_EQ(porodem::testing::run_porodem({"cancel", id, "--server", serve.url()}, out), 1);
  EXPECT_NE(out.find("already_finished"), std::string::npos);

  std::ofstream(dir + "/study.json") << study_body(8, {1, 2}, {1.0}).dump();
  ASSERT_EQ(porodem::testing::run_porodem({"study", dir + "/study.json", "--server", serve.url(), "--wait"}, out), 0) << out;
  EXPECT_NE(out.find("Per job:"), std::string::npos);
  EXPECT_NE(out.find("Per group"), std::string::npos);
  EXPECT_NE(out.find("f_t against saturation"), std::string::npos);
  EXPECT_EQ(porodem::testing::run_porodem({"status", "999", "--server", serve.url()}, out), 1);

  // A permeability job: figures in the summary, no result file.
  ASSERT_EQ(porodem::testing::run_porodem({"submit", "--server", serve.url(), "--kind", "permeability", "--width_mm", "8",
                                           "--height_mm", "8", "--notch_depth_mm", "0", "--wait", "--json"}, out), 0) << out;
  const json perm = json::parse(out.substr(out.find('{')));
  EXPECT_EQ(perm["kind"], "permeability");
  EXPECT_GT(perm["summary"]["permeability_m2"].get<double>(), 0.0);
  const auto c = client_of(serve);
  EXPECT_EQ(c.request("GET", "/api/v1/jobs/" + std::to_string(perm["id"].get<int>()) + "/curve").json()["error"]["code"],
            "no_result_file");
  EXPECT_EQ(porodem::testing::run_porodem({"serve", "--host", "0.0.0.0", "--port", "0"}, out), 2);
  EXPECT_NE(out.find("without --token"), std::string::npos);
}

}  // namespace
}  // namespace porodem::server
