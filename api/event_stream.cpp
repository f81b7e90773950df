#include "event_stream.hpp"

namespace porodem::api {

EventStream::EventStream(std::shared_ptr<EventSubscription> subscription,
                         std::vector<JobEvent> initial)
    : subscription_(std::move(subscription)), initial_(std::move(initial)) {}

std::string EventStream::format(const JobEvent& e) {
  // One line of JSON: dump() escapes newlines, so "data:" needs no splitting.
  return "id: " + std::to_string(e.seq) + "\nevent: " + e.type + "\ndata: " +
         e.data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n\n";
}

std::string EventStream::take() {
  std::string out;
  {
    std::lock_guard lock(mutex_);
    if (!preamble_sent_) {
      out += kPreamble;
      preamble_sent_ = true;
    }
    for (const auto& e : initial_) out += format(e);
    initial_.clear();
  }
  for (const auto& e : subscription_->drain()) out += format(e);
  return out;
}

}  // namespace porodem::api
