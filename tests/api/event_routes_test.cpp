// GET /api/v1/events through dispatch: a stream starts with the current state, then hears
// only what its filter follows.
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "api/dispatch_fixture.hpp"
#include "api/event_stream.hpp"

namespace porodem::api {
namespace {

using porodem::testing::wait_until;

TEST_F(Dispatch, EventsStreamStartsWithTheCurrentState) {
  const auto id = submit();
  wait_finished(id);
  auto r = call("GET", "/api/v1/events?job=" + std::to_string(id));
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "text/event-stream");
  ASSERT_TRUE(r.events);
  const std::string first = r.events->take();
  EXPECT_EQ(first.rfind("retry: ", 0), 0u);
  EXPECT_NE(first.find("event: status\ndata: {"), std::string::npos);
  EXPECT_NE(first.find("\"status\":\"succeeded\""), std::string::npos);
  EXPECT_TRUE(r.events->take().empty());

  auto all = call("GET", "/api/v1/events");
  all.events->take();
  const auto other = submit({{"width_mm", 8}, {"height_mm", 8}, {"seed", 3}});
  wait_finished(other);
  ASSERT_TRUE(wait_until([&] { return all.events->subscription().wait(std::chrono::milliseconds(10)); }));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::string text = all.events->take();
  EXPECT_NE(text.find("event: progress"), std::string::npos);
  EXPECT_NE(text.find("\"status\":\"succeeded\""), std::string::npos);
  EXPECT_NE(text.find("\"id\":" + std::to_string(other)), std::string::npos);
  // The job filter hears nothing of the other job.
  EXPECT_EQ(r.events->take().find("\"id\":" + std::to_string(other)), std::string::npos);
}

}  // namespace
}  // namespace porodem::api
