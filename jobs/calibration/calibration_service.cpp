#include "jobs/calibration/calibration_service.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>

#include "jobs/calibration/calibration.hpp"
#include "jobs/job_service.hpp"

namespace porodem {
namespace {

using nlohmann::json;

// An iteration that brings the worst target no closer than the best so far, this many
// times in a row, means the targets cannot be met together (or the seed scatter is larger
// than the tolerance): stop rather than spend the remaining iterations.
constexpr int kStallIterations = 3;

std::string percent(double v) { return significant(100.0 * v, 3) + " %"; }

std::vector<double> log_values(const CalibrationRequest& r, const json& parameters) {
  std::vector<double> u;
  for (const auto& f : r.free) u.push_back(std::log(parameters.at(f).get<double>()));
  return u;
}

std::vector<double> residuals(const CalibrationRequest& r, const json& iteration) {
  std::vector<double> out;
  for (const auto& [name, target] : r.targets)
    out.push_back(std::log(iteration.at("targets").at(name).at("mean").get<double>() / target));
  return out;
}

json start_parameters(const CalibrationRequest& r) {
  const Parameters base = parse_parameters(r.base);
  json p = json::object();
  for (const auto& f : r.free) p[f] = field_value(base, *find_field(f));
  return p;
}

json new_iteration(std::size_t index, std::optional<std::size_t> from, const json& parameters) {
  return {{"index", index},
          {"from", from ? json(*from) : json()},
          {"parameters", parameters},
          {"studies", json::object()},
          {"status", "running"},
          {"targets", json::object()},
          {"max_error", nullptr}};
}

// A job's status event that ends it: it may have been the last of an iteration.
bool ends_a_job(const JobEvent& e) {
  if (e.type != "status" || e.job_id == 0 || !e.data.is_object()) return false;
  const auto status = parse_job_status(e.data.value("status", std::string()));
  return status && is_finished(*status);
}

}  // namespace

std::string_view to_string(CalibrationPhase phase) {
  switch (phase) {
    case CalibrationPhase::submitting: return "submitting";
    case CalibrationPhase::running: return "running";
    case CalibrationPhase::measured: return "measured";
    case CalibrationPhase::finished: return "finished";
  }
  return "?";
}

CalibrationPhase calibration_phase(const CalibrationRecord& r) {
  if (r.status != JobStatus::running) return CalibrationPhase::finished;
  try {
    const json& iterations = r.state.at("iterations");
    if (!iterations.is_array() || iterations.empty()) return CalibrationPhase::running;
    const json& current = iterations.back();
    if (current.value("status", std::string()) == "measured") return CalibrationPhase::measured;
    // The kinds the targets need, as CalibrationRequest::kinds() counts them.
    std::set<JobKind> kinds;
    for (const auto& t : calibration_targets())
      if (r.request.value("targets", json::object()).contains(std::string(t.name))) kinds.insert(t.kind);
    return current.at("studies").size() < kinds.size() ? CalibrationPhase::submitting : CalibrationPhase::running;
  } catch (const json::exception&) {
    return CalibrationPhase::running;
  }
}

// What one step of one calibration works on: its request, and its state as it changes.
struct CalibrationService::Pass {
  std::int64_t id = 0;
  json stored_request;
  CalibrationRequest request;
  json state;
  CalibrationPhase phase = CalibrationPhase::running;
  json& current() { return state["iterations"].back(); }
  std::string where() { return "iteration " + std::to_string(current()["index"].get<int>()); }
};

CalibrationService::CalibrationService(JobService& jobs) : jobs_(jobs) {}

CalibrationService::~CalibrationService() { stop(); }

void CalibrationService::start() {
  if (thread_.joinable()) return;
  stopping_ = false;
  listener_ = jobs_.events().listen([wakeup = wakeup_](const JobEvent& e) {
    if (ends_a_job(e)) wakeup->wake();
  });
  thread_ = std::thread([this] { run(); });
}

void CalibrationService::stop() {
  listener_.reset();
  stopping_ = true;
  wake();
  if (thread_.joinable()) thread_.join();
}

void CalibrationService::Wakeup::wake() {
  {
    std::lock_guard lock(mutex);
    woken = true;
  }
  cv.notify_one();
}

void CalibrationService::wake() { wakeup_->wake(); }

void CalibrationService::run() {
  // The timeout covers what no job's end announces: an iteration waiting for room in the
  // queue, a study cancelled by hand, a restart.
  while (!stopping_) {
    {
      std::unique_lock lock(wakeup_->mutex);
      wakeup_->cv.wait_for(lock, std::chrono::milliseconds(500),
                           [&] { return wakeup_->woken || stopping_.load(); });
      wakeup_->woken = false;
    }
    if (stopping_) return;
    try {
      advance_all();
    } catch (const std::exception&) {
      // A store error now (disk full, locked) is retried on the next pass.
    }
  }
}

void CalibrationService::advance_all() {
  for (const auto& record : jobs_.store().running_calibrations()) {
    if (stopping_) return;
    advance(record);
  }
}

json CalibrationService::submit(const json& body) {
  const CalibrationRequest request = parse_calibration_request(body);
  std::lock_guard lock(mutex_);
  if (jobs_.store().running_calibrations().size() >= kMaxRunningCalibrations)
    throw InputError("too_many_calibrations", "",
                     std::to_string(kMaxRunningCalibrations) +
                         " calibrations are running, the most at once; retry when one has finished");
  json state = {{"iterations", json::array({new_iteration(0, std::nullopt, start_parameters(request))})},
                {"jacobian", prior_jacobian(request)},
                {"best", nullptr}};
  const std::int64_t id = jobs_.store().insert_calibration(request.to_json(), state);
  try {
    submit_missing_studies(id, request.to_json(), state["iterations"][0]);
  } catch (const InputError& e) {
    // The first iteration cannot be queued (queue full): the calibration is not started.
    if (jobs_.store().finish_calibration(id, JobStatus::failed, "jobs_failed", e.what(), state))
      change_phase(id, CalibrationPhase::submitting, CalibrationPhase::finished);
    throw;
  }
  jobs_.store().update_calibration_state(id, state);
  change_phase(id, CalibrationPhase::submitting, CalibrationPhase::running);
  publish(id);
  return view(*jobs_.store().calibration(id));
}

void CalibrationService::submit_missing_studies(std::int64_t id, const json& stored_request,
                                                json& iteration) {
  const CalibrationRequest request = parse_calibration_request(stored_request);
  json base = request.base;
  for (const auto& [k, v] : iteration["parameters"].items()) base[k] = v;
  for (JobKind kind : request.kinds()) {
    const std::string k(to_string(kind));
    if (iteration["studies"].contains(k)) continue;
    const StudyCreated created = jobs_.submit_study(kind, base, {{"seed", request.seeds}}, false);
    iteration["studies"][k] = created.study.id;
    // Stored at once: a restart must not submit this study a second time.
    jobs_.store().update_calibration_state(id, [&] {
      json s = jobs_.store().calibration(id)->state;
      s["iterations"].back() = iteration;
      return s;
    }());
  }
}

void CalibrationService::change_phase(std::int64_t id, CalibrationPhase from, CalibrationPhase to) {
  if (phase_observer_) phase_observer_(id, from, to);  // first: a test sees a refused change too
  if (!can_transition(from, to))
    throw std::logic_error("calibration " + std::to_string(id) + " cannot go from " +
                           std::string(to_string(from)) + " to " + std::string(to_string(to)));
}

void CalibrationService::enter(Pass& pass, CalibrationPhase to) {
  change_phase(pass.id, pass.phase, to);
  pass.phase = to;
}

void CalibrationService::finish(Pass& pass, JobStatus status, const std::string& reason,
                                const std::string& message, const json& state) {
  if (jobs_.store().finish_calibration(pass.id, status, reason, message, state))
    enter(pass, CalibrationPhase::finished);
  publish(pass.id);
}

void CalibrationService::advance(const CalibrationRecord& stale) {
  std::lock_guard lock(mutex_);
  const auto record = jobs_.store().calibration(stale.id);
  if (!record || record->status != JobStatus::running) return;
  Pass pass{record->id, record->request, {}, record->state, calibration_phase(*record)};
  try {
    pass.request = parse_calibration_request(record->request);
    switch (pass.phase) {
      case CalibrationPhase::submitting: return submit_iteration(pass);
      case CalibrationPhase::running: return await_jobs(pass);
      case CalibrationPhase::measured: return decide(pass);  // not stored so; kept for completeness
      case CalibrationPhase::finished: return;
    }
  } catch (const InputError& e) {
    // A stored request this version no longer accepts, or a guess it refuses: it would
    // fail the same way on every pass.
    finish(pass, JobStatus::failed, "invalid_request", e.what(), stale.state);
  } catch (const nlohmann::json::exception& e) {
    finish(pass, JobStatus::failed, "invalid_request", std::string("unreadable state: ") + e.what(), stale.state);
  }
}

// submitting: queue the iteration's missing studies; a full queue is retried on the next pass.
void CalibrationService::submit_iteration(Pass& pass) {
  try {
    submit_missing_studies(pass.id, pass.stored_request, pass.current());
  } catch (const InputError& e) {
    if (e.code() == "queue_full") return;
    finish(pass, JobStatus::failed, "jobs_failed", pass.where() + " could not be submitted: " + e.what(), pass.state);
    return;
  }
  enter(pass, CalibrationPhase::running);
  publish(pass.id);
}

// running: when every job of the iteration has ended, a failed or cancelled one stops the
// calibration; else the targets are measured and the next step decided.
void CalibrationService::await_jobs(Pass& pass) {
  std::vector<JobRecord> jobs;
  for (const auto& [kind, study] : pass.current()["studies"].items()) {
    const auto counts = jobs_.store().status_counts(study.get<std::int64_t>());
    if (counts.queued + counts.running > 0) {
      publish(pass.id);  // progress within the iteration
      return;
    }
    for (auto& j : jobs_.jobs(JobFilter{std::nullopt, study.get<std::int64_t>(), INT64_MAX, 0}))
      jobs.push_back(std::move(j));
  }
  const std::string where = pass.where();
  for (const auto& j : jobs) {
    const std::string which = "job " + std::to_string(j.id) + " (seed " + std::to_string(j.seed) + ", " + where + ")";
    if (j.status == JobStatus::failed)
      return finish(pass, JobStatus::failed, "jobs_failed", which + " failed: " + j.error, pass.state);
    if (j.status == JobStatus::cancelled)
      return finish(pass, JobStatus::cancelled, "cancelled", which + " was cancelled", pass.state);
  }
  if (!measure(pass, jobs)) return;
  enter(pass, CalibrationPhase::measured);
  decide(pass);
}

// Each target's mean, spread and values over the seeds into the iteration; false (and the
// calibration failed) when a job measured a figure that is not above 0.
bool CalibrationService::measure(Pass& pass, const std::vector<JobRecord>& jobs) {
  json& current = pass.current();
  const std::string where = pass.where();
  double max_error = 0;
  for (const auto& [name, target] : pass.request.targets) {
    const auto& spec = *std::find_if(calibration_targets().begin(), calibration_targets().end(),
                                     [&](const CalibrationTarget& t) { return t.name == name; });
    json values = json::array();
    std::vector<double> v;
    for (const auto& j : jobs) {
      if (j.kind != spec.kind) continue;
      const json x = j.summary.is_object() ? j.summary.value(name, json()) : json();
      if (!x.is_number() || !(x.get<double>() > 0)) {
        finish(pass, JobStatus::failed, "jobs_failed",
               "job " + std::to_string(j.id) + " (seed " + std::to_string(j.seed) + ", " + where + ") measured " + name +
                   " = " + x.dump() + ": a calibration needs it above 0",
               pass.state);
        return false;
      }
      v.push_back(x.get<double>());
      values.push_back({{"seed", j.seed}, {"job_id", j.id}, {"value", x.get<double>()}});
    }
    double mean = 0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    double ss = 0;
    for (double x : v) ss += (x - mean) * (x - mean);
    const double error = mean / target - 1.0;
    max_error = std::max(max_error, std::abs(error));
    current["targets"][name] = {{"mean", mean},
                                {"std", v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0},
                                {"min", *std::min_element(v.begin(), v.end())},
                                {"max", *std::max_element(v.begin(), v.end())},
                                {"n", v.size()},
                                {"error", error},
                                {"values", values}};
  }
  current["status"] = "measured";
  current["max_error"] = max_error;
  return true;
}

// measured: the best iteration so far; stop (converged, iteration limit, no progress for
// kStallIterations) or go on with the next guess.
void CalibrationService::decide(Pass& pass) {
  json& state = pass.state;
  const CalibrationRequest& request = pass.request;
  const double max_error = pass.current()["max_error"].get<double>();
  const std::size_t index = pass.current()["index"].get<std::size_t>();
  const bool improved = state["best"].is_null() ||
                        max_error < state["iterations"][state["best"].get<std::size_t>()]["max_error"].get<double>();
  if (improved) state["best"] = index;
  const std::size_t best = state["best"].get<std::size_t>();
  const std::string best_text = "best: iteration " + std::to_string(best) + ", largest error " +
                                percent(state["iterations"][best]["max_error"].get<double>());

  if (max_error <= request.tolerance)
    return finish(pass, JobStatus::succeeded, "converged",
                  "every target within " + percent(request.tolerance) + " after " + std::to_string(index + 1) +
                      " iterations (largest error " + percent(max_error) + ")",
                  state);
  if (static_cast<std::int64_t>(index + 1) >= request.max_iterations)
    return finish(pass, JobStatus::failed, "iteration_limit",
                  "not within " + percent(request.tolerance) + " after " + std::to_string(index + 1) +
                      " iterations (max_iterations); " + best_text,
                  state);
  if (index >= best + kStallIterations)
    return finish(pass, JobStatus::failed, "unreachable",
                  "the targets are out of reach together: " + std::to_string(kStallIterations) +
                      " iterations brought them no closer (" + best_text +
                      "); check that they are consistent, or that the seed scatter is below the tolerance",
                  state);
  next_iteration(pass, best_text);
}

// The next guess from the best iteration so far (calibration.hpp), stored, then submitted.
void CalibrationService::next_iteration(Pass& pass, const std::string& best_text) {
  json& state = pass.state;
  const CalibrationRequest& request = pass.request;
  const json& current = pass.current();
  const std::size_t index = current["index"].get<std::size_t>();
  const std::size_t best = state["best"].get<std::size_t>();
  const json& best_it = state["iterations"][best];
  // The Broyden update uses the step that led here: from iteration `from` to this one.
  auto point = [&](const json& iteration) {
    return CalibrationPoint{log_values(request, iteration["parameters"]), residuals(request, iteration)};
  };
  std::optional<CalibrationPoint> previous;
  if (!current["from"].is_null()) previous = point(state["iterations"][current["from"].get<std::size_t>()]);
  const auto jacobian = state["jacobian"].get<std::vector<std::vector<double>>>();
  const CalibrationStep step = next_calibration_step(request, jacobian, previous ? &*previous : nullptr,
                                                     point(current), point(best_it));
  state["jacobian"] = step.jacobian;
  if (step.unreachable)
    return finish(pass, JobStatus::failed, "unreachable", *step.unreachable + "; " + best_text, state);
  json parameters = json::object();
  for (std::size_t k = 0; k < request.free.size(); ++k) parameters[request.free[k]] = std::exp(step.u[k]);
  state["iterations"].push_back(new_iteration(index + 1, best, parameters));
  if (!jobs_.store().update_calibration_state(pass.id, state)) return;  // cancelled meanwhile
  enter(pass, CalibrationPhase::submitting);
  submit_iteration(pass);
}

CancelOutcome CalibrationService::cancel(std::int64_t id) {
  std::lock_guard lock(mutex_);
  const auto record = jobs_.store().calibration(id);
  if (!record) return CancelOutcome::not_found;
  if (record->status != JobStatus::running ||
      !jobs_.store().finish_calibration(id, JobStatus::cancelled, "cancelled", "cancelled by request", record->state))
    return CancelOutcome::already_finished;
  change_phase(id, calibration_phase(*record), CalibrationPhase::finished);
  for (const auto& [kind, study] : record->state["iterations"].back()["studies"].items())
    jobs_.cancel_study(study.get<std::int64_t>());
  publish(id);
  return CancelOutcome::cancelled;
}

json CalibrationService::view(const CalibrationRecord& r) {
  const json& state = r.state;
  const json& request = r.request;
  const json& iterations = state["iterations"];
  const bool has_best = !state["best"].is_null();
  const json& shown = has_best ? iterations[state["best"].get<std::size_t>()] : iterations.back();
  json result = request["base"];
  for (const auto& [k, v] : shown["parameters"].items()) result[k] = v;

  std::int64_t done = 0, total = 0;
  for (const auto& [kind, study] : iterations.back()["studies"].items()) {
    const auto c = jobs_.store().status_counts(study.get<std::int64_t>());
    done += c.succeeded + c.failed + c.cancelled;
    total += c.total();
  }
  // From the stored targets as they are: a view never refuses (the request may predate this version).
  std::set<JobKind> kinds;
  for (const auto& t : calibration_targets())
    if (request.value("targets", json::object()).contains(std::string(t.name))) kinds.insert(t.kind);
  const std::int64_t expected = static_cast<std::int64_t>(request.value("seeds", json::array()).size() * kinds.size());
  total = std::max(total, expected);
  json scatter = nullptr;
  if (has_best) {
    scatter = json::object();
    for (const auto& [name, t] : shown["targets"].items()) scatter[name] = t["values"];
  }
  return {{"id", r.id},
          {"status", to_string(r.status)},
          {"stop_reason", r.stop_reason.empty() ? json() : json(r.stop_reason)},
          {"message", r.message.empty() ? json() : json(r.message)},
          {"base", request["base"]},
          {"free", request["free"]},
          {"targets", request["targets"]},
          {"seeds", request["seeds"]},
          {"tolerance", request["tolerance"]},
          {"max_iterations", request["max_iterations"]},
          {"parameters", shown["parameters"]},
          {"result_parameters", result},
          {"best_iteration", state["best"]},
          {"seed_scatter", scatter},
          {"iterations", iterations},
          {"progress", {{"iteration", iterations.size()},
                        {"max_iterations", request["max_iterations"]},
                        {"jobs_done", done},
                        {"jobs_total", total},
                        {"fraction", r.status == JobStatus::running
                                         ? static_cast<double>(done) / static_cast<double>(std::max<std::int64_t>(1, total))
                                         : 1.0}}},
          {"created_at", r.created_at},
          {"finished_at", r.finished_at.empty() ? json() : json(r.finished_at)}};
}

std::optional<json> CalibrationService::get(std::int64_t id) {
  const auto r = jobs_.store().calibration(id);
  if (!r) return std::nullopt;
  return view(*r);
}

json CalibrationService::list(std::int64_t limit, std::int64_t offset) {
  json out = json::array();
  for (const auto& r : jobs_.store().calibrations(limit, offset)) {
    json v = view(r);
    v.erase("iterations");  // the list stays small; one calibration has them all
    out.push_back(v);
  }
  return {{"calibrations", out}, {"total", jobs_.store().count_calibrations()}, {"limit", limit}, {"offset", offset}};
}

void CalibrationService::publish(std::int64_t id) {
  const auto r = jobs_.store().calibration(id);
  if (!r) return;
  json v = view(*r);
  // Only a change is news: the iteration, its jobs done, the status.
  const std::string signature = v["status"].dump() + v["progress"].dump();
  if (published_[id] == signature) return;
  published_[id] = signature;
  if (r->status != JobStatus::running) published_.erase(id);
  JobEvent e;
  e.type = "calibration";
  e.calibration_id = id;
  e.data = std::move(v);
  jobs_.events().publish(std::move(e));
}

}  // namespace porodem
