// The reproduction routes: /api/v1/reproductions (list, start one of the paper's plans),
// /api/v1/reproductions/{id} with its rows and verdicts, and its HTML report (built by
// jobs/reproduction/reproduction_report.hpp, cached once every job has finished).
#include "api/api.hpp"

#include "api/route_input.hpp"
#include "jobs/reproduction/reproduction.hpp"
#include "jobs/reproduction/reproduction_report.hpp"

namespace porodem::api {

Response Api::reproductions_collection(const Request& r, const Target& t) {
  allow(r, {"GET", "POST"});
  if (is_get(r)) {
    const Page page = query_page(t, options_.max_list);
    auto to_json = [&](const ReproductionRecord& rec) {
      return reproduction_to_json(rec, reproduction_jobs(service_, rec), false);
    };
    return Response::json(200, page_json("reproductions", service_.reproductions(page.limit, page.offset), to_json,
                                         service_.count_reproductions(), page));
  }
  const ReproductionRecord rec = submit_reproduction(service_, parse_body(r));
  Response out = Response::json(201, reproduction_to_json(rec, reproduction_jobs(service_, rec), true));
  out.headers["Location"] = "/api/v1/reproductions/" + std::to_string(rec.id);
  return out;
}

Response Api::reproduction_resource(const Request& r, const Target& t, const std::vector<std::string>& seg) {
  const bool known = seg.size() == 4 || (seg.size() == 5 && seg[4] == "report.html");
  if (!known) refuse(404, "not_found", "no route " + t.path);
  const std::int64_t id = require_id(seg[3], "reproduction");
  allow(r, {"GET"});
  const auto rec = service_.reproduction(id);
  if (!rec) refuse(404, "reproduction_not_found", "no reproduction " + std::to_string(id));
  const auto jobs = reproduction_jobs(service_, *rec);
  if (seg.size() == 4) return Response::json(200, reproduction_to_json(*rec, jobs, true));
  // A finished reproduction's report changes only when a job does (a purge, say): cached
  // under a key naming every job's state; one still running is built afresh each time.
  std::string key = "reproduction|" + std::to_string(id);
  bool running = false;
  for (const auto& j : jobs) {
    // Piece by piece: GCC 12 at -O3 gives a false -Wrestrict on the chained operator+.
    key += "|";
    key += std::to_string(j.job.id);
    key += ":";
    key += to_string(j.job.status);
    if (j.job.purged()) key += "p";
    running = running || j.job.status == JobStatus::queued || j.job.status == JobStatus::running;
  }
  auto render = [&] {
    return reproduction_report_html(reproduction_to_json(*rec, jobs, true), reproduction_figures(jobs));
  };
  Response out = Response::text(200, running ? render() : *cached(key, render), "text/html; charset=utf-8");
  out.headers["Content-Disposition"] = "inline; filename=\"reproduction-" + std::to_string(id) + ".html\"";
  return out;
}

}  // namespace porodem::api
