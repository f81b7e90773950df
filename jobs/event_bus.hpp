// Job events for live followers (the API's Server-Sent Events): a status change or a
// progress report of one job, or a change of a calibration. Subscribers filter by job,
// study or calibration and read from a bounded queue of their own, so a slow reader never
// holds up a worker. Listeners are clients inside the process (the calibrations follow job
// ends): a callback on the publishing thread, no queue, not counted as subscribers.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace porodem {

struct JobEvent {
  std::uint64_t seq = 0;               // increasing over the bus's life
  std::string type;                    // "status", "progress" or "calibration"
  std::int64_t job_id = 0;             // 0 for a calibration's event
  std::optional<std::int64_t> study_id;
  std::optional<std::int64_t> calibration_id;
  nlohmann::json data;                 // {id, study_id, status, progress{...}, error, ...}
};

class EventSubscription {
 public:
  static constexpr std::size_t kCapacity = 2000;

  // Events waiting, oldest first; empties the queue.
  std::vector<JobEvent> drain();
  // Blocks up to `timeout` for an event; true when one is waiting.
  bool wait(std::chrono::milliseconds timeout);
  // Called (from the publishing thread) after each event queued; keep it short.
  void set_notify(std::function<void()> notify);
  // Events dropped because the reader fell more than kCapacity behind.
  std::uint64_t dropped() const;

  bool matches(const JobEvent& e) const;

 private:
  friend class EventBus;
  EventSubscription(std::optional<std::int64_t> job, std::optional<std::int64_t> study,
                    std::optional<std::int64_t> calibration)
      : job_(job), study_(study), calibration_(calibration) {}
  void push(const JobEvent& e);

  const std::optional<std::int64_t> job_, study_, calibration_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<JobEvent> events_;
  std::function<void()> notify_;
  std::uint64_t dropped_ = 0;
};

class EventBus {
 public:
  std::shared_ptr<EventSubscription> subscribe(std::optional<std::int64_t> job,
                                               std::optional<std::int64_t> study,
                                               std::optional<std::int64_t> calibration = std::nullopt);
  using Listener = std::function<void(const JobEvent&)>;
  // Calls `listener` with every event published from now on (after the subscribers have
  // it), on the publishing thread: keep it short, publish nothing from it. It is called
  // until the returned handle is dropped; a call already under way may still finish after
  // that, so it must own what it touches.
  std::shared_ptr<const Listener> listen(Listener listener);
  // Gives the event its sequence number, queues it for every matching subscriber, then
  // tells every listener.
  void publish(JobEvent e);
  // Followers (subscriptions) alive; listeners are not counted.
  std::size_t subscribers();

 private:
  std::mutex mutex_;
  std::uint64_t next_seq_ = 1;
  std::vector<std::weak_ptr<EventSubscription>> subscribers_;
  std::vector<std::weak_ptr<const Listener>> listeners_;
};

}  // namespace porodem
