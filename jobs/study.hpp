// Parameter studies: a base parameter set and sweep axes expand to their cartesian product;
// the summary gathers f_t, strain at peak and E per job, per group (mean and spread over
// seeds) and as the series f_t against saturation per strain rate (the paper's Fig. 10).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "jobs/job_record.hpp"
#include "solver/parameters.hpp"

namespace porodem {

struct StudyAxis {
  std::string field;
  std::vector<nlohmann::json> values;
};

struct ExpandedStudy {
  nlohmann::json base;               // the non-list fields of the base
  std::vector<StudyAxis> axes;       // in the order of the parameter table
  std::vector<Parameters> jobs;      // the product; the last axis varies fastest
  nlohmann::json sweep() const;      // axis -> values
};

// `base`: parameter fields (a list value makes that field an axis too); `sweep`: field ->
// non-empty list of distinct values. Throws InputError (fields named "base.x", "sweep.x";
// too_many_jobs when the product of the lists' lengths exceeds `max_jobs`, before any value
// is checked).
ExpandedStudy expand_study(const nlohmann::json& base, const nlohmann::json& sweep,
                           std::size_t max_jobs);

// The summary of a study's jobs. `axes` are the swept fields (keys of the stored sweep).
// Spread is the sample standard deviation (n - 1), 0 for a single job.
nlohmann::json study_summary(const StudyRecord& study, const std::vector<JobRecord>& jobs);

// The per-job rows of the summary as CSV (one column per axis, then the figures).
std::string study_summary_csv(const nlohmann::json& summary);

}  // namespace porodem
