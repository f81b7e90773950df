// A Server-Sent Events stream of job events: what GET /api/v1/events returns. The server
// asks for text whenever the subscription signals; tests call take() directly.
// Wire format per event: "id: <seq>\nevent: <status|progress>\ndata: <json>\n\n".
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "jobs/event_bus.hpp"

namespace porodem::api {

class EventStream {
 public:
  // `initial`: the current state of the followed jobs, sent before anything else.
  EventStream(std::shared_ptr<EventSubscription> subscription, std::vector<JobEvent> initial);

  // Every event waiting (the initial ones first) as SSE text; empty when none.
  std::string take();
  EventSubscription& subscription() { return *subscription_; }

  static std::string format(const JobEvent& e);
  // A comment line: keeps proxies and clients from timing the connection out.
  static constexpr const char* kKeepAlive = ": keep-alive\n\n";
  // Sent first: how long a client waits before reconnecting.
  static constexpr const char* kPreamble = "retry: 2000\n\n";

 private:
  std::shared_ptr<EventSubscription> subscription_;
  std::mutex mutex_;
  std::vector<JobEvent> initial_;
  bool preamble_sent_ = false;
};

}  // namespace porodem::api
