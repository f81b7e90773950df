// The OpenAPI document's Curve schema is the result layout's curve: every column, required,
// an integer array exactly where the file stores integers.
#include "api/api.hpp"

#include <gtest/gtest.h>

#include "jobs/result_layout.hpp"

namespace porodem::api {
namespace {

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
