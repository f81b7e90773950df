// Api::dispatch and the router: the site rules, the bearer token and the body limit first,
// then the path to its route group (job_routes.cpp, study_routes.cpp, ...); every refusal
// thrown below becomes the error JSON here, and every answer is counted for /metrics.
#include "api/api.hpp"

#include "api/route_input.hpp"
#include "api/site_guard.hpp"

namespace porodem::api {
namespace {

Response error_response(const ApiError& e) {
  Response r = api::error_response(e.status, e.code, e.message, e.field);
  for (const auto& [k, v] : e.headers) r.headers[k] = v;
  return r;
}

int status_of(const InputError& e) {
  const auto& c = e.code();
  if (c == "too_many_particles" || c == "too_many_jobs") return 422;
  if (c == "queue_full" || c == "too_many_calibrations") return 429;
  if (c == "insufficient_storage") return 507;
  if (c == "not_found") return 404;
  if (c == "not_continuable") return 409;
  return 400;
}

// Comparison time does not depend on where the strings differ (only on their length).
bool constant_time_equal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

Api::Api(JobService& service, CalibrationService& calibrations, ApiOptions options)
    : service_(service), calibrations_(calibrations), options_(std::move(options)) {}

Response Api::dispatch(const Request& request) {
  Response r;
  try {
    r = route(request);
  } catch (const ApiError& e) {
    r = error_response(e);
  } catch (const InputError& e) {
    ApiError a{status_of(e), e.code(), e.what(), e.field(), {}};
    if (e.code() == "queue_full" || e.code() == "too_many_calibrations") a.headers["Retry-After"] = "10";
    r = error_response(a);
  } catch (const ResultFileError& e) {
    using R = ResultFileError::Reason;
    if (e.reason() == R::invalid) {
      r = internal_error(request.method + " " + request.target + ": " + e.what());
    } else {
      const int status = e.reason() == R::incomplete ? 409 : 404;
      const char* code = e.reason() == R::not_found  ? "not_found"
                         : e.reason() == R::missing  ? "result_missing"
                                                     : "result_incomplete";
      r = error_response(ApiError{status, code, e.what(), "", {}});
    }
  } catch (const std::exception& e) {
    r = internal_error(request.method + " " + request.target + ": " + e.what());
  }
  (r.status >= 500 ? responses_5xx_ : r.status >= 400 ? responses_4xx_ : responses_2xx_)++;
  return r;
}

Response Api::route(const Request& request) {
  const Target target = parse_target(request.target);
  const auto seg = split_path(target.path);

  if (auto refused = options_.site.check(request)) return std::move(*refused);
  if (is_mutating(request) && !options_.token.empty()) {
    const std::string auth = request.header("Authorization");
    const std::string prefix = "Bearer ";
    if (auth.rfind(prefix, 0) != 0 ||
        !constant_time_equal(std::string_view(auth).substr(prefix.size()), options_.token)) {
      ApiError e{401, "unauthorized", "this request needs the header Authorization: Bearer <token>",
                 "", {}};
      e.headers["WWW-Authenticate"] = "Bearer";
      throw e;
    }
  }
  if (request.body.size() > options_.max_body_bytes)
    refuse(413, "body_too_large",
           "the body is " + std::to_string(request.body.size()) + " bytes; the limit is " +
               std::to_string(options_.max_body_bytes));

  if (seg.size() == 1 && seg[0] == "healthz") {
    allow(request, {"GET"});
    return health();
  }
  if (seg.size() == 1 && seg[0] == "metrics") {
    allow(request, {"GET"});
    return metrics();
  }
  if (seg.size() < 3 || seg[0] != "api" || seg[1] != "v1")
    refuse(404, "not_found", "no route " + target.path);
  const std::string& what = seg[2];
  // /api/v1/NAME is the collection, /api/v1/NAME/... one of its resources.
  struct Collection {
    const char* name;
    Response (Api::*collection)(const Request&, const Target&);
    Response (Api::*resource)(const Request&, const Target&, const std::vector<std::string>&);
  };
  static constexpr Collection kCollections[] = {
      {"jobs", &Api::jobs_collection, &Api::job_resource},
      {"studies", &Api::studies_collection, &Api::study_resource},
      {"calibrations", &Api::calibrations_collection, &Api::calibration_resource},
      {"reproductions", &Api::reproductions_collection, &Api::reproduction_resource},
  };
  for (const auto& c : kCollections) {
    if (what != c.name) continue;
    if (seg.size() == 3) return (this->*c.collection)(request, target);
    return (this->*c.resource)(request, target, seg);
  }
  if (seg.size() == 3 && what == "events") {
    allow(request, {"GET"});
    return events(target);
  }
  if (seg.size() == 3 && what == "openapi.json") {
    allow(request, {"GET"});
    return Response::json(200, openapi_document(!options_.token.empty()));
  }
  if (seg.size() == 3 && what == "parameters") {
    allow(request, {"GET"});
    return parameters();
  }
  refuse(404, "not_found", "no route " + target.path);
}

}  // namespace porodem::api
