// The request readers and `refuse` of route_input.hpp: ids, query values, the JSON body
// (nesting and duplicate keys checked before anything reads it) and the submission options.
#include "api/route_input.hpp"

#include <charconv>
#include <cmath>
#include <set>
#include <vector>

namespace porodem::api {

void refuse(int status, std::string code, std::string message, std::string field) {
  throw ApiError{status, std::move(code), std::move(message), std::move(field), {}};
}

bool is_get(const Request& r) { return r.method == "GET" || r.method == "HEAD"; }

void allow(const Request& r, std::initializer_list<const char*> methods) {
  std::string list;
  for (const char* m : methods) {
    if (r.method == m || (r.method == "HEAD" && std::string_view(m) == "GET")) return;
    list += (list.empty() ? "" : ", ") + std::string(m);
  }
  ApiError e{405, "method_not_allowed", r.method + " is not allowed here; use " + list, "", {}};
  e.headers["Allow"] = list;
  throw e;
}

std::optional<std::int64_t> parse_id(const std::string& s) {
  if (s.empty() || s.size() > 18) return std::nullopt;
  std::int64_t v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v <= 0) return std::nullopt;
  return v;
}

std::int64_t require_id(const std::string& s, const char* what) {
  auto id = parse_id(s);
  if (!id) refuse(404, std::string(what) + "_not_found", std::string("no ") + what + " \"" + s + "\"");
  return *id;
}

std::optional<double> query_number(const Target& t, const std::string& name) {
  auto it = t.query.find(name);
  if (it == t.query.end() || it->second.empty()) return std::nullopt;
  double v = 0;
  const auto& s = it->second;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
    refuse(400, "invalid_query", name + " must be a number, got \"" + s + "\"", name);
  return v;
}

std::int64_t query_count(const Target& t, const std::string& name, std::int64_t fallback,
                         std::int64_t max) {
  auto v = query_number(t, name);
  if (!v) return fallback;
  if (*v < 0 || *v > static_cast<double>(max) || std::floor(*v) != *v)
    refuse(400, "invalid_query",
           name + " must be a whole number in [0, " + std::to_string(max) + "]", name);
  return static_cast<std::int64_t>(*v);
}

Page query_page(const Target& t, std::size_t max_list) {
  return {query_count(t, "limit", 100, static_cast<std::int64_t>(max_list)),
          query_count(t, "offset", 0, INT64_MAX / 2)};
}

std::optional<std::int64_t> query_id(const Target& t, const std::string& name) {
  auto it = t.query.find(name);
  if (it == t.query.end()) return std::nullopt;
  auto id = parse_id(it->second);
  if (!id) refuse(400, "invalid_query", name + " must be a job or study id", name);
  return id;
}

bool wants_csv(const Request& r, const Target& t) {
  auto f = t.query.find("format");
  if (f != t.query.end()) {
    if (f->second == "csv") return true;
    if (f->second == "json") return false;
    refuse(400, "invalid_query", "format must be json or csv", "format");
  }
  return r.header("Accept").find("text/csv") != std::string::npos;
}

// Nesting deeper than this is refused before parsing (a deep document would exhaust
// the stack of anything that walks it recursively).
constexpr int kMaxJsonDepth = 64;

nlohmann::json parse_body(const Request& r) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (char c : r.body) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        refuse(400, "invalid_json", "the body nests deeper than " + std::to_string(kMaxJsonDepth));
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  // A key given twice would otherwise be silently dropped (the last one wins): refuse it.
  struct Level {
    bool object;
    std::set<std::string> keys;
    std::string key;
  };
  std::vector<Level> levels;
  std::string duplicate;
  auto note = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start || event == E::array_start) {
      levels.push_back({event == E::object_start, {}, {}});
    } else if (event == E::object_end || event == E::array_end) {
      if (!levels.empty()) levels.pop_back();
    } else if (event == E::key && !levels.empty()) {
      Level& top = levels.back();
      top.key = parsed.get<std::string>();
      if (!top.keys.insert(top.key).second && duplicate.empty())
        for (const auto& l : levels)
          if (l.object) duplicate += (duplicate.empty() ? "" : ".") + l.key;
    }
    return true;
  };
  auto j = nlohmann::json::parse(r.body, note, false);
  if (j.is_discarded()) refuse(400, "invalid_json", "the body is not valid JSON");
  if (!duplicate.empty())
    refuse(400, "duplicate_key",
           "the key \"" + duplicate + "\" is given more than once; give each field once", duplicate);
  if (!j.is_object()) refuse(400, "invalid_json", "the body must be a JSON object");
  return j;
}

JobKind take_kind(nlohmann::json& body) {
  if (!body.contains("kind")) return JobKind::tension;
  const auto v = body["kind"];
  body.erase("kind");
  if (!v.is_string()) refuse(400, "wrong_type", "kind must be a string", "kind");
  auto k = parse_job_kind(v.get<std::string>());
  if (!k) refuse(400, "out_of_range", "kind must be \"tension\" or \"permeability\"", "kind");
  return *k;
}

bool take_flag(nlohmann::json& body, const char* name) {
  if (!body.contains(name)) return false;
  const auto v = body[name];
  body.erase(name);
  if (!v.is_boolean()) refuse(400, "wrong_type", std::string(name) + " must be true or false", name);
  return v.get<bool>();
}

std::optional<double> take_seconds(nlohmann::json& body, const char* name, double lo, double hi,
                                   const char* unset) {
  if (!body.contains(name)) return std::nullopt;
  const auto v = body[name];
  body.erase(name);
  if (v.is_null()) return std::nullopt;
  if (!v.is_number() || v.is_boolean())
    refuse(400, "wrong_type", std::string(name) + " must be a number of seconds or null", name);
  const double t = v.get<double>();
  if (!(t >= lo && t <= hi))
    refuse(400, "out_of_range",
           std::string(name) + " must be in [" + std::to_string(static_cast<long>(lo)) + ", " +
               std::to_string(static_cast<long>(hi)) + "] seconds (null: " + unset + "), got " + v.dump(),
           name);
  return t;
}

SubmitOptions take_submit_options(nlohmann::json& body) {
  SubmitOptions how;
  how.recompute = take_flag(body, "recompute");
  how.reuse_any_solver = take_flag(body, "reuse_any_solver");
  how.keep_final_state = take_flag(body, "keep_final_state");
  how.time_limit_s = take_seconds(body, "time_limit_s", 1, kMaxTimeLimitS, "the server's default");
  how.checkpoint_interval_s = take_seconds(body, "checkpoint_interval_s", 0, kMaxCheckpointIntervalS,
                                           "the server's default; 0: only when interrupted");
  return how;
}

}  // namespace porodem::api
