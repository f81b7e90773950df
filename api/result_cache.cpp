// The result files a route serves and the bodies rendered from them, kept in memory: a
// complete result file is immutable, so a curve asked for again skips the HDF5 open and the
// rendering. A purge forgets the deleted file's entries.
#include "api/api.hpp"

#include "api/route_input.hpp"

namespace porodem::api {

ResultFile Api::result_of(const JobRecord& job) {
  if (job.purged())
    refuse(410, "result_purged",
           "the result files of job " + std::to_string(job.id) + " were purged at " + job.purged_at +
               "; its summary is still in GET /api/v1/jobs/" + std::to_string(job.id) +
               " (submit it again with recompute to get the files back)");
  if (job.kind != JobKind::tension || job.result_path.empty()) {
    if (job.status == JobStatus::succeeded)
      refuse(404, "no_result_file", "job " + std::to_string(job.id) + " (" +
                                        std::string(to_string(job.kind)) + ") writes no result file");
  }
  if (job.status != JobStatus::succeeded)
    refuse(409, "not_ready", "job " + std::to_string(job.id) + " is " +
                                 std::string(to_string(job.status)) +
                                 "; results are served once it has succeeded");
  std::lock_guard lock(results_mutex_);
  for (auto it = results_.begin(); it != results_.end(); ++it)
    if (it->first == job.result_path) {
      results_.splice(results_.begin(), results_, it);
      return results_.front().second;
    }
  ResultFile f = ResultFile::open(job.result_path);
  if (!f.complete())
    refuse(409, "result_incomplete", "the result of job " + std::to_string(job.id) + " is incomplete");
  results_.emplace_front(job.result_path, f);
  constexpr std::size_t kOpenFiles = 32;
  if (results_.size() > kOpenFiles) results_.pop_back();
  return f;
}

std::shared_ptr<const std::string> Api::cached(const std::string& key,
                                               const std::function<std::string()>& render) {
  {
    std::lock_guard lock(results_mutex_);
    for (auto it = bodies_.begin(); it != bodies_.end(); ++it)
      if (it->first == key) {
        bodies_.splice(bodies_.begin(), bodies_, it);
        return bodies_.front().second;
      }
  }
  auto body = std::make_shared<const std::string>(render());
  std::lock_guard lock(results_mutex_);
  if (body->size() <= options_.body_cache_bytes / 4) {
    bodies_.emplace_front(key, body);
    bodies_bytes_ += body->size();
    while (bodies_bytes_ > options_.body_cache_bytes && !bodies_.empty()) {
      bodies_bytes_ -= bodies_.back().second->size();
      bodies_.pop_back();
    }
  }
  return body;
}

void Api::forget_result(const std::string& path) {
  // Cached open files and rendered bodies of the deleted file go too: an open handle
  // would hold the space until evicted.
  std::lock_guard lock(results_mutex_);
  results_.remove_if([&](const auto& e) { return e.first == path; });
  for (auto it = bodies_.begin(); it != bodies_.end();) {
    if (it->first.find("|" + path + "|") != std::string::npos) {
      bodies_bytes_ -= it->second->size();
      it = bodies_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace porodem::api
