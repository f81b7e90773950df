#include "job_service.hpp"

#include <filesystem>

#include "jobs/calibration_service.hpp"
#include "jobs/study.hpp"
#include "solver/simulation.hpp"

namespace porodem {

namespace fs = std::filesystem;

nlohmann::json progress_to_json(const JobProgress& p) {
  return {{"fraction", p.fraction},     {"strain_percent", p.strain_percent},
          {"stress_mpa", p.stress_mpa}, {"steps", p.steps},
          {"steps_per_s", p.steps_per_s}, {"eta_s", p.eta_s}};
}

JobService::JobService(ServiceOptions options, std::unique_ptr<Executor> executor)
    : options_(std::move(options)), executor_(std::move(executor)) {
  if (options_.code_version.empty()) options_.code_version = code_version();
  fs::create_directories(fs::path(options_.data_dir) / "results");
  store_ = std::make_unique<JobStore>((fs::path(options_.data_dir) / "porodem.db").string());
  calibrations_ = std::make_unique<CalibrationService>(*this);
}

JobService::~JobService() { stop(); }

std::string JobService::result_path(std::int64_t id) const {
  return (fs::path(options_.data_dir) / "results" / (std::to_string(id) + ".h5")).string();
}

JobSpec JobService::spec_of(const JobRecord& r) const {
  JobSpec s;
  s.id = r.id;
  s.kind = r.kind;
  s.params = parameters_from_json(r.params);
  s.result_path = r.kind == JobKind::tension ? result_path(r.id) : std::string();
  return s;
}

void JobService::start() {
  if (started_) return;
  started_ = true;
  store_->requeue_interrupted();
  // A process killed mid-run leaves its .part behind; no live writer owns one now.
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(fs::path(options_.data_dir) / "results", ec))
    if (entry.path().extension() == ".part") fs::remove(entry.path(), ec);
  for (const auto& r : store_->queued_jobs()) {
    try {
      executor_->submit(spec_of(r));
    } catch (const std::exception& e) {
      // Stored by an older version whose fields this one no longer accepts.
      store_->mark_running(r.id, "");
      store_->mark_failed(r.id, std::string("parameters no longer valid: ") + e.what());
    }
  }
  executor_->start(*this);
  calibrations_->start();
}

void JobService::stop() {
  if (!started_) return;
  started_ = false;
  calibrations_->stop();
  executor_->stop();
}

void JobService::check_queue_room(std::size_t adding) {
  const auto queued = store_->count_jobs(JobFilter{JobStatus::queued, std::nullopt, 0, 0});
  if (static_cast<std::size_t>(queued) + adding > options_.max_queue)
    throw InputError("queue_full", "",
                     "the queue is full (" + std::to_string(queued) + " jobs queued, limit " +
                         std::to_string(options_.max_queue) + "); retry later");
}

NewJob JobService::new_job(JobKind kind, const Parameters& params, bool recompute,
                           std::optional<JobRecord>& source) const {
  NewJob job;
  job.kind = kind;
  job.params = to_json(params);
  job.seed = params.seed;
  job.code_version = options_.code_version;
  job.reuse_key = reuse_key(kind, job.params, job.code_version);
  source.reset();
  if (!recompute) {
    source = store_->find_reusable(job.reuse_key, job.params, kind, job.code_version);
    // A result file removed by hand cannot be shared: run the job again.
    if (source && !source->result_path.empty() && !fs::exists(source->result_path))
      source.reset();
  }
  return job;
}

JobRecord JobService::submit(JobKind kind, const nlohmann::json& fields, bool recompute) {
  std::optional<JobRecord> source;
  NewJob job = new_job(kind, parse_parameters(fields), recompute, source);
  std::int64_t id;
  {
    std::lock_guard lock(submit_mutex_);
    if (!source) check_queue_room(1);
    id = source ? store_->insert_reused_job(job, *source) : store_->insert_job(job);
  }
  auto record = store_->job(id).value();
  // Followers hear "queued" before a worker can report "running".
  events_.publish(status_event(record));
  if (!source) executor_->submit(spec_of(record));
  return record;
}

StudyCreated JobService::submit_study(JobKind kind, const nlohmann::json& base,
                                      const nlohmann::json& sweep, bool recompute) {
  const ExpandedStudy expanded = expand_study(base, sweep, options_.max_jobs_per_study);
  std::vector<NewJob> jobs;
  std::vector<std::optional<JobRecord>> sources;
  std::size_t fresh = 0;
  for (const auto& p : expanded.jobs) {
    std::optional<JobRecord> source;
    NewJob job = new_job(kind, p, recompute, source);
    fresh += source ? 0 : 1;
    jobs.push_back(std::move(job));
    sources.push_back(std::move(source));
  }
  StudyCreated out;
  std::int64_t study_id;
  {
    std::lock_guard lock(submit_mutex_);
    check_queue_room(fresh);
    std::vector<const JobRecord*> reuse;
    for (const auto& s : sources) reuse.push_back(s ? &*s : nullptr);
    nlohmann::json stored_base = base;
    study_id = store_->insert_study(kind, stored_base, expanded.sweep(), jobs, reuse, out.job_ids);
  }
  out.study = store_->study(study_id).value();
  for (std::size_t i = 0; i < out.job_ids.size(); ++i) {
    const auto record = store_->job(out.job_ids[i]).value();
    events_.publish(status_event(record));
    if (sources[i]) {
      ++out.reused;
    } else {
      executor_->submit(spec_of(record));
    }
  }
  return out;
}

std::optional<JobRecord> JobService::job(std::int64_t id) {
  auto r = store_->job(id);
  if (r && r->status == JobStatus::running) {
    std::lock_guard lock(live_mutex_);
    if (auto it = live_.find(id); it != live_.end()) r->progress = it->second.progress;
  }
  return r;
}

std::vector<JobRecord> JobService::jobs(const JobFilter& filter) {
  auto rs = store_->jobs(filter);
  std::lock_guard lock(live_mutex_);
  for (auto& r : rs)
    if (r.status == JobStatus::running)
      if (auto it = live_.find(r.id); it != live_.end()) r.progress = it->second.progress;
  return rs;
}

CancelOutcome JobService::cancel_job(std::int64_t id) {
  auto r = store_->job(id);
  if (!r) return CancelOutcome::not_found;
  if (is_finished(r->status)) return CancelOutcome::already_finished;
  // The store first: from here on a finishing run can no longer mark it succeeded.
  if (!store_->mark_cancelled(id)) return CancelOutcome::already_finished;
  executor_->cancel(id);
  {
    std::lock_guard lock(live_mutex_);
    live_.erase(id);
  }
  publish_status(id);
  return CancelOutcome::cancelled;
}

std::optional<std::size_t> JobService::cancel_study(std::int64_t id) {
  if (!store_->study(id)) return std::nullopt;
  std::size_t n = 0;
  for (auto status : {JobStatus::queued, JobStatus::running})
    for (const auto& j : store_->jobs(JobFilter{status, id, INT64_MAX, 0}))
      n += cancel_job(j.id) == CancelOutcome::cancelled ? 1 : 0;
  return n;
}

JobEvent JobService::status_event(const JobRecord& r) const {
  JobEvent e;
  e.type = "status";
  e.job_id = r.id;
  e.study_id = r.study_id;
  e.data = {{"id", r.id},
            {"study_id", r.study_id ? nlohmann::json(*r.study_id) : nlohmann::json()},
            {"status", to_string(r.status)},
            {"progress", progress_to_json(r.progress)},
            {"error", r.error.empty() ? nlohmann::json() : nlohmann::json(r.error)},
            {"summary", r.summary},
            {"reused_from", r.reused_from ? nlohmann::json(*r.reused_from) : nlohmann::json()}};
  return e;
}

void JobService::publish_status(std::int64_t id) {
  if (auto r = job(id)) events_.publish(status_event(*r));
}

bool JobService::on_start(const JobSpec& job) {
  if (!store_->mark_running(job.id, job.result_path)) return false;
  const auto record = store_->job(job.id);
  {
    std::lock_guard lock(live_mutex_);
    live_[job.id] = Live{JobProgress{}, std::chrono::steady_clock::now(),
                         record ? record->study_id : std::nullopt};
  }
  publish_status(job.id);
  return true;
}

void JobService::on_progress(std::int64_t id, const Progress& p) {
  const JobProgress jp{p.fraction, p.strain * 100.0, p.stress * 1e-6,
                       static_cast<std::int64_t>(p.steps), p.steps_per_s, p.eta_s};
  const auto now = std::chrono::steady_clock::now();
  bool store_it = false;
  std::optional<std::int64_t> study;
  {
    std::lock_guard lock(live_mutex_);
    auto it = live_.find(id);
    if (it == live_.end()) return;  // cancelled meanwhile
    it->second.progress = jp;
    study = it->second.study_id;
    if (std::chrono::duration<double>(now - it->second.stored).count() >=
        options_.progress_store_interval_s) {
      it->second.stored = now;
      store_it = true;
    }
  }
  if (store_it) store_->update_progress(id, jp);
  JobEvent e;
  e.type = "progress";
  e.job_id = id;
  e.study_id = study;
  e.data = {{"id", id},
            {"study_id", study ? nlohmann::json(*study) : nlohmann::json()},
            {"status", "running"},
            {"progress", progress_to_json(jp)}};
  events_.publish(std::move(e));
}

void JobService::finished(std::int64_t id) {
  {
    std::lock_guard lock(live_mutex_);
    live_.erase(id);
  }
  publish_status(id);
  calibrations_->wake();  // it may have been the last job of an iteration
}

void JobService::on_success(std::int64_t id, const nlohmann::json& summary) {
  std::optional<JobProgress> last;
  {
    std::lock_guard lock(live_mutex_);
    if (auto it = live_.find(id); it != live_.end()) last = it->second.progress;
  }
  if (last) store_->update_progress(id, *last);  // the final strain and stress, not the throttled ones
  store_->mark_succeeded(id, summary);
  finished(id);
}

void JobService::on_failure(std::int64_t id, const std::string& error) {
  store_->mark_failed(id, error);
  finished(id);
}

void JobService::on_cancelled(std::int64_t id) {
  store_->mark_cancelled(id);
  finished(id);
}

void JobService::on_interrupted(std::int64_t id) {
  store_->requeue(id);
  finished(id);
}

}  // namespace porodem
