#include "jobs/job_service.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <tuple>

#include <sys/statvfs.h>

#include "jobs/execution/checkpoint_file.hpp"
#include "jobs/results/hdf5_result_writer.hpp"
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
  if (options_.solver_id.empty()) options_.solver_id = solver_identity();
  // Two services on one folder would both run the queue and re-run each other's jobs.
  lock_ = std::make_unique<DataFolderLock>(options_.data_dir);
  fs::create_directories(fs::path(options_.data_dir) / "results");
  store_ = std::make_unique<JobStore>((fs::path(options_.data_dir) / "porodem.db").string());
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
  s.checkpoint_interval_s = r.checkpoint_interval_s.value_or(options_.checkpoint_interval_s);
  s.keep_final_state = r.keep_final_state;
  if (r.continues_job) s.continue_from = final_state_path_of(result_path(*r.continues_job)).string();
  return s;
}

void JobService::start() {
  if (started_) return;
  started_ = true;
  store_->requeue_interrupted();
  // A process killed mid-run leaves its .part (and a checkpoint being written, its .tmp)
  // behind; no live writer owns one now. The checkpoints themselves are what resumes.
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(fs::path(options_.data_dir) / "results", ec))
    if (entry.path().extension() == ".part" || entry.path().extension() == ".tmp") fs::remove(entry.path(), ec);
  // (study or none, cost, job) in id order; a study's jobs have consecutive ids (one insert).
  std::vector<std::tuple<std::optional<std::int64_t>, double, JobSpec>> queued;
  for (const auto& r : store_->queued_jobs()) {
    try {
      JobSpec spec = spec_of(r);
      const double cost = relative_run_cost(spec.kind, spec.params);
      queued.emplace_back(r.study_id, cost, std::move(spec));
    } catch (const std::exception& e) {
      // Stored by an older version whose fields this one no longer accepts.
      store_->mark_running(r.id, "");
      store_->mark_failed(r.id, std::string("parameters no longer valid: ") + e.what(),
                          "invalid_parameters");
    }
  }
  // Each study's jobs longest first again, as submit_study queued them; the rest in id order.
  for (auto first = queued.begin(); first != queued.end();) {
    auto last = std::find_if(first, queued.end(), [&](const auto& q) { return std::get<0>(q) != std::get<0>(*first); });
    if (std::get<0>(*first))
      std::stable_sort(first, last, [](const auto& a, const auto& b) { return std::get<1>(a) > std::get<1>(b); });
    first = last;
  }
  for (auto& q : queued) executor_->submit(std::move(std::get<2>(q)));
  executor_->start(*this);
  {
    std::lock_guard lock(watch_mutex_);
    watch_stop_ = false;
  }
  watcher_ = std::thread([this] { watch(); });
}

void JobService::stop() {
  if (!started_) return;
  started_ = false;
  {
    std::lock_guard lock(watch_mutex_);
    watch_stop_ = true;
  }
  watch_wake_.notify_all();
  if (watcher_.joinable()) watcher_.join();
  executor_->stop();
}

double JobService::time_limit_of(const JobRecord& job) const {
  if (job.time_limit_s) return *job.time_limit_s;
  if (options_.time_limit_s > 0) return options_.time_limit_s;
  try {
    return default_time_limit_s(job.kind, parameters_from_json(job.params));
  } catch (const std::exception&) {
    return default_time_limit_s(job.kind, Parameters{});
  }
}

void JobService::apply_live(JobRecord& r, const Live& live, Clock::time_point now) const {
  r.progress = live.progress;
  const double still = std::chrono::duration<double>(now - live.moved).count();
  r.stalled = still >= options_.stall_after_s;
  r.stalled_for_s = r.stalled ? still : 0;
}

std::size_t JobService::stalled_count() {
  const auto now = Clock::now();
  std::lock_guard lock(live_mutex_);
  std::size_t n = 0;
  for (const auto& [id, live] : live_)
    n += std::chrono::duration<double>(now - live.moved).count() >= options_.stall_after_s;
  return n;
}

void JobService::watch() {
  std::unique_lock lock(watch_mutex_);
  while (!watch_stop_) {
    watch_wake_.wait_for(lock, std::chrono::duration<double>(options_.watch_interval_s));
    if (watch_stop_) break;
    lock.unlock();
    try {
      check_running();
      const auto now = Clock::now();
      if (options_.retention_days > 0 &&
          (last_sweep_ == Clock::time_point{} ||
           std::chrono::duration<double>(now - last_sweep_).count() >= options_.retention_sweep_interval_s)) {
        last_sweep_ = now;
        sweep_retention(std::chrono::system_clock::now());
      }
    } catch (const std::exception& e) {
      // A store that cannot be written now (disk full) must not end the watchdog.
      std::fprintf(stderr, "porodem: watchdog: %s\n", e.what());
    }
    lock.lock();
  }
}

void JobService::check_running() {
  const auto now = Clock::now();
  std::vector<std::pair<std::int64_t, std::string>> over;
  std::vector<std::int64_t> stalled;
  {
    std::lock_guard lock(live_mutex_);
    for (auto& [id, live] : live_) {
      const double ran = std::chrono::duration<double>(now - live.started).count();
      if (ran >= live.time_limit_s) {
        char msg[256];
        std::snprintf(msg, sizeof msg,
                      "time_limit: the run took longer than its wall-time limit of %g s "
                      "(stopped after %.1f s; set time_limit_s on the job, or --time-limit on "
                      "the server)",
                      live.time_limit_s, ran);
        over.emplace_back(id, msg);
      } else if (!live.stall_published &&
                 std::chrono::duration<double>(now - live.moved).count() >= options_.stall_after_s) {
        live.stall_published = true;
        stalled.push_back(id);
      }
    }
  }
  for (const auto& [id, message] : over) {
    // The store first: whatever the run does from here on cannot mark it succeeded.
    if (!store_->mark_failed(id, message, "time_limit")) continue;
    executor_->cancel(id);
    finished(id);
  }
  for (auto id : stalled) publish_status(id);
}

StorageState JobService::storage() {
  StorageState s;
  s.min_free_bytes = options_.min_free_bytes;
  struct statvfs v {};
  const auto results = fs::path(options_.data_dir) / "results";
  if (statvfs(results.c_str(), &v) == 0)
    s.free_bytes = static_cast<std::uint64_t>(v.f_bavail) * v.f_frsize;
  std::lock_guard lock(storage_mutex_);
  const auto now = Clock::now();
  if (results_counted_ == Clock::time_point{} || now - results_counted_ > std::chrono::seconds(10)) {
    std::uint64_t total = 0;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(results, ec); !ec && it != fs::end(it); it.increment(ec))
      if (std::error_code e; it->is_regular_file(e)) total += it->file_size(e);
    results_bytes_ = total;
    results_counted_ = now;
  }
  s.results_bytes = results_bytes_;
  return s;
}

namespace {
std::string megabytes(std::uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f MB", static_cast<double>(bytes) / 1e6);
  return buf;
}

// What the C library and HDF5 (which quotes errno) say when a file system is full.
bool is_storage_failure(const std::string& error) {
  for (const char* sign : {"No space left on device", "Disk quota exceeded", "File too large",
                           "errno = 28", "errno = 27", "errno = 122"})
    if (error.find(sign) != std::string::npos) return true;
  return false;
}
}  // namespace

void JobService::check_storage() {
  const StorageState s = storage();
  if (s.low())
    throw InputError("insufficient_storage", "",
                     "only " + megabytes(s.free_bytes) + " free on the data folder " +
                         options_.data_dir + " (new jobs need at least " +
                         megabytes(s.min_free_bytes) + "); free some space, e.g. purge old results");
}

void JobService::check_queue_room(std::size_t adding) {
  const auto queued = store_->count_jobs(JobFilter{JobStatus::queued, std::nullopt, 0, 0});
  if (static_cast<std::size_t>(queued) + adding > options_.max_queue)
    throw InputError("queue_full", "",
                     "the queue is full (" + std::to_string(queued) + " jobs queued, limit " +
                         std::to_string(options_.max_queue) + "); retry later");
}

NewJob JobService::new_job(JobKind kind, const Parameters& params, const SubmitOptions& how,
                           std::optional<JobRecord>& source) const {
  NewJob job;
  job.kind = kind;
  job.params = to_json(params);
  job.seed = params.seed;
  job.code_version = options_.code_version;
  job.solver_id = options_.solver_id;
  job.reuse_key = reuse_key(kind, job.params);
  job.time_limit_s = how.time_limit_s;
  job.checkpoint_interval_s = how.checkpoint_interval_s;
  job.keep_final_state = how.keep_final_state;
  source.reset();
  // A shared result has no final state of its own to continue.
  if (!how.recompute && !how.keep_final_state) {
    source = store_->find_reusable(job.reuse_key, job.params, kind,
                                   how.reuse_any_solver ? std::string() : job.solver_id);
    // A result file removed by hand cannot be shared: run the job again.
    if (source && !source->result_path.empty() && !fs::exists(source->result_path))
      source.reset();
  }
  return job;
}

JobRecord JobService::continue_job(std::int64_t id, const ContinueRequest& request) {
  std::shared_lock purging(purge_mutex_);
  const auto from = store_->job(id);
  if (!from) throw InputError("not_found", "id", "no job " + std::to_string(id));
  const std::string job_name = "job " + std::to_string(id);
  if (from->kind != JobKind::tension || from->status != JobStatus::succeeded || from->reused_from)
    throw InputError("not_continuable", "id", job_name + " is not a tension job that ran to its end itself (status " +
                                                  std::string(to_string(from->status)) + ")");
  if (!from->keep_final_state)
    throw InputError("not_continuable", "id", job_name + " did not keep its final state (submit it with keep_final_state: true)");
  if (from->purged() || !fs::exists(final_state_path_of(result_path(id))))
    throw InputError("not_continuable", "id", job_name + "'s final state is gone (purged or deleted)");
  nlohmann::json fields = from->params;
  const CheckpointRead state = read_checkpoint_file(final_state_path_of(result_path(id)), parameters_from_json(fields));
  if (!state.checkpoint)
    throw InputError("not_continuable", "id", job_name + "'s final state cannot be continued: " + state.refused);
  const double ended = state.checkpoint->strain * 100.0;
  if (request.max_strain_percent) {
    if (!(*request.max_strain_percent > ended))
      throw InputError("invalid_value", "max_strain_percent",
                       "max_strain_percent must exceed the " + std::to_string(ended) + " % that " + job_name + " ended at");
    fields["max_strain_percent"] = *request.max_strain_percent;
  }
  if (request.stop_stress_fraction) fields["stop_stress_fraction"] = *request.stop_stress_fraction;
  if (!request.max_strain_percent && !request.stop_stress_fraction)
    throw InputError("invalid_value", "max_strain_percent", "a continuation needs a new end: max_strain_percent and/or stop_stress_fraction");
  SubmitOptions how;
  how.recompute = true;  // it is computed from the final state, not shared
  how.keep_final_state = request.keep_final_state;
  how.time_limit_s = request.time_limit_s;
  how.checkpoint_interval_s = from->checkpoint_interval_s;
  std::optional<JobRecord> none;
  NewJob job = new_job(JobKind::tension, parse_parameters(fields), how, none);
  job.continues_job = id;
  check_storage();
  std::int64_t new_id;
  {
    std::lock_guard lock(submit_mutex_);
    check_queue_room(1);
    new_id = store_->insert_job(job);
  }
  auto record = store_->job(new_id).value();
  events_.publish(status_event(record));
  executor_->submit(spec_of(record));
  return record;
}

JobRecord JobService::submit(JobKind kind, const nlohmann::json& fields, bool recompute) {
  SubmitOptions how;
  how.recompute = recompute;
  return submit(kind, fields, how);
}

JobRecord JobService::submit(JobKind kind, const nlohmann::json& fields, const SubmitOptions& how) {
  std::shared_lock purging(purge_mutex_);
  std::optional<JobRecord> source;
  NewJob job = new_job(kind, parse_parameters(fields), how, source);
  if (!source) check_storage();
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
  SubmitOptions how;
  how.recompute = recompute;
  return submit_study(kind, base, sweep, how);
}

StudyCreated JobService::submit_study(JobKind kind, const nlohmann::json& base,
                                      const nlohmann::json& sweep, const SubmitOptions& how) {
  const ExpandedStudy expanded = expand_study(base, sweep, options_.max_jobs_per_study);
  std::shared_lock purging(purge_mutex_);
  std::vector<NewJob> jobs;
  std::vector<std::optional<JobRecord>> sources;
  std::size_t fresh = 0;
  for (const auto& p : expanded.jobs) {
    std::optional<JobRecord> source;
    NewJob job = new_job(kind, p, how, source);
    fresh += source ? 0 : 1;
    jobs.push_back(std::move(job));
    sources.push_back(std::move(source));
  }
  if (fresh > 0) check_storage();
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
  std::vector<std::pair<double, JobRecord>> fresh_jobs;  // (relative cost, job)
  for (std::size_t i = 0; i < out.job_ids.size(); ++i) {
    auto record = store_->job(out.job_ids[i]).value();
    events_.publish(status_event(record));
    if (sources[i]) ++out.reused;
    else fresh_jobs.emplace_back(relative_run_cost(kind, expanded.jobs[i]), std::move(record));
  }
  // Longest first: with W workers a study then ends about when its total work over W does,
  // not on its longest job started last. Ties keep the product's order.
  std::stable_sort(fresh_jobs.begin(), fresh_jobs.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [cost, record] : fresh_jobs) executor_->submit(spec_of(record));
  return out;
}

std::optional<JobRecord> JobService::job(std::int64_t id) {
  auto r = store_->job(id);
  if (r && r->status == JobStatus::running) {
    const auto now = Clock::now();
    std::lock_guard lock(live_mutex_);
    if (auto it = live_.find(id); it != live_.end()) apply_live(*r, it->second, now);
  }
  return r;
}

std::vector<JobRecord> JobService::jobs(const JobFilter& filter) {
  auto rs = store_->jobs(filter);
  const auto now = Clock::now();
  std::lock_guard lock(live_mutex_);
  for (auto& r : rs)
    if (r.status == JobStatus::running)
      if (auto it = live_.find(r.id); it != live_.end()) apply_live(r, it->second, now);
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

PurgeResult JobService::purge_job(std::int64_t id) {
  PurgeResult out;
  std::unique_lock purging(purge_mutex_);
  const auto r = store_->job(id);
  if (!r) return out;
  if (!is_finished(r->status)) {
    out.outcome = PurgeOutcome::not_finished;
    return out;
  }
  // Files first, the store after: a failed delete leaves the row as it was (nothing
  // claims a result is gone while it is still there), and a crash in between leaves a
  // row whose file is missing, which reads as result_missing and purges again cleanly.
  if (!r->result_path.empty()) {
    const std::string h5 = r->result_path;
    const std::string xdmf = xdmf_path_for(h5);
    const std::string checkpoint = checkpoint_path_of(h5).string(), final_state = final_state_path_of(h5).string();
    for (const auto& path : {h5, xdmf, h5 + ".part", xdmf + ".part", checkpoint, final_state}) {
      std::error_code ec;
      const auto size = fs::file_size(path, ec);
      if (!fs::remove(path, ec) && !ec) continue;  // was not there
      if (ec) {
        out.outcome = PurgeOutcome::failed;
        out.error = "cannot delete " + path + ": " + ec.message();
        return out;
      }
      ++out.files_deleted;
      out.bytes_freed += size == static_cast<std::uintmax_t>(-1) ? 0 : size;
    }
  }
  out.job_ids = store_->mark_purged(id);
  out.outcome = PurgeOutcome::purged;
  {
    std::lock_guard lock(storage_mutex_);
    results_counted_ = {};  // the next storage() recounts
  }
  // Followers may submit in answer to an event: never while the purge lock is held.
  purging.unlock();
  for (auto j : out.job_ids) publish_status(j);
  return out;
}

std::size_t JobService::sweep_retention(std::chrono::system_clock::time_point now) {
  if (options_.retention_days <= 0) return 0;
  const auto age = std::chrono::duration_cast<std::chrono::system_clock::duration>(
      std::chrono::duration<double>(options_.retention_days * 86400.0));
  const std::string cutoff = utc_iso(now - age);
  std::size_t purged = 0, failed = 0;
  std::set<std::int64_t> tried;
  // Batches keep each read short; a job whose files cannot be deleted is tried once per
  // sweep, and the sweep ends when a batch brings nothing new.
  constexpr std::int64_t kBatch = 200;
  for (;;) {
    const auto ids = store_->purgeable_before(cutoff, kBatch + static_cast<std::int64_t>(tried.size()));
    bool any_new = false;
    for (auto id : ids) {
      if (!tried.insert(id).second) continue;
      any_new = true;
      const PurgeResult p = purge_job(id);
      if (p.outcome == PurgeOutcome::purged) {
        purged += p.job_ids.size();
        for (auto j : p.job_ids) tried.insert(j);
      } else if (p.outcome == PurgeOutcome::failed) {
        ++failed;
        std::fprintf(stderr, "porodem: retention: job %lld: %s\n", static_cast<long long>(id),
                     p.error.c_str());
      }
    }
    if (!any_new) break;
  }
  if (purged || failed)
    std::fprintf(stderr, "porodem: retention: purged the results of %zu jobs finished before %s%s\n",
                 purged, cutoff.c_str(), failed ? " (some could not be deleted, see above)" : "");
  return purged;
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
            {"error_code", r.error_code.empty() ? nlohmann::json() : nlohmann::json(r.error_code)},
            {"stalled", r.stalled},
            {"summary", r.summary},
            {"reused_from", r.reused_from ? nlohmann::json(*r.reused_from) : nlohmann::json()},
            {"purged", r.purged()},
            {"resumed_from_step", r.resumed_from_step ? nlohmann::json(*r.resumed_from_step) : nlohmann::json()},
            {"resumes", r.resumes}};
  return e;
}

void JobService::publish_status(std::int64_t id) {
  if (auto r = job(id)) events_.publish(status_event(*r));
}

bool JobService::on_start(const JobSpec& job) {
  if (!store_->mark_running(job.id, job.result_path)) return false;
  const auto record = store_->job(job.id);
  {
    const auto now = Clock::now();
    Live live;
    live.stored = live.started = live.moved = now;
    live.study_id = record ? record->study_id : std::nullopt;
    live.time_limit_s = record ? time_limit_of(*record) : options_.time_limit_s;
    std::lock_guard lock(live_mutex_);
    live_[job.id] = live;
  }
  publish_status(job.id);
  return true;
}

void JobService::on_progress(std::int64_t id, const Progress& p) {
  const JobProgress jp{p.fraction, p.strain * 100.0, p.stress * 1e-6,
                       static_cast<std::int64_t>(p.steps), p.steps_per_s, p.eta_s};
  const auto now = std::chrono::steady_clock::now();
  bool store_it = false, resumed = false;
  std::optional<std::int64_t> study;
  {
    std::lock_guard lock(live_mutex_);
    auto it = live_.find(id);
    if (it == live_.end()) return;  // cancelled meanwhile
    if (jp.steps != it->second.progress.steps || jp.fraction != it->second.progress.fraction) {
      it->second.moved = now;
      it->second.stall_published = false;
    }
    it->second.progress = jp;
    study = it->second.study_id;
    if (p.resumed_from_step >= 0 && !it->second.resume_noted) {
      it->second.resume_noted = true;
      resumed = true;
    }
    if (std::chrono::duration<double>(now - it->second.stored).count() >=
        options_.progress_store_interval_s) {
      it->second.stored = now;
      store_it = true;
    }
  }
  if (store_it) store_->update_progress(id, jp);
  if (resumed) {
    store_->note_resumed(id, p.resumed_from_step);
    publish_status(id);
  }
  JobEvent e;
  e.type = "progress";
  e.job_id = id;
  e.study_id = study;
  e.data = {{"id", id},
            {"study_id", study ? nlohmann::json(*study) : nlohmann::json()},
            {"status", "running"},
            {"stalled", false},
            {"progress", progress_to_json(jp)}};
  events_.publish(std::move(e));
}

void JobService::finished(std::int64_t id) {
  {
    std::lock_guard lock(live_mutex_);
    live_.erase(id);
  }
  publish_status(id);  // its end may be the last of a calibration's iteration
}

void JobService::on_success(std::int64_t id, const nlohmann::json& summary) {
  std::optional<JobProgress> last;
  {
    std::lock_guard lock(live_mutex_);
    if (auto it = live_.find(id); it != live_.end()) last = it->second.progress;
  }
  if (last) store_->update_progress(id, *last);  // the final strain and stress, not the throttled ones
  if (!store_->mark_succeeded(id, summary)) {
    // A cancel landed while the run was finishing: the job is cancelled, so the result file
    // written in the meantime belongs to nobody (found by bench/soak.sh).
    std::error_code ec;
    const std::string h5 = result_path(id);
    for (const auto& path : {h5, xdmf_path_for(h5)}) fs::remove(path, ec);
  }
  finished(id);
}

namespace {
// A job that will not run again has nothing to resume.
void remove_checkpoint(const std::string& result_path) {
  std::error_code ignored;
  fs::remove(checkpoint_path_of(result_path), ignored);
}
}  // namespace

void JobService::on_failure(std::int64_t id, const std::string& error) {
  remove_checkpoint(result_path(id));
  if (is_storage_failure(error)) {
    store_->mark_failed(id, "storage: the result could not be written (" + megabytes(storage().free_bytes) +
                                " free on the data folder): " + error,
                        "storage");
  } else {
    store_->mark_failed(id, error);
  }
  finished(id);
}

void JobService::on_cancelled(std::int64_t id) {
  remove_checkpoint(result_path(id));
  store_->mark_cancelled(id);
  finished(id);
}

void JobService::on_interrupted(std::int64_t id) {
  store_->requeue(id);
  finished(id);
}

}  // namespace porodem
