#include "jobs/event_bus.hpp"

#include <algorithm>

namespace porodem {

std::vector<JobEvent> EventSubscription::drain() {
  std::lock_guard lock(mutex_);
  std::vector<JobEvent> out(events_.begin(), events_.end());
  events_.clear();
  return out;
}

bool EventSubscription::wait(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return ready_.wait_for(lock, timeout, [&] { return !events_.empty(); });
}

void EventSubscription::set_notify(std::function<void()> notify) {
  std::lock_guard lock(mutex_);
  notify_ = std::move(notify);
}

std::uint64_t EventSubscription::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

bool EventSubscription::matches(const JobEvent& e) const {
  if (job_ && *job_ != e.job_id) return false;
  if (study_ && (!e.study_id || *study_ != *e.study_id)) return false;
  if (calibration_ && (!e.calibration_id || *calibration_ != *e.calibration_id)) return false;
  return true;
}

void EventSubscription::push(const JobEvent& e) {
  std::function<void()> notify;
  {
    std::lock_guard lock(mutex_);
    if (events_.size() >= kCapacity) {
      events_.pop_front();
      ++dropped_;
    }
    events_.push_back(e);
    notify = notify_;
  }
  ready_.notify_all();
  if (notify) notify();
}

std::shared_ptr<EventSubscription> EventBus::subscribe(std::optional<std::int64_t> job,
                                                       std::optional<std::int64_t> study,
                                                       std::optional<std::int64_t> calibration) {
  std::shared_ptr<EventSubscription> s(new EventSubscription(job, study, calibration));
  std::lock_guard lock(mutex_);
  subscribers_.push_back(s);
  return s;
}

std::shared_ptr<const EventBus::Listener> EventBus::listen(Listener listener) {
  auto l = std::make_shared<const Listener>(std::move(listener));
  std::lock_guard lock(mutex_);
  listeners_.push_back(l);
  return l;
}

void EventBus::publish(JobEvent e) {
  std::vector<std::shared_ptr<EventSubscription>> targets;
  std::vector<std::shared_ptr<const Listener>> listeners;
  {
    std::lock_guard lock(mutex_);
    e.seq = next_seq_++;
    std::erase_if(subscribers_, [](const auto& w) { return w.expired(); });
    for (const auto& w : subscribers_)
      if (auto s = w.lock(); s && s->matches(e)) targets.push_back(std::move(s));
    std::erase_if(listeners_, [](const auto& w) { return w.expired(); });
    for (const auto& w : listeners_)
      if (auto l = w.lock()) listeners.push_back(std::move(l));
  }
  for (const auto& s : targets) s->push(e);
  for (const auto& l : listeners) (*l)(e);
}

std::size_t EventBus::subscribers() {
  std::lock_guard lock(mutex_);
  std::erase_if(subscribers_, [](const auto& w) { return w.expired(); });
  return subscribers_.size();
}

}  // namespace porodem
