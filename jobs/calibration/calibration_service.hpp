// Calibrations as a kind of work beside jobs and studies: each iteration is a study over
// the seeds (one per job kind the targets need) run by the JobService, so it runs on the
// local workers or on Slurm and reuses cached results. A thread of its own follows the job
// events and, when an iteration's studies have finished, measures them and submits the next
// guess (calibration.hpp), or stops: converged, iteration limit, a target out of reach, a
// failed job. Everything is in the store before it happens, so a restart carries on where
// the killed process was.
//
// A client of the JobService, never owned by it: built beside it (serve, the tests), started
// after it and stopped before it. Its thread is woken by the end of a job (a listener on
// the service's event bus) and otherwise ticks every 500 ms.
//
// The state JSON of a calibration:
//   {"iterations": [{"index", "from", "parameters": {free: value}, "studies": {kind: id},
//                    "status": "running" | "measured", "targets": {name: {mean, std, min,
//                    max, n, error, values: [{seed, job_id, value}]}}, "max_error"}],
//    "jacobian": [[d log target / d log free]], "best": index | null}
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include <nlohmann/json.hpp>

#include "jobs/job_service.hpp"

namespace porodem {

// At most this many calibrations run at once; more are refused (429 too_many_calibrations).
inline constexpr std::size_t kMaxRunningCalibrations = 4;

// Where a calibration's last iteration stands (jobs/README.md, "State machines"); the
// iteration's "status" in the JSON is "running" in the first two, "measured" after.
// A running calibration is stored submitting or running (measured lasts one pass); every
// change the service makes is one of kCalibrationPhaseTransitions.
enum class CalibrationPhase {
  submitting,  // some of the iteration's studies are not queued yet (a full queue: retried)
  running,     // every study queued; waiting for their jobs
  measured,    // the jobs succeeded and each target is measured over the seeds
  finished,    // the calibration has a final status (JobStatus, kCalibrationTransitions)
};
struct CalibrationPhaseTransition {
  CalibrationPhase from, to;
};
inline constexpr std::array<CalibrationPhaseTransition, 6> kCalibrationPhaseTransitions{{
    {CalibrationPhase::submitting, CalibrationPhase::running},   // every study queued
    {CalibrationPhase::submitting, CalibrationPhase::finished},  // not submittable, cancel, invalid
    {CalibrationPhase::running, CalibrationPhase::measured},     // every job succeeded
    {CalibrationPhase::running, CalibrationPhase::finished},     // a job failed, cancel, invalid
    {CalibrationPhase::measured, CalibrationPhase::submitting},  // the next guess: a new iteration
    {CalibrationPhase::measured, CalibrationPhase::finished},    // converged, limit, unreachable
}};
constexpr bool can_transition(CalibrationPhase from, CalibrationPhase to) {
  for (const auto& t : kCalibrationPhaseTransitions)
    if (t.from == from && t.to == to) return true;
  return false;
}
std::string_view to_string(CalibrationPhase phase);
// The phase of a stored calibration, from its JSON alone: finished unless running, else
// submitting while its last iteration lacks the study of a kind its targets need. Never
// throws (the request may predate this version): an unreadable state counts as running.
CalibrationPhase calibration_phase(const CalibrationRecord& record);

class CalibrationService {
 public:
  explicit CalibrationService(JobService& jobs);
  ~CalibrationService();
  CalibrationService(const CalibrationService&) = delete;
  CalibrationService& operator=(const CalibrationService&) = delete;

  // After JobService::start: follows the job events, starts the thread, which carries on
  // with the calibrations where they were.
  void start();
  // Before JobService::stop: stops following the events and joins the thread.
  void stop();

  // Validates (InputError), stores, submits the first iteration; returns the calibration's JSON.
  nlohmann::json submit(const nlohmann::json& body);
  // The JSON the API shows (status, parameters, iterations, progress, ...).
  std::optional<nlohmann::json> get(std::int64_t id);
  nlohmann::json list(std::int64_t limit, std::int64_t offset);
  // Stops a running calibration and cancels its current studies.
  CancelOutcome cancel(std::int64_t id);

  // One pass over the running calibrations (the thread calls it; tests may too).
  void advance_all();
  // A job has finished: look at the calibrations now rather than at the next tick (what
  // the event listener calls).
  void wake();

  // Tests: called (under the service's lock) with every change of phase it makes.
  using PhaseObserver = std::function<void(std::int64_t id, CalibrationPhase from, CalibrationPhase to)>;
  void observe_phases(PhaseObserver observer) { phase_observer_ = std::move(observer); }

 private:
  struct Pass;  // one calibration being advanced (calibration_service.cpp)
  // Shared with the event listener, which may still run for a moment after stop().
  struct Wakeup {
    std::mutex mutex;
    std::condition_variable cv;
    bool woken = false;
    void wake();
  };
  void run();
  // One step of a running calibration: the step of its phase.
  void advance(const CalibrationRecord& record);
  void submit_iteration(Pass& pass);                 // submitting
  void await_jobs(Pass& pass);                       // running
  bool measure(Pass& pass, const std::vector<JobRecord>& jobs);  // running -> measured
  void decide(Pass& pass);                           // measured: stop, or the next guess
  void next_iteration(Pass& pass, const std::string& best_text);
  void submit_missing_studies(std::int64_t id, const nlohmann::json& request, nlohmann::json& iteration);
  // The one place a phase changes: throws std::logic_error on a change the table lacks.
  void change_phase(std::int64_t id, CalibrationPhase from, CalibrationPhase to);
  void enter(Pass& pass, CalibrationPhase to);
  void finish(Pass& pass, JobStatus status, const std::string& reason, const std::string& message,
              const nlohmann::json& state);
  nlohmann::json view(const CalibrationRecord& record);
  void publish(std::int64_t id);

  JobService& jobs_;
  std::mutex mutex_;  // one calibration changes at a time (the thread, submit and cancel)
  std::map<std::int64_t, std::string> published_;  // last progress published, per calibration
  std::atomic<bool> stopping_{false};
  std::shared_ptr<Wakeup> wakeup_ = std::make_shared<Wakeup>();
  std::shared_ptr<const EventBus::Listener> listener_;  // while started
  PhaseObserver phase_observer_;
  std::thread thread_;
};

}  // namespace porodem
