// The JSON of a refusal (api/http_message.hpp), built without a service or a route.
#include <gtest/gtest.h>

#include "api/http_message.hpp"

namespace porodem::api {
namespace {

// Every refusal, whichever layer makes it, has this one shape (docs/API.md).
TEST(ErrorBody, CodeMessageAndFieldNullWhenNoneIsNamed) {
  EXPECT_EQ(error_body("queue_full", "full").dump(),
            R"({"error":{"code":"queue_full","field":null,"message":"full"}})");
  EXPECT_EQ(error_body("invalid_value", "bad", "seed").dump(),
            R"({"error":{"code":"invalid_value","field":"seed","message":"bad"}})");
  const Response r = error_response(413, "body_too_large", "too large");
  EXPECT_EQ(r.status, 413);
  EXPECT_EQ(r.json_body(), error_body("body_too_large", "too large"));
}

}  // namespace
}  // namespace porodem::api
