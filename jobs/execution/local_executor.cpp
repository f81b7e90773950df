#include "jobs/execution/local_executor.hpp"

#include <algorithm>
#include <cstdio>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace porodem {

LocalExecutor::LocalExecutor(std::size_t workers, JobRunner runner, SinkFactory sinks,
                             int worker_nice)
    : worker_count_(std::max<std::size_t>(1, workers)),
      worker_nice_(worker_nice),
      runner_(std::move(runner)),
      sinks_(std::move(sinks)) {}

LocalExecutor::~LocalExecutor() { stop(); }

void LocalExecutor::start(ExecutionListener& listener) {
  std::lock_guard lock(mutex_);
  if (!threads_.empty()) return;
  listener_ = &listener;
  stopping_ = false;
  for (std::size_t i = 0; i < worker_count_; ++i) threads_.emplace_back([this] { work(); });
}

void LocalExecutor::submit(JobSpec job) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(job));
  }
  wake_.notify_one();
}

bool LocalExecutor::cancel(std::int64_t id) {
  std::lock_guard lock(mutex_);
  auto q = std::find_if(queue_.begin(), queue_.end(), [&](const JobSpec& j) { return j.id == id; });
  if (q != queue_.end()) {
    queue_.erase(q);
    return true;
  }
  auto r = running_.find(id);
  if (r == running_.end()) return false;
  r->second->by_user = true;
  r->second->cancel = true;
  return true;
}

void LocalExecutor::stop() {
  std::vector<std::thread> threads;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();  // still queued in the store: the next start submits them again
    for (auto& [id, run] : running_) run->cancel = true;
    threads.swap(threads_);
  }
  wake_.notify_all();
  for (auto& t : threads) t.join();
}

std::size_t LocalExecutor::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::size_t LocalExecutor::running() const {
  std::lock_guard lock(mutex_);
  return running_.size();
}

void LocalExecutor::work() {
  // Linux keeps a nice value per thread; threads this one starts (OpenMP) inherit it.
  if (worker_nice_ != 0)
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), worker_nice_);
  for (;;) {
    JobSpec job;
    std::shared_ptr<Run> run;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      run = std::make_shared<Run>();
      running_[job.id] = run;
    }
    try {
      if (listener_->on_start(job)) run_one(job, *run);
    } catch (const std::exception& e) {
      // The listener could not record the outcome (the store cannot be written: disk full).
      // The job stays running in the store and runs again on the next start; this worker
      // goes on with the queue instead of taking the process down.
      std::fprintf(stderr, "porodem: job %lld: could not record its outcome: %s\n",
                   static_cast<long long>(job.id), e.what());
    }
    std::lock_guard lock(mutex_);
    running_.erase(job.id);
  }
}

void LocalExecutor::run_one(const JobSpec& job, Run& run) {
  RunControl control;
  control.cancel = &run.cancel;
  control.report = [&](const Progress& p) { listener_->on_progress(job.id, p); };
  auto stopped = [&] {
    bool by_user;
    {
      std::lock_guard lock(mutex_);
      by_user = run.by_user;
    }
    by_user ? listener_->on_cancelled(job.id) : listener_->on_interrupted(job.id);
  };
  try {
    nlohmann::json summary;
    {
      std::unique_ptr<ResultSink> sink = sinks_(job);
      summary = runner_(job, *sink, control);
    }  // the sink is closed (the result file complete) before the store says succeeded
    // A cancelled run ends by RunCancelled; one that returns finished, even when the cancel
    // came too late to stop it.
    listener_->on_success(job.id, summary);
  } catch (const RunCancelled&) {
    stopped();
  } catch (const std::exception& e) {
    listener_->on_failure(job.id, e.what());
  }
}

}  // namespace porodem
