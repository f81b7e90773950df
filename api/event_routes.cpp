// GET /api/v1/events: a job, a study or a calibration followed as Server-Sent Events
// (api/event_stream.hpp), starting with its current state.
#include "api/api.hpp"

#include "api/event_stream.hpp"
#include "api/route_input.hpp"
#include "jobs/calibration/calibration_service.hpp"

namespace porodem::api {

Response Api::events(const Target& t) {
  const auto job = query_id(t, "job");
  const auto study = query_id(t, "study");
  const auto calibration = query_id(t, "calibration");
  if (job && !service_.job(*job)) refuse(404, "job_not_found", "no job " + std::to_string(*job));
  if (study && !service_.study(*study))
    refuse(404, "study_not_found", "no study " + std::to_string(*study));
  if (calibration && !service_.calibration_exists(*calibration))
    refuse(404, "calibration_not_found", "no calibration " + std::to_string(*calibration));
  // Subscribe before reading the state, so that nothing falls between the two.
  auto subscription = service_.events().subscribe(job, study, calibration);
  std::vector<JobEvent> initial;
  if (calibration) {
    JobEvent e;
    e.type = "calibration";
    e.calibration_id = calibration;
    e.data = *calibrations_.get(*calibration);
    initial.push_back(std::move(e));
  } else if (job) {
    initial.push_back(service_.status_event(*service_.job(*job)));
  } else {
    JobFilter f{study ? std::nullopt : std::optional(JobStatus::running), study, INT64_MAX, 0};
    for (const auto& j : service_.jobs(f)) initial.push_back(service_.status_event(j));
  }
  Response r;
  r.content_type = "text/event-stream";
  r.headers["Cache-Control"] = "no-cache";
  r.events = std::make_shared<EventStream>(std::move(subscription), std::move(initial));
  return r;
}

}  // namespace porodem::api
