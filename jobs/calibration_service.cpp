#include "calibration_service.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "jobs/calibration.hpp"
#include "jobs/job_service.hpp"

namespace porodem {
namespace {

using nlohmann::json;

// An iteration that brings the worst target no closer than the best so far, this many
// times in a row, means the targets cannot be met together (or the seed scatter is larger
// than the tolerance): stop rather than spend the remaining iterations.
constexpr int kStallIterations = 3;

std::string percent(double v) {
  std::ostringstream s;
  s.precision(3);
  s << 100.0 * v << " %";
  return s.str();
}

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

}  // namespace

CalibrationService::CalibrationService(JobService& jobs) : jobs_(jobs) {}

CalibrationService::~CalibrationService() { stop(); }

void CalibrationService::start() {
  if (thread_.joinable()) return;
  stopping_ = false;
  thread_ = std::thread([this] { run(); });
}

void CalibrationService::stop() {
  stopping_ = true;
  wake();
  if (thread_.joinable()) thread_.join();
}

void CalibrationService::wake() {
  {
    std::lock_guard lock(wake_mutex_);
    woken_ = true;
  }
  wake_cv_.notify_one();
}

void CalibrationService::run() {
  // The timeout covers what no job's end announces: an iteration waiting for room in the
  // queue, a study cancelled by hand, a restart.
  while (!stopping_) {
    {
      std::unique_lock lock(wake_mutex_);
      wake_cv_.wait_for(lock, std::chrono::milliseconds(500), [&] { return woken_ || stopping_.load(); });
      woken_ = false;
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
    try {
      advance(record);
    } catch (const InputError& e) {
      // A stored request this version no longer accepts, or a guess it refuses: it would
      // fail the same way on every pass.
      std::lock_guard lock(mutex_);
      finish(record.id, JobStatus::failed, "invalid_request", e.what(), record.state);
    } catch (const nlohmann::json::exception& e) {
      std::lock_guard lock(mutex_);
      finish(record.id, JobStatus::failed, "invalid_request", std::string("unreadable state: ") + e.what(), record.state);
    }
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
    jobs_.store().finish_calibration(id, JobStatus::failed, "jobs_failed", e.what(), state);
    throw;
  }
  jobs_.store().update_calibration_state(id, state);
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

void CalibrationService::finish(std::int64_t id, JobStatus status, const std::string& reason,
                                const std::string& message, const json& state) {
  jobs_.store().finish_calibration(id, status, reason, message, state);
  publish(id);
}

void CalibrationService::advance(const CalibrationRecord& stale) {
  std::lock_guard lock(mutex_);
  const auto record = jobs_.store().calibration(stale.id);
  if (!record || record->status != JobStatus::running) return;
  const std::int64_t id = record->id;
  const CalibrationRequest request = parse_calibration_request(record->request);
  json state = record->state;
  json& current = state["iterations"].back();

  if (current["studies"].size() < request.kinds().size()) {
    try {
      submit_missing_studies(id, record->request, current);
    } catch (const InputError& e) {
      if (e.code() == "queue_full") return;  // retried on the next pass
      finish(id, JobStatus::failed, "jobs_failed",
             "iteration " + std::to_string(current["index"].get<int>()) + " could not be submitted: " + e.what(),
             state);
      return;
    }
    publish(id);
    return;
  }

  // Finished? Measure each target over the seeds.
  std::vector<JobRecord> jobs;
  for (const auto& [kind, study] : current["studies"].items()) {
    const auto counts = jobs_.store().status_counts(study.get<std::int64_t>());
    if (counts.queued + counts.running > 0) {
      publish(id);  // progress within the iteration
      return;
    }
    for (auto& j : jobs_.jobs(JobFilter{std::nullopt, study.get<std::int64_t>(), INT64_MAX, 0}))
      jobs.push_back(std::move(j));
  }
  const std::string where = "iteration " + std::to_string(current["index"].get<int>());
  for (const auto& j : jobs) {
    const std::string which = "job " + std::to_string(j.id) + " (seed " + std::to_string(j.seed) + ", " + where + ")";
    if (j.status == JobStatus::failed) {
      finish(id, JobStatus::failed, "jobs_failed", which + " failed: " + j.error, state);
      return;
    }
    if (j.status == JobStatus::cancelled) {
      finish(id, JobStatus::cancelled, "cancelled", which + " was cancelled", state);
      return;
    }
  }
  double max_error = 0;
  for (const auto& [name, target] : request.targets) {
    const auto& spec = *std::find_if(calibration_targets().begin(), calibration_targets().end(),
                                     [&](const CalibrationTarget& t) { return t.name == name; });
    json values = json::array();
    std::vector<double> v;
    for (const auto& j : jobs) {
      if (j.kind != spec.kind) continue;
      const json x = j.summary.is_object() ? j.summary.value(name, json()) : json();
      if (!x.is_number() || !(x.get<double>() > 0)) {
        finish(id, JobStatus::failed, "jobs_failed",
               "job " + std::to_string(j.id) + " (seed " + std::to_string(j.seed) + ", " + where + ") measured " + name +
                   " = " + x.dump() + ": a calibration needs it above 0",
               state);
        return;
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
  const std::size_t index = current["index"].get<std::size_t>();
  const bool improved = state["best"].is_null() ||
                        max_error < state["iterations"][state["best"].get<std::size_t>()]["max_error"].get<double>();
  if (improved) state["best"] = index;
  const std::size_t best = state["best"].get<std::size_t>();
  const json& best_it = state["iterations"][best];
  const std::string best_text = "best: iteration " + std::to_string(best) + ", largest error " +
                                percent(best_it["max_error"].get<double>());

  if (max_error <= request.tolerance) {
    finish(id, JobStatus::succeeded, "converged",
           "every target within " + percent(request.tolerance) + " after " + std::to_string(index + 1) +
               " iterations (largest error " + percent(max_error) + ")",
           state);
    return;
  }
  if (static_cast<std::int64_t>(index + 1) >= request.max_iterations) {
    finish(id, JobStatus::failed, "iteration_limit",
           "not within " + percent(request.tolerance) + " after " + std::to_string(index + 1) +
               " iterations (max_iterations); " + best_text,
           state);
    return;
  }
  if (index >= best + kStallIterations) {
    finish(id, JobStatus::failed, "unreachable",
           "the targets are out of reach together: " + std::to_string(kStallIterations) +
               " iterations brought them no closer (" + best_text +
               "); check that they are consistent, or that the seed scatter is below the tolerance",
           state);
    return;
  }

  // The Broyden update uses the step that led here: from iteration `from` to this one.
  std::vector<double> u_prev, r_prev;
  const bool has_prev = !current["from"].is_null();
  if (has_prev) {
    const json& from = state["iterations"][current["from"].get<std::size_t>()];
    u_prev = log_values(request, from["parameters"]);
    r_prev = residuals(request, from);
  }
  const auto jacobian = state["jacobian"].get<std::vector<std::vector<double>>>();
  const CalibrationStep step = next_calibration_step(
      request, jacobian, has_prev ? &u_prev : nullptr, has_prev ? &r_prev : nullptr,
      log_values(request, current["parameters"]), residuals(request, current),
      log_values(request, best_it["parameters"]), residuals(request, best_it));
  state["jacobian"] = step.jacobian;
  if (step.unreachable) {
    finish(id, JobStatus::failed, "unreachable", *step.unreachable + "; " + best_text, state);
    return;
  }
  json parameters = json::object();
  for (std::size_t k = 0; k < request.free.size(); ++k) parameters[request.free[k]] = std::exp(step.u[k]);
  state["iterations"].push_back(new_iteration(index + 1, best, parameters));
  if (!jobs_.store().update_calibration_state(id, state)) return;  // cancelled meanwhile
  try {
    submit_missing_studies(id, record->request, state["iterations"].back());
  } catch (const InputError& e) {
    if (e.code() == "queue_full") return;
    finish(id, JobStatus::failed, "jobs_failed",
           "iteration " + std::to_string(index + 1) + " could not be submitted: " + e.what(), state);
    return;
  }
  publish(id);
}

CancelOutcome CalibrationService::cancel(std::int64_t id) {
  std::lock_guard lock(mutex_);
  const auto record = jobs_.store().calibration(id);
  if (!record) return CancelOutcome::not_found;
  if (record->status != JobStatus::running ||
      !jobs_.store().finish_calibration(id, JobStatus::cancelled, "cancelled", "cancelled by request", record->state))
    return CancelOutcome::already_finished;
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
