// The calibrations table of the job store (schema migration 4): one row per calibration,
// its request and its iteration state as JSON text.
#include "jobs/store/job_store.hpp"

namespace porodem {
namespace {

constexpr const char* kCalibrationColumns =
    "id, status, request, state, stop_reason, message, created_at, finished_at";

CalibrationRecord read_calibration(Statement& s) {
  CalibrationRecord r;
  r.id = s.integer(0);
  r.status = parse_job_status(s.text(1)).value_or(JobStatus::failed);
  r.request = nlohmann::json::parse(s.text(2), nullptr, false);
  r.state = nlohmann::json::parse(s.text(3), nullptr, false);
  r.stop_reason = s.text(4);
  r.message = s.text(5);
  r.created_at = s.text(6);
  r.finished_at = s.text(7);
  return r;
}

}  // namespace

std::int64_t JobStore::insert_calibration(const nlohmann::json& request, const nlohmann::json& state) {
  std::lock_guard lock(write_mutex_);
  writer_.prepare("INSERT INTO calibrations (status, request, state, created_at) "
                  "VALUES ('running', ?1, ?2, ?3)")
      .bind(1, request.dump())
      .bind(2, state.dump())
      .bind(3, utc_now_iso())
      .run();
  return writer_.last_insert_id();
}

std::optional<CalibrationRecord> JobStore::calibration(std::int64_t id) {
  return find_row("calibrations", kCalibrationColumns, id, read_calibration);
}

std::vector<CalibrationRecord> JobStore::calibrations(std::int64_t limit, std::int64_t offset) {
  return page_rows("calibrations", kCalibrationColumns, "id", limit, offset, read_calibration);
}

std::int64_t JobStore::count_calibrations() { return count_rows("calibrations"); }

std::vector<CalibrationRecord> JobStore::running_calibrations() {
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare(std::string("SELECT ") + kCalibrationColumns +
                           " FROM calibrations WHERE status = 'running' ORDER BY id");
  return read_rows(s, read_calibration);
}

bool JobStore::update_calibration_state(std::int64_t id, const nlohmann::json& state) {
  std::lock_guard lock(write_mutex_);
  writer_.prepare("UPDATE calibrations SET state = ?2 WHERE id = ?1 AND status = 'running'")
      .bind(1, id)
      .bind(2, state.dump())
      .run();
  return writer_.changes() == 1;
}

bool JobStore::finish_calibration(std::int64_t id, JobStatus status, const std::string& stop_reason,
                                  const std::string& message, const nlohmann::json& state) {
  std::lock_guard lock(write_mutex_);
  writer_.prepare("UPDATE calibrations SET status = ?2, stop_reason = ?3, message = ?4, state = ?5, "
                  "finished_at = ?6 WHERE id = ?1 AND " + status_condition(kCalibrationTransitions, status))
      .bind(1, id)
      .bind(2, to_string(status))
      .bind(3, stop_reason)
      .bind(4, message)
      .bind(5, state.dump())
      .bind(6, utc_now_iso())
      .run();
  return writer_.changes() == 1;
}

}  // namespace porodem
