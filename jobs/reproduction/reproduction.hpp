// The reproduction of the paper (issue 19): the paper's cases as studies run through the
// ordinary job queue (dry and wet over the saturation series alpha_q, both strain rates,
// the halved liquid viscosity mu_q, the permeability), and the rows that put each of our
// figures beside the paper's (docs/paper_reference.json, paper_reference.hpp) with the seed
// spread and a verdict: agrees or differs, and by how much. Free functions; the service
// stores only the request and the ids of the studies (JobStore::insert_reproduction), so a
// reproduction's state is always that of its jobs. The HTML report: reproduction_report.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jobs/job_record.hpp"
#include "jobs/reproduction/paper_reference.hpp"

namespace porodem {

class JobService;

constexpr std::size_t kMaxReproductionSeeds = 5;
// The quick variant's specimen (mm): small enough that the whole quick run takes well under
// two minutes on two workers.
constexpr double kQuickSpecimenMm = 25.0;

struct ReproductionRequest {
  bool quick = false;
  std::vector<std::int64_t> seeds;  // default: {1} quick, {1, 2, 3} full
  bool recompute = false;           // run every job again instead of sharing earlier results
  nlohmann::json to_json() const;
};

// The body of POST /api/v1/reproductions: {"quick": bool, "seeds": [...], "recompute": bool},
// every key optional. Throws InputError naming the field (`quick`, `seeds`, `seeds[i]`,
// `recompute`, an unknown key) and the allowed values.
ReproductionRequest parse_reproduction_request(const nlohmann::json& body);

// One study of the plan: its name in the reproduction, kind, base and sweep as POST
// /api/v1/studies takes them.
struct ReproductionStudy {
  std::string name;  // "tension", "halved_viscosity", "permeability"
  JobKind kind = JobKind::tension;
  nlohmann::json base, sweep;
};

// The cases. Full: alpha_q 0, 0.3, 0.5, 0.7, 1.0 at 0.01 and 1.0 1/s (the default 50 x 50 mm
// specimen), mu_q halved (5.01e-4 Pa s) at alpha_q 1 at both rates, and the permeability of
// the rigid 10 x 10 mm specimen, each over the seeds. Quick: alpha_q 0, 0.5, 1.0 at 1.0 1/s on
// a 25 x 25 mm specimen, mu_q halved at 1.0 1/s, the permeability; one seed by default.
std::vector<ReproductionStudy> reproduction_plan(const ReproductionRequest& request);

// A job of a reproduction, with the name of the plan study it belongs to.
struct ReproductionJob {
  std::string study;
  JobRecord job;
};

// The rows: one per figure of the paper and case, in a fixed order, each
// {"id", "figure", "case", "quantity", "unit", "paper": {"value" | "min", "max", "text",
//  "source"}, "rule", "ours": {"mean", "std", "min", "max", "n", "values": [{"seed",
//  "job_id", "value"}]} | null, "verdict": "agrees" | "differs" | "pending" | "not_run" |
//  "no_result", "difference": number | null, "difference_text", "job_ids": [...]}.
// A row whose case the request did not plan is `not_run`; one whose jobs have not all
// finished is `pending` (with the figures so far); one without a succeeded job is
// `no_result`.
nlohmann::json reproduction_rows(const std::vector<ReproductionJob>& jobs,
                                 const nlohmann::json& reference = paper_reference());

// The verdict rule in words (the reference file's `verdict_rule.text`).
std::string reproduction_verdict_rule(const nlohmann::json& reference = paper_reference());

// Validates, submits the plan's studies through the service (each checked, and the queue
// for room for all their jobs, before any is submitted) and stores the reproduction. Throws
// InputError (400, or the service's 422, 429 queue_full, 507 codes). Only a refusal between
// two studies (the disk filling up just then) leaves the studies submitted so far behind, as
// ordinary studies without a reproduction.
ReproductionRecord submit_reproduction(JobService& service, const nlohmann::json& body);

// Every job of the reproduction's studies, in plan order.
std::vector<ReproductionJob> reproduction_jobs(JobService& service, const ReproductionRecord& record);

// What GET /api/v1/reproductions/{id} shows: id, quick, seeds, recompute, created_at,
// studies, status, counts, progress {jobs_done, jobs_total, fraction}, verdicts (count per
// verdict), solver {code_version, solver_id: this build; job_solver_ids, job_code_versions:
// of the jobs}, verdict_rule, report_url; with `detail` also rows and jobs (one line per
// job: job_id, study, kind, status, seed, saturation, strain_rate_per_s,
// liquid_viscosity_pa_s and its figures).
nlohmann::json reproduction_to_json(const ReproductionRecord& record,
                                    const std::vector<ReproductionJob>& jobs, bool detail);

// Limits of the figure data read for the report.
constexpr std::size_t kReportCurvePoints = 400;     // per curve, after thinning
constexpr std::size_t kReportCrackSegments = 6000;  // broken bonds drawn per crack pattern

// The figure data of the report, read from the stored result files of the succeeded
// tension jobs of the first seed: {"curves": [{"job_id", "label", "study", "saturation",
// "strain_rate_per_s", "seed", "strain_percent": [...], "stress_mpa": [...],
// "mean_pressure_mpa": [...]}], "cracks": [{"job_id", "label", "width_mm", "height_mm",
// "segments": [[x1, y1, x2, y2, macro], ...] (mm, at t = 0), "weak": [[x, y, r], ...],
// "broken", "drawn"}], "missing": ["job 12: why", ...]}. A file that cannot be read is
// named in `missing`, never an exception.
nlohmann::json reproduction_figures(const std::vector<ReproductionJob>& jobs);

}  // namespace porodem
