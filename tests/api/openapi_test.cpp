// The OpenAPI document as dispatch serves it: operation ids, servers, and the declared
// security of writes matching what the service checks; its Curve schema is the result
// layout's curve: every column, required, an integer array exactly where the file stores
// integers.
#include <set>

#include <gtest/gtest.h>

#include "api/dispatch_fixture.hpp"
#include "jobs/results/result_layout.hpp"

namespace porodem::api {
namespace {

using nlohmann::json;

TEST_F(Dispatch, OpenApiDeclaresOperationIdsSecurityAndServers) {
  const json doc = call("GET", "/api/v1/openapi.json").json_body();
  ASSERT_TRUE(doc["servers"].is_array());
  EXPECT_FALSE(doc["servers"].empty());
  EXPECT_TRUE(doc["paths"].contains("/api/v1/calibrations/{id}"));
  for (const char* path : {"/api/v1/reproductions", "/api/v1/reproductions/{id}", "/api/v1/reproductions/{id}/report.html"})
    EXPECT_TRUE(doc["paths"].contains(path)) << path;
  std::set<std::string> ids;
  for (const auto& [path, item] : doc["paths"].items())
    for (const auto& [method, op] : item.items()) {
      ASSERT_TRUE(op.contains("operationId")) << method << " " << path;
      EXPECT_TRUE(ids.insert(op["operationId"].get<std::string>()).second) << op["operationId"];
      ASSERT_TRUE(op.contains("security")) << method << " " << path;
      // Nothing on reads; this service has no token, so the writes declare it optional.
      if (method == "get") EXPECT_TRUE(op["security"].empty()) << path;
      else
        EXPECT_EQ(op["security"], json::array({json::object(), {{"bearer", json::array()}}}))
            << method << " " << path;
    }
}

TEST_F(Dispatch, OpenApiSecurityOfWritesIsWhatTheServiceChecks) {
  const json required = json::array({{{"bearer", json::array()}}});
  const json optional = json::array({json::object(), {{"bearer", json::array()}}});
  for (const std::string token : {"", "s3cret"}) {
    SCOPED_TRACE(token.empty() ? "without a token" : "with a token");
    ApiOptions options;
    options.token = token;
    open(options);
    const json doc = call("GET", "/api/v1/openapi.json").json_body();
    const json& submit = doc.at("paths").at("/api/v1/jobs").at("post");
    EXPECT_EQ(submit["security"], token.empty() ? optional : required);
    EXPECT_EQ(submit["responses"].contains("401"), !token.empty());
    for (const auto& [path, item] : doc["paths"].items())
      for (const auto& [method, op] : item.items())
        if (method != "get") {
          EXPECT_EQ(op["security"], submit["security"]) << method << " " << path;
        }
    // A write without a token is accepted exactly when the document says it may be.
    bool token_optional = false;
    for (const auto& alternative : submit["security"]) token_optional |= alternative.empty();
    const auto r = post("/api/v1/jobs", kTiny);
    EXPECT_EQ(r.status == 201, token_optional) << r.body;
    EXPECT_EQ(r.status == 401, !token_optional) << r.body;
  }
}

TEST(OpenApiCurve, DataIsTheLayoutsCurveColumns) {
  const nlohmann::json curve = openapi_document(false)["components"]["schemas"]["Curve"];
  const nlohmann::json& data = curve["properties"]["data"];
  const auto& columns = result_layout::curve_columns();
  ASSERT_EQ(data["properties"].size(), columns.size());
  ASSERT_EQ(data["required"].size(), columns.size());
  for (size_t i = 0; i < columns.size(); ++i) {
    const auto& c = columns[i];
    EXPECT_EQ(data["required"][i], c.name);
    ASSERT_TRUE(data["properties"].contains(c.name)) << c.name;
    EXPECT_EQ(data["properties"][c.name]["items"]["type"],
              c.type == result_layout::Type::int64 ? "integer" : "number")
        << c.name;
  }
}

}  // namespace
}  // namespace porodem::api
