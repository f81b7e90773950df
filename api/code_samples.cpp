#include "api/code_samples.hpp"

#include <map>
#include <stdexcept>
#include <string>

namespace porodem::api {
namespace {

using nlohmann::json;

struct Sample {
  std::string target;  // path and query, ids filled in (job 1, study 1, ...)
  json body;           // POST body; null: none
  std::string python;  // after `client = porodem.Client(...)`
};

// Keyed by operationId. Job 1 is a succeeded tension job, study 1 a study, calibration 1
// and reproduction 1 what their names say.
const std::map<std::string, Sample>& samples() {
  static const std::map<std::string, Sample> table = {
      {"listJobs", {"/api/v1/jobs?status=succeeded&limit=10", nullptr,
                    "for job in client.jobs(status=\"succeeded\", limit=None):  # every page\n"
                    "    print(job.id, job.summary[\"tensile_strength_mpa\"])"}},
      {"submitJob", {"/api/v1/jobs", json{{"saturation", 1.0}, {"strain_rate_per_s", 1.0}, {"width_mm", 10}, {"height_mm", 10}},
                     "job = client.submit(saturation=1.0, strain_rate_per_s=1.0, width_mm=10, height_mm=10)\n"
                     "print(job.wait(progress=False).summary[\"tensile_strength_mpa\"])"}},
      {"getJob", {"/api/v1/jobs/1", nullptr, "job = client.job(1)\nprint(job.status, job.summary)"}},
      {"cancelJob", {"/api/v1/jobs/1", nullptr,
                     "client.job(1).cancel()           # a queued or running job\n"
                     "print(client.purge(1).purged)     # a finished one: its result files (DELETE ?purge=true)"}},
      {"continueJob", {"/api/v1/jobs/1/continue", json{{"max_strain_percent", 0.1}},
                       "longer = client.job(1).continue_to(max_strain_percent=0.1)  # submitted with keep_final_state\n"
                       "print(longer.wait(progress=False).summary)"}},
      {"getJobCurve", {"/api/v1/jobs/1/curve", nullptr,
                       "curve = client.job(1).curve()\nprint(curve[\"strain\"][-1], curve[\"stress\"].max())"}},
      {"getJobBreaks", {"/api/v1/jobs/1/breaks?min_strain=0&max_strain=1", nullptr,
                        "breaks = client.job(1).breaks(min_strain_percent=0, max_strain_percent=1)\n"
                        "print(breaks[\"count\"])"}},
      {"listJobSnapshots", {"/api/v1/jobs/1/snapshots", nullptr,
                            "for s in client.get(\"/api/v1/jobs/1/snapshots\")[\"snapshots\"]:\n"
                            "    print(s[\"name\"], s[\"strain\"])"}},
      {"getJobSnapshot", {"/api/v1/jobs/1/snapshots/000_initial", nullptr,
                          "s = client.get(\"/api/v1/jobs/1/snapshots/000_initial\")\n"
                          "print(len(s[\"particles\"][\"x\"]), \"particles\")"}},
      {"getJobForceNetwork", {"/api/v1/jobs/1/force_network", nullptr,
                              "f = client.get(\"/api/v1/jobs/1/force_network\")\nprint(len(f[\"normal_force\"]), \"contacts\")"}},
      {"getJobSpecimen", {"/api/v1/jobs/1/specimen", nullptr,
                          "s = client.get(\"/api/v1/jobs/1/specimen\")\nprint(sorted(s))"}},
      {"getJobResultFile", {"/api/v1/jobs/1/result.h5", nullptr,
                            "path = client.job(1).download(\"job-1.h5\")  # h5py: client.job(1).result()\nprint(path)"}},
      {"listStudies", {"/api/v1/studies", nullptr,
                       "for s in client.get(\"/api/v1/studies\")[\"studies\"]:\n    print(s[\"id\"], s[\"status\"], s[\"job_count\"])"}},
      {"submitStudy", {"/api/v1/studies",
                       json{{"base", {{"strain_rate_per_s", 1.0}, {"width_mm", 10}, {"height_mm", 10}}},
                            {"sweep", {{"saturation", {0.0, 1.0}}, {"seed", {1, 2}}}}},
                       "study = client.submit_study(base={\"strain_rate_per_s\": 1.0, \"width_mm\": 10, \"height_mm\": 10},\n"
                       "                            sweep={\"saturation\": [0.0, 1.0], \"seed\": [1, 2]})\n"
                       "print(study.id, study.data[\"job_count\"], \"jobs\")"}},
      {"getStudy", {"/api/v1/studies/1", nullptr,
                    "study = client.get_study(1)\nprint(study.status, len(study.jobs()), \"jobs\")"}},
      {"cancelStudy", {"/api/v1/studies/1", nullptr, "client.get_study(1).cancel()"}},
      {"getStudySummary", {"/api/v1/studies/1/summary", nullptr,
                           "summary = client.get_study(1).summary()\nprint(summary[\"axes\"], len(summary[\"jobs\"]))"}},
      {"listCalibrations", {"/api/v1/calibrations", nullptr,
                            "calibrations = client.get(\"/api/v1/calibrations\")[\"calibrations\"]\nprint(len(calibrations), \"calibrations\")\n"
                            "for c in calibrations:\n    print(c[\"id\"], c[\"status\"])"}},
      {"submitCalibration", {"/api/v1/calibrations",
                             json{{"base", {{"strain_rate_per_s", 1.0}}},
                                  {"free", {"contact_modulus_gpa"}},
                                  {"targets", {{"elastic_modulus_gpa", 16.0}}},
                                  {"seeds", {1, 2}},
                                  {"tolerance", 0.02}},
                             "cal = client.calibrate(base={\"strain_rate_per_s\": 1.0}, free=[\"contact_modulus_gpa\"],\n"
                             "                       targets={\"elastic_modulus_gpa\": 16.0}, seeds=[1, 2], tolerance=0.02)\n"
                             "print(cal.wait(progress=False).parameters)"}},
      {"getCalibration", {"/api/v1/calibrations/1", nullptr,
                          "cal = client.calibration(1)\nprint(cal.status, cal.parameters)"}},
      {"cancelCalibration", {"/api/v1/calibrations/1", nullptr, "client.calibration(1).cancel()"}},
      {"listReproductions", {"/api/v1/reproductions", nullptr,
                             "reproductions = client.get(\"/api/v1/reproductions\")[\"reproductions\"]\nprint(len(reproductions), \"reproductions\")\n"
                             "for r in reproductions:\n    print(r[\"id\"], r[\"status\"])"}},
      {"submitReproduction", {"/api/v1/reproductions", json{{"quick", true}, {"seeds", {1}}},
                              "r = client.post(\"/api/v1/reproductions\", {\"quick\": True, \"seeds\": [1]})\nprint(r[\"id\"])"}},
      {"getReproduction", {"/api/v1/reproductions/1", nullptr,
                           "r = client.get(\"/api/v1/reproductions/1\")\nprint(r[\"status\"], r[\"verdicts\"])"}},
      {"getReproductionReport", {"/api/v1/reproductions/1/report.html", nullptr,
                                 "html = client.get_text(\"/api/v1/reproductions/1/report.html\")\nprint(len(html))"}},
      {"followEvents", {"/api/v1/events?job=1", nullptr,
                        "for event, data in client.events(job=1):  # resumes with Last-Event-ID if dropped\n"
                        "    print(event, data[\"status\"])\n"
                        "    if data[\"status\"] in (\"succeeded\", \"failed\", \"cancelled\"):\n"
                        "        break"}},
      {"getOpenApi", {"/api/v1/openapi.json", nullptr,
                      "doc = client.openapi()\nprint(len(doc[\"paths\"]), \"paths\")"}},
      {"getParameters", {"/api/v1/parameters", nullptr,
                         "for f in client.parameters()[\"fields\"]:\n    print(f[\"name\"], f[\"unit\"], f[\"default\"])"}},
      {"getHealth", {"/healthz", nullptr, "print(client.health()[\"status\"])"}},
      {"getMetrics", {"/metrics", nullptr,
                      "print(client.get_text(\"/metrics\").splitlines()[0])"}},
  };
  return table;
}

// Single quotes for the shell: a ' inside becomes '\''.
std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string curl_of(const std::string& method, const Sample& s, bool delete_purges) {
  std::string url = std::string(kSampleServer) + s.target;
  if (delete_purges) url += "?purge=true";
  std::string out = "curl -s";
  if (method == "get" && s.target.rfind("/api/v1/events", 0) == 0) out = "curl -sN";
  if (method == "get" && s.target.find("result.h5") != std::string::npos) out += " -o job-1.h5";
  if (method != "get") {
    std::string m = method;
    for (auto& c : m) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    out += " -X " + m;
  }
  if (!s.body.is_null())
    out += " -H 'Content-Type: application/json' -d " + shell_quoted(s.body.dump());
  return out + " " + shell_quoted(url);
}

}  // namespace

void add_code_samples(json& paths) {
  for (auto& [path, item] : paths.items())
    for (auto& [method, op] : item.items()) {
      const std::string id = op.at("operationId").get<std::string>();
      const auto it = samples().find(id);
      if (it == samples().end()) throw std::logic_error("no code sample for operation " + id);
      const Sample& s = it->second;
      json list = json::array();
      list.push_back({{"lang", "Shell"}, {"label", "curl"}, {"source", curl_of(method, s, false)}});
      if (id == "cancelJob")
        list.push_back({{"lang", "Shell"}, {"label", "curl (purge)"}, {"source", curl_of(method, s, true)}});
      list.push_back({{"lang", "Python"}, {"label", "Python client"},
                      {"source", "import porodem\nclient = porodem.Client(\"" + std::string(kSampleServer) +
                                     "\")\n" + s.python + "\n"}});
      op["x-codeSamples"] = list;
    }
}

}  // namespace porodem::api
