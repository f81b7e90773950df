// `porodem openapi` as a client generator runs it: the document of a service with a token by
// default, --no-token for one without, anything else refused with exit status 2.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "server/serve_process.hpp"

namespace porodem::server {
namespace {

using nlohmann::json;
using porodem::testing::run_porodem;

json submit_security(const std::vector<std::string>& args) {
  std::string out;
  EXPECT_EQ(run_porodem(args, out), 0) << out;
  return json::parse(out, nullptr, false)["paths"]["/api/v1/jobs"]["post"]["security"];
}

TEST(OpenApiCli, TokenRequiredByDefaultOptionalWithNoToken) {
  EXPECT_EQ(submit_security({"openapi"}), json::array({{{"bearer", json::array()}}}));
  EXPECT_EQ(submit_security({"openapi", "--no-token"}),
            json::array({json::object(), {{"bearer", json::array()}}}));
  std::string out;
  EXPECT_EQ(run_porodem({"openapi", "--token"}, out), 2);
  EXPECT_NE(out.find("unknown argument \"--token\""), std::string::npos) << out;
}

}  // namespace
}  // namespace porodem::server
