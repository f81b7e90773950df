// What every route reads from a request (its method, an id in the path, the query, the JSON
// body and the submission fields that are not parameters) and the refusal it throws when
// that is wrong: `refuse` anywhere below Api::dispatch, which turns it into the error JSON.
// Internal to api/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "api/http_message.hpp"
#include "jobs/job_service.hpp"

namespace porodem::api {

// A refusal, thrown anywhere below dispatch() and turned into the error JSON there.
struct ApiError {
  int status;
  std::string code, message, field;
  Headers headers;
};

[[noreturn]] void refuse(int status, std::string code, std::string message, std::string field = "");

bool is_get(const Request& r);
// Refuses (405, with Allow) a method not in `methods`; HEAD goes where GET does.
void allow(const Request& r, std::initializer_list<const char*> methods);

std::optional<std::int64_t> parse_id(const std::string& s);
// The id of a path segment; a malformed one is a resource that does not exist (404 <what>_not_found).
std::int64_t require_id(const std::string& s, const char* what);

std::optional<double> query_number(const Target& t, const std::string& name);
std::int64_t query_count(const Target& t, const std::string& name, std::int64_t fallback,
                         std::int64_t max);
std::optional<std::int64_t> query_id(const Target& t, const std::string& name);
// The page a list route answers: ?limit= (default 100, at most `max_list`) rows from ?offset=.
struct Page {
  std::int64_t limit, offset;
};
Page query_page(const Target& t, std::size_t max_list);
// A list route's answer: {name: each of `records` as to_json gives it, total, limit, offset}.
template <class Records, class ToJson>
nlohmann::json page_json(const char* name, const Records& records, ToJson&& to_json, std::int64_t total,
                         const Page& page) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& record : records) rows.push_back(to_json(record));
  return {{name, std::move(rows)}, {"total", total}, {"limit", page.limit}, {"offset", page.offset}};
}
// ?format=csv|json, else the Accept header.
bool wants_csv(const Request& r, const Target& t);

// The body as a JSON object: too deep, invalid, a key given twice or not an object is refused.
nlohmann::json parse_body(const Request& r);

JobKind take_kind(nlohmann::json& body);
bool take_flag(nlohmann::json& body, const char* name);

constexpr double kMaxTimeLimitS = 30 * 24 * 3600.0;
constexpr double kMaxCheckpointIntervalS = 24 * 3600.0;

// An optional number of seconds in [lo, hi] (null or absent: unset), taken out of the body.
std::optional<double> take_seconds(nlohmann::json& body, const char* name, double lo, double hi,
                                   const char* unset);
// The submission fields that are not parameters: recompute, reuse_any_solver, time_limit_s,
// checkpoint_interval_s, keep_final_state.
SubmitOptions take_submit_options(nlohmann::json& body);

}  // namespace porodem::api
