// The calibration routes: /api/v1/calibrations (list, submit) and /api/v1/calibrations/{id}
// (get, cancel); the runs themselves are jobs/calibration/calibration_service.hpp's.
#include "api/api.hpp"

#include "api/route_input.hpp"
#include "jobs/calibration/calibration_service.hpp"

namespace porodem::api {

Response Api::calibrations_collection(const Request& r, const Target& t) {
  allow(r, {"GET", "POST"});
  if (is_get(r)) {
    const Page page = query_page(t, options_.max_list);
    return Response::json(200, calibrations_.list(page.limit, page.offset));
  }
  const nlohmann::json created = calibrations_.submit(parse_body(r));
  Response resp = Response::json(201, created);
  resp.headers["Location"] = "/api/v1/calibrations/" + std::to_string(created["id"].get<std::int64_t>());
  return resp;
}

Response Api::calibration_resource(const Request& r, const Target& t, const std::vector<std::string>& seg) {
  if (seg.size() != 4) refuse(404, "not_found", "no route " + t.path);
  const std::int64_t id = require_id(seg[3], "calibration");
  allow(r, {"GET", "DELETE"});
  const std::string missing = "no calibration " + std::to_string(id);
  if (is_get(r)) {
    auto c = calibrations_.get(id);
    if (!c) refuse(404, "calibration_not_found", missing);
    return Response::json(200, *c);
  }
  switch (calibrations_.cancel(id)) {
    case CancelOutcome::not_found: refuse(404, "calibration_not_found", missing);
    case CancelOutcome::already_finished:
      refuse(409, "already_finished", "calibration " + std::to_string(id) + " has already " +
                                          calibrations_.get(id)->value("status", ""));
    case CancelOutcome::cancelled: break;
  }
  return Response::json(200, *calibrations_.get(id));
}

}  // namespace porodem::api
