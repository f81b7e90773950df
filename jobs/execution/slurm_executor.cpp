#include "jobs/execution/slurm_executor.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

#include "jobs/execution/checkpoint_file.hpp"

namespace porodem {
namespace fs = std::filesystem;

namespace {
// A batch is sent once no job has been added for this long, so that the jobs of a study
// (submitted one after another in a tight loop) become one array.
constexpr auto kBatchQuiet = std::chrono::milliseconds(300);
// Polls without any record of a task before it counts as lost.
constexpr int kUnknownPolls = 10;
// sbatch tries while the controller cannot be reached, 1, 2, 4 ... 60 s apart (about 5
// minutes in all, a controller's restart or fail-over); a refusal fails the jobs at once.
constexpr int kSubmitTries = 9;
// Slurm refuses arrays above MaxArraySize (1001 by default): a restart that hands back
// thousands of queued jobs submits them as several arrays.
constexpr std::size_t kMaxArrayTasks = 1000;

void log_line(const std::string& text) { std::fprintf(stderr, "slurm executor: %s\n", text.c_str()); }

Progress to_progress(const JobProgress& p) {
  Progress out;
  out.fraction = p.fraction;
  out.strain = p.strain_percent / 100.0;
  out.stress = p.stress_mpa * 1e6;
  out.steps = p.steps;
  out.steps_per_s = p.steps_per_s;
  out.eta_s = p.eta_s;
  return out;
}
}  // namespace

SlurmExecutor::SlurmExecutor(SlurmSettings settings) : cluster_(std::move(settings)) {}

SlurmExecutor::~SlurmExecutor() { stop(); }

void SlurmExecutor::start(ExecutionListener& listener) {
  std::lock_guard lock(mutex_);
  if (thread_.joinable()) return;
  listener_ = &listener;
  stopping_ = false;
  thread_ = std::thread([this] { loop(); });
}

void SlurmExecutor::submit(JobSpec job) {
  {
    std::lock_guard lock(mutex_);
    Task t;
    t.params_json = to_json(job.params);
    t.spec = std::move(job);
    const std::int64_t id = t.spec.id;
    tasks_[id] = std::move(t);
    last_submit_ = std::chrono::steady_clock::now();
  }
  wake_.notify_all();
}

bool SlurmExecutor::cancel(std::int64_t id) {
  std::string slurm_id;
  {
    std::lock_guard lock(mutex_);
    auto it = tasks_.find(id);
    if (it == tasks_.end()) return false;
    if (it->second.stage == Stage::waiting) {
      tasks_.erase(it);
      return true;
    }
    it->second.cancel_requested = true;
    slurm_id = it->second.slurm_id;  // empty while sbatch runs: it is cancelled right after
  }
  if (!slurm_id.empty()) {
    try {
      cluster_.cancel({slurm_id});
    } catch (const SlurmError& e) {
      log_line(e.what());
    }
  }
  wake_.notify_all();
  return true;
}

void SlurmExecutor::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  // Tasks on the cluster go on; jobs not yet submitted stay queued in the store. The next
  // start hands all of them back, and submit() tells the two apart.
  tasks_.clear();
}

std::size_t SlurmExecutor::queued() const {
  std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(std::count_if(tasks_.begin(), tasks_.end(), [](const auto& t) {
    return t.second.stage != Stage::running;
  }));
}

std::size_t SlurmExecutor::running() const {
  std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(std::count_if(tasks_.begin(), tasks_.end(), [](const auto& t) {
    return t.second.stage == Stage::running;
  }));
}

std::size_t SlurmExecutor::workers() const {
  return static_cast<std::size_t>(cluster_.settings().array_throttle);
}

std::string SlurmExecutor::slurm_id(std::int64_t id) const {
  std::lock_guard lock(mutex_);
  auto it = tasks_.find(id);
  return it == tasks_.end() ? std::string() : it->second.slurm_id;
}

void SlurmExecutor::loop() {
  const auto poll = std::chrono::milliseconds(
      static_cast<long long>(cluster_.settings().poll_interval_s * 1000));
  auto next_poll = std::chrono::steady_clock::now();
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      for (;;) {
        if (stopping_) return;
        const auto now = std::chrono::steady_clock::now();
        const bool waiting = std::any_of(tasks_.begin(), tasks_.end(), [](const auto& t) {
          return t.second.stage == Stage::waiting;
        });
        const auto submit_at = std::max(last_submit_ + kBatchQuiet, retry_submit_at_);
        if (waiting && now >= submit_at) break;
        if (now >= next_poll) break;
        auto until = next_poll;
        if (waiting) until = std::min(until, submit_at);
        wake_.wait_until(lock, until);
      }
    }
    submit_waiting();
    if (std::chrono::steady_clock::now() >= next_poll) {
      poll_cluster();
      next_poll = std::chrono::steady_clock::now() + poll;
    }
  }
}

void SlurmExecutor::submit_waiting() {
  std::vector<JobSpec> specs;
  std::vector<nlohmann::json> params;
  {
    std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (now - last_submit_ < kBatchQuiet || now < retry_submit_at_) return;
    for (auto& [id, t] : tasks_) {
      if (t.stage != Stage::waiting) continue;
      set_stage(id, t, Stage::submitting);
      specs.push_back(t.spec);
      params.push_back(t.params_json);
    }
  }
  if (specs.empty()) return;

  // Submitted by an earlier run of the service: follow that task rather than submit again.
  std::vector<SlurmJob> fresh;
  std::map<std::int64_t, std::string> ids;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    std::optional<std::string> known;
    try {
      known = cluster_.recover_slurm_id(specs[i].id, params[i]);
    } catch (const std::exception& e) {
      log_line("looking for job " + std::to_string(specs[i].id) + " on the cluster: " + e.what());
    }
    if (known) {
      ids[specs[i].id] = *known;
      log_line("job " + std::to_string(specs[i].id) + " re-attached to Slurm task " + *known);
    } else {
      fresh.push_back(SlurmJob{specs[i].id, specs[i].kind, params[i], specs[i].checkpoint_interval_s});
    }
  }
  std::string error;
  bool transient = false;
  for (std::size_t from = 0; from < fresh.size(); from += kMaxArrayTasks) {
    const std::vector<SlurmJob> chunk(
        fresh.begin() + static_cast<long>(from),
        fresh.begin() + static_cast<long>(std::min(fresh.size(), from + kMaxArrayTasks)));
    try {
      const auto label = chunk.size() == 1 ? "job" + std::to_string(chunk[0].job_id)
                                           : "batch" + std::to_string(chunk[0].job_id);
      const auto new_ids = cluster_.submit(chunk, label);
      for (std::size_t i = 0; i < chunk.size(); ++i) ids[chunk[i].job_id] = new_ids[i];
    } catch (const SlurmError& e) {
      error = e.what();
      transient = e.transient();
      log_line(error);
    } catch (const std::exception& e) {
      error = e.what();
      log_line(error);
    }
  }

  std::vector<std::string> to_cancel;
  std::vector<std::pair<std::int64_t, std::string>> failed;
  {
    std::lock_guard lock(mutex_);
    for (const auto& spec : specs) {
      auto it = tasks_.find(spec.id);
      if (it == tasks_.end()) continue;
      Task& t = it->second;
      if (auto id = ids.find(spec.id); id != ids.end()) {
        set_stage(spec.id, t, Stage::submitted);
        t.slurm_id = id->second;
        t.polls_unknown = 0;
        if (t.cancel_requested) to_cancel.push_back(t.slurm_id);
      } else if (t.cancel_requested) {
        tasks_.erase(it);
      } else if (transient && ++t.submit_failures < kSubmitTries) {
        set_stage(spec.id, t, Stage::waiting);
        retry_submit_at_ = std::chrono::steady_clock::now() +
                           std::chrono::seconds(std::min(60, 1 << (t.submit_failures - 1)));
      } else {
        failed.emplace_back(spec.id, "could not submit to Slurm: " + error);
        tasks_.erase(it);
      }
    }
  }
  if (!to_cancel.empty()) {
    try {
      cluster_.cancel(to_cancel);
    } catch (const SlurmError& e) {
      log_line(e.what());
    }
  }
  for (const auto& [id, why] : failed) {
    JobSpec spec;
    for (const auto& s : specs)
      if (s.id == id) spec = s;
    spec.result_path.clear();
    if (listener_->on_start(spec)) listener_->on_failure(id, why);
  }
}

void SlurmExecutor::set_stage(std::int64_t id, Task& task, Stage to) {
  if (!can_transition(task.stage, to))
    throw std::logic_error("Slurm executor: job " + std::to_string(id) + " cannot go from stage " +
                           std::to_string(static_cast<int>(task.stage)) + " to " +
                           std::to_string(static_cast<int>(to)));
  if (stage_observer_) stage_observer_(id, task.stage, to);
  task.stage = to;
}

void SlurmExecutor::remove_checkpoint(std::int64_t id) const {
  std::error_code ignored;
  fs::remove(checkpoint_path_of(cluster_.result_path(id)), ignored);
}

bool SlurmExecutor::ensure_started(std::int64_t id) {
  JobSpec spec;
  {
    std::lock_guard lock(mutex_);
    auto it = tasks_.find(id);
    if (it == tasks_.end()) return false;
    if (it->second.stage == Stage::running) return true;
    spec = it->second.spec;
  }
  spec.result_path = spec.kind == JobKind::tension ? cluster_.result_path(id).string() : "";
  const bool wanted = listener_->on_start(spec);
  std::lock_guard lock(mutex_);
  if (auto it = tasks_.find(id); it != tasks_.end() && wanted && it->second.stage != Stage::running)
    set_stage(id, it->second, Stage::running);
  return wanted;
}

void SlurmExecutor::note_requeued(std::int64_t id, const std::string& slurm_id) {
  {
    std::lock_guard lock(mutex_);
    auto it = tasks_.find(id);
    if (it == tasks_.end() || it->second.stage != Stage::running || it->second.cancel_requested) return;
    set_stage(id, it->second, Stage::submitted);
  }
  log_line("Slurm task " + slurm_id + " of job " + std::to_string(id) +
           " is pending again (requeued): it continues from its checkpoint when it runs");
  listener_->on_interrupted(id);
}

void SlurmExecutor::report_progress(std::int64_t id, const SlurmTaskState& s) {
  std::optional<Progress> p;
  {
    std::lock_guard lock(mutex_);
    auto it = tasks_.find(id);
    if (it == tasks_.end()) return;
    if (s.progress) it->second.last_progress = to_progress(*s.progress);
    p = it->second.last_progress;
  }
  // A summary's resume comes with no progress of its own: it rides on the last one.
  if (!p && s.resumed_from_step < 0) return;
  Progress out = p.value_or(Progress{});
  out.resumed_from_step = s.resumed_from_step;
  listener_->on_progress(id, out);
}

void SlurmExecutor::poll_cluster() {
  std::map<std::int64_t, std::string> ids;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, t] : tasks_)
      if (t.stage == Stage::submitted || t.stage == Stage::running) ids[id] = t.slurm_id;
  }
  if (ids.empty()) return;
  std::map<std::int64_t, SlurmTaskState> states;
  try {
    states = cluster_.observe(ids);
  } catch (const std::exception& e) {
    log_line(std::string("cannot read the cluster's state: ") + e.what());
    return;
  }
  using Phase = SlurmTaskState::Phase;
  for (auto& [id, s] : states) {
    bool cancel_requested = false;
    {
      std::lock_guard lock(mutex_);
      auto it = tasks_.find(id);
      if (it == tasks_.end()) continue;
      cancel_requested = it->second.cancel_requested;
      it->second.polls_unknown = s.phase == Phase::unknown ? it->second.polls_unknown + 1 : 0;
      if (s.phase == Phase::unknown && it->second.polls_unknown < kUnknownPolls) continue;
    }
    auto forget = [&] {
      std::lock_guard lock(mutex_);
      tasks_.erase(id);
    };
    switch (s.phase) {
      case Phase::pending:
        note_requeued(id, ids[id]);
        break;
      case Phase::running:
        if (!ensure_started(id)) {
          // Cancelled while it waited on the cluster, before the service saw it start.
          try {
            cluster_.cancel({ids[id]});
          } catch (const SlurmError& e) {
            log_line(e.what());
          }
          forget();
        } else if (s.progress) {
          report_progress(id, s);
        }
        break;
      case Phase::succeeded:
        if (ensure_started(id)) {
          // Today's `porodem run` names the step it continued only in its summary.
          if (s.resumed_from_step >= 0) report_progress(id, s);
          listener_->on_success(id, s.summary);
        }
        forget();
        break;
      case Phase::cancelled:
      case Phase::failed:
        // It will not run again: nothing is left to resume.
        remove_checkpoint(id);
        if (cancel_requested) {
          listener_->on_cancelled(id);
        } else if (ensure_started(id)) {
          listener_->on_failure(id, s.error);
        }
        forget();
        break;
      case Phase::unknown: {
        if (cancel_requested) {
          remove_checkpoint(id);
          listener_->on_cancelled(id);
          forget();
          break;
        }
        const bool started = fs::exists(cluster_.job_dir(id) / "started");
        if (!started) {
          // Never ran and the cluster has no record (lost while the service was down):
          // submitting it again duplicates nothing.
          log_line("Slurm task " + ids[id] + " of job " + std::to_string(id) +
                   " is unknown to the cluster and never started: submitting it again");
          std::lock_guard lock(mutex_);
          if (auto it = tasks_.find(id); it != tasks_.end()) {
            set_stage(id, it->second, Stage::waiting);
            it->second.slurm_id.clear();
            it->second.polls_unknown = 0;
            fs::remove(cluster_.job_dir(id) / "slurm_id");
            last_submit_ = std::chrono::steady_clock::now() - kBatchQuiet;
          }
          break;
        }
        remove_checkpoint(id);
        if (ensure_started(id))
          listener_->on_failure(id, "Slurm task " + ids[id] +
                                        " started but the cluster has no record of how it ended");
        forget();
        break;
      }
    }
  }
}

}  // namespace porodem
