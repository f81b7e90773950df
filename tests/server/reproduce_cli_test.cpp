// `porodem reproduce`: refused flags name the flag and exit 2 without touching a service; the
// quick reproduction end to end against a real `porodem serve` (two workers, the real
// solver) writes DIR/report.html, self-contained, within the quick run's time budget.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <gtest/gtest.h>

#include "jobs/temp_dir.hpp"
#include "server/serve_process.hpp"

namespace porodem::server {
namespace {

using porodem::testing::run_porodem;
using porodem::testing::ServeProcess;

TEST(ReproduceCli, RefusedFlagsNameTheFlag) {
  std::string out;
  // Nothing listens on port 9: a refusal must come before any connection.
  EXPECT_EQ(run_porodem({"reproduce", "--fast", "--server", "http://127.0.0.1:9"}, out), 2) << out;
  EXPECT_NE(out.find("unknown flag --fast"), std::string::npos) << out;
  EXPECT_EQ(run_porodem({"reproduce", "--out"}, out), 2) << out;
  EXPECT_NE(out.find("flag --out needs a value"), std::string::npos) << out;
  EXPECT_EQ(run_porodem({"reproduce", "--seeds", "1,x", "--server", "http://127.0.0.1:9"}, out), 2) << out;
  EXPECT_NE(out.find("--seeds must be comma-separated whole numbers"), std::string::npos) << out;
  EXPECT_EQ(run_porodem({"reproduce", "extra", "--server", "http://127.0.0.1:9"}, out), 2) << out;
  EXPECT_NE(out.find("\"extra\""), std::string::npos) << out;
  EXPECT_EQ(run_porodem({"reproduce", "--help"}, out), 0) << out;
  EXPECT_NE(out.find("--quick"), std::string::npos) << out;
  EXPECT_EQ(run_porodem({"--help"}, out), 0);
  EXPECT_NE(out.find("reproduce"), std::string::npos) << out;
}

TEST(ReproduceCli, RefusalFromTheServiceExitsTwo) {
  const auto dir = porodem::testing::fresh_dir("reproduce");
  ServeProcess serve(dir + "/data", 1);
  std::string out;
  EXPECT_EQ(run_porodem({"reproduce", "--seeds", "1,2,3,4,5,6", "--server", serve.url()}, out), 2) << out;
  EXPECT_NE(out.find("(field seeds)"), std::string::npos) << out;
}

// The one end-to-end quick run (about a minute on the 2-core machine): five real jobs.
TEST(ReproduceCli, QuickRunWritesTheReport) {
  const auto dir = porodem::testing::fresh_dir("reproduce");
  ServeProcess serve(dir + "/data", 2);
  std::string out;
  const auto start = std::chrono::steady_clock::now();
  const int status = run_porodem({"reproduce", "--quick", "--server", serve.url(), "--out", dir + "/out"}, out);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "quick reproduction: " << wall << " s wall (submit to report written), 2 workers\n";
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("report: " + dir + "/out/report.html"), std::string::npos) << out;
  EXPECT_NE(out.find("Fig. 2: tensile strength f_t"), std::string::npos) << out;
  std::ifstream in(dir + "/out/report.html");
  std::stringstream html;
  html << in.rdbuf();
  const std::string h = html.str();
  ASSERT_GT(h.size(), 5000u);
  EXPECT_EQ(h.find("http://"), std::string::npos);
  EXPECT_EQ(h.find("https://"), std::string::npos);
  EXPECT_EQ(h.find("no result to draw yet"), std::string::npos);
  EXPECT_NE(h.find("id=\"row-permeability\""), std::string::npos);
  std::ifstream rows_md(dir + "/out/rows.md");
  std::stringstream md;
  md << rows_md.rdbuf();
  EXPECT_NE(md.str().find("| Section 3: permeability (Darcy), rigid 10 x 10 mm |"), std::string::npos) << md.str();
  // The quick run's budget (issue 19: under two minutes), with room for a shared machine.
  EXPECT_LT(wall, 180.0);
}

}  // namespace
}  // namespace porodem::server
