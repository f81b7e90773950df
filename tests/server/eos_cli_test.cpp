// `porodem eos` as a user runs it: water vapour on the saturation line (the pressure at which
// pore water cavitates), a vapour pressure of the user's choosing, and the temperatures
// where the saturation line does not exist refused with a message and exit status 2.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "server/serve_process.hpp"

namespace porodem::server {
namespace {

using nlohmann::json;
using porodem::testing::run_porodem;

// `porodem eos ARGS --json`, parsed; fails the test when it does not exit 0.
json eos_json(std::vector<std::string> args) {
  args.insert(args.begin(), "eos");
  args.push_back("--json");
  std::string out;
  const int status = run_porodem(args, out);
  EXPECT_EQ(status, 0) << out;
  return status == 0 ? json::parse(out) : json::object();
}

TEST(EosCli, VapourAtTheSaturationPressure) {
  const json j = eos_json({"--fluid", "vapour", "--temperature-k", "293.15"});
  EXPECT_EQ(j["fluid"], "vapour");
  EXPECT_EQ(j["temperature_k"].get<double>(), 293.15);
  // IAPWS: p_sat(20 C) = 2339 Pa.
  const double p_sat = j["saturation_pressure_pa"].get<double>();
  EXPECT_NEAR(p_sat, 2339.0, 1e-3 * 2339.0);
  // Without --pressure-mpa the vapour is taken at p_sat, where it is nearly an ideal gas:
  // rho = p W / (R T).
  EXPECT_EQ(j["pressure_pa"].get<double>(), p_sat);
  EXPECT_NEAR(j["density_kg_m3"].get<double>(), p_sat * 18.01528 / (8314.0 * 293.15),
              0.01 * 0.0173);
  EXPECT_NEAR(j["molar_volume_m3_kmol"].get<double>(),
              18.01528 / j["density_kg_m3"].get<double>(), 1e-9 * 1041.0);
  EXPECT_GT(j["bulk_modulus_pa"].get<double>(), 0.9 * p_sat);  // K ~ p for a near-ideal gas
}

TEST(EosCli, VapourAtAGivenPressure) {
  const json j =
      eos_json({"--fluid", "vapour", "--temperature-k", "293.15", "--pressure-mpa", "0.001"});
  EXPECT_EQ(j["pressure_pa"].get<double>(), 1000.0);
  EXPECT_NEAR(j["saturation_pressure_pa"].get<double>(), 2339.0, 1e-3 * 2339.0);
  // Less dense than at p_sat, in proportion.
  EXPECT_NEAR(j["density_kg_m3"].get<double>(), 1000.0 * 18.01528 / (8314.0 * 293.15),
              0.01 * 0.0074);
  // Near the boiling point p_sat is one atmosphere.
  const json boiling = eos_json({"--fluid", "vapour", "--temperature-k", "373.124"});
  EXPECT_NEAR(boiling["saturation_pressure_pa"].get<double>(), 101325.0, 1e-3 * 101325.0);
}

TEST(EosCli, VapourOutsideTheSaturationLineIsRefused) {
  for (const char* t : {"0", "-10", "647.096", "700", "nan", "warm"}) {
    std::string out;
    EXPECT_EQ(run_porodem({"eos", "--fluid", "vapour", "--temperature-k", t}, out), 2) << t;
    EXPECT_NE(out.find("--temperature-k must be a number in (0, 647.096) K"), std::string::npos)
        << out;
  }
  std::string out;
  EXPECT_EQ(run_porodem({"eos", "--fluid", "vapour"}, out), 2);
  EXPECT_NE(out.find("--temperature-k is required"), std::string::npos) << out;
  EXPECT_EQ(run_porodem({"eos", "--fluid", "steam", "--temperature-k", "300"}, out), 2);
  EXPECT_NE(out.find("\"vapour\""), std::string::npos) << out;
  // Water and gas still need their pressure.
  EXPECT_EQ(run_porodem({"eos", "--fluid", "water", "--temperature-k", "293.15"}, out), 2);
  EXPECT_NE(out.find("--pressure-mpa is required"), std::string::npos) << out;
  ASSERT_EQ(run_porodem({"eos", "--help"}, out), 0);
  EXPECT_NE(out.find("--fluid water|gas|vapour"), std::string::npos) << out;
}

}  // namespace
}  // namespace porodem::server
