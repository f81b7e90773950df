// `porodem calibrate` against the real service and the real solver on tiny specimens: a
// modulus measured at a known contact modulus is recovered; a modulus no contact modulus
// in range gives stops as unreachable, with the reason; refusals exit 2 naming the field.
#include <fstream>

#include <gtest/gtest.h>

#include "http/http_client.hpp"
#include "jobs/temp_dir.hpp"
#include "server/serve_process.hpp"

namespace porodem::server {
namespace {

using nlohmann::json;
using porodem::testing::run_porodem;
using porodem::testing::ServeProcess;

const json kTiny = {{"width_mm", 8}, {"height_mm", 8}, {"strain_rate_per_s", 1.0}};

TEST(CalibrateCli, RecoversAKnownModulusAndStopsAtAnUnreachableOne) {
  const auto dir = porodem::testing::fresh_dir("calibrate");
  ServeProcess serve(dir + "/data", 2);
  std::string out;
  // The modulus of this specimen at E_c = 35 GPa: the target; the calibration starts at 27.
  json reference = kTiny;
  reference["contact_modulus_gpa"] = 35.0;
  reference["seed"] = 4;
  const std::string params = dir + "/reference.json";
  std::ofstream(params) << reference.dump();
  ASSERT_EQ(run_porodem({"submit", "--server", serve.url(), "--params", params, "--wait", "--json"}, out), 0) << out;
  const double target = json::parse(out.substr(out.find('{')))["summary"]["elastic_modulus_gpa"].get<double>();

  const std::string file = dir + "/calibration.json";
  std::ofstream(file) << json{{"base", kTiny}, {"free", {"contact_modulus_gpa"}},
                              {"targets", {{"elastic_modulus_gpa", target}}}, {"seeds", {4}}, {"tolerance", 0.02}}.dump();
  ASSERT_EQ(run_porodem({"calibrate", file, "--server", serve.url(), "--wait"}, out), 0) << out;
  EXPECT_NE(out.find("succeeded (converged)"), std::string::npos) << out;
  EXPECT_NE(out.find("contact_modulus_gpa = "), std::string::npos) << out;
  EXPECT_NE(out.find("as a study's base: {"), std::string::npos) << out;
  ASSERT_EQ(run_porodem({"status", "1", "--calibration", "--server", serve.url(), "--json"}, out), 0) << out;
  const json c = json::parse(out.substr(out.find('{')));
  const json& best = c["iterations"][c["best_iteration"].get<std::size_t>()];
  EXPECT_LE(std::abs(best["targets"]["elastic_modulus_gpa"]["mean"].get<double>() / target - 1), 0.02);
  EXPECT_EQ(run_porodem({"cancel", "1", "--calibration", "--server", serve.url()}, out), 1);
  EXPECT_NE(out.find("already_finished"), std::string::npos) << out;

  // E_c is at most 1000 GPa: a modulus of 100000 GPa cannot be reached.
  std::ofstream(file) << json{{"base", kTiny}, {"free", {"contact_modulus_gpa"}},
                              {"targets", {{"elastic_modulus_gpa", 1e5}}}, {"seeds", {4}}}.dump();
  EXPECT_EQ(run_porodem({"calibrate", file, "--server", serve.url(), "--wait"}, out), 1) << out;
  EXPECT_NE(out.find("failed (unreachable)"), std::string::npos) << out;
  EXPECT_NE(out.find("above its maximum 1000 GPa"), std::string::npos) << out;

  std::ofstream(file) << json{{"free", {"damping"}}, {"targets", {{"elastic_modulus_gpa", 16}}}}.dump();
  EXPECT_EQ(run_porodem({"calibrate", file, "--server", serve.url()}, out), 2) << out;
  EXPECT_NE(out.find("(field free[0])"), std::string::npos) << out;
  EXPECT_EQ(run_porodem({"calibrate", dir + "/missing.json", "--server", serve.url()}, out), 2) << out;
}

}  // namespace
}  // namespace porodem::server
