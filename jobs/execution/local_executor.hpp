// The executor of `porodem serve`: a FIFO queue and a fixed pool of worker threads, each
// running one job at a time through the JobRunner. Cancellation sets the run's flag, which
// the solver checks at least every 1000 steps. Workers run at a lower CPU priority (nice),
// so that API requests are answered promptly while every core computes.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "jobs/execution/executor.hpp"

namespace porodem {

class LocalExecutor final : public Executor {
 public:
  // `worker_nice`: the nice value of the worker threads (and the threads they start).
  LocalExecutor(std::size_t workers, JobRunner runner, SinkFactory sinks, int worker_nice = 10);
  ~LocalExecutor() override;
  LocalExecutor(const LocalExecutor&) = delete;
  LocalExecutor& operator=(const LocalExecutor&) = delete;

  void start(ExecutionListener& listener) override;
  void submit(JobSpec job) override;
  bool cancel(std::int64_t id) override;
  void stop() override;
  std::size_t queued() const override;
  std::size_t running() const override;
  std::size_t workers() const override { return worker_count_; }

 private:
  struct Run {
    std::atomic<bool> cancel{false};
    bool by_user = false;  // guarded by mutex_
  };
  void work();
  void run_one(const JobSpec& job, Run& run);

  const std::size_t worker_count_;
  const int worker_nice_;
  JobRunner runner_;
  SinkFactory sinks_;
  ExecutionListener* listener_ = nullptr;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<JobSpec> queue_;
  std::map<std::int64_t, std::shared_ptr<Run>> running_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace porodem
