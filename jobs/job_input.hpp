// Turning submitted JSON into validated Parameters, with refusals that say what is wrong
// and where: the API maps each code to a 4xx status. Also the result-reuse key.
#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "jobs/job_record.hpp"
#include "solver/build_stamp.hpp"
#include "solver/parameters.hpp"

namespace porodem {

// A refused input. `code` is one of: unknown_field, wrong_type, out_of_range, invalid_value,
// too_many_particles (the solver's ParameterError codes, passed on), too_many_jobs,
// queue_full, too_many_calibrations, insufficient_storage, invalid_json. `field` names the
// JSON field ("saturation", "sweep.seed", "base.width_mm") or is empty.
class InputError : public std::runtime_error {
 public:
  InputError(std::string code, std::string field, const std::string& message)
      : std::runtime_error(message), code_(std::move(code)), field_(std::move(field)) {}
  // The solver's refusal, code, field and message unchanged.
  explicit InputError(const ParameterError& e)
      : InputError(std::string(e.code_name()), e.field(), e.what()) {}
  const std::string& code() const { return code_; }
  const std::string& field() const { return field_; }

 private:
  std::string code_, field_;
};

// The solver's parser (set_field, parameters_from_json in solver/parameters.hpp), its
// ParameterError thrown on as InputError. `shown` / `prefix` name the field as the request
// does ("sweep.saturation", "base.").
void set_checked_field(Parameters& p, const std::string& name, const nlohmann::json& value,
                       const std::string& shown);
Parameters parse_parameters(const nlohmann::json& fields, const std::string& prefix = "");

// Hex FNV-1a 64 of kind and the canonical parameter JSON. With the solver identity (stored
// beside it and matched too) it decides which jobs share a result; equal inputs confirm.
std::string reuse_key(JobKind kind, const nlohmann::json& params);

// About how many DEM steps a tension run of `p` takes (max strain over the strain per step,
// the step from estimated_time_step, the solver's rule before the specimen is built).
double estimated_step_count(const Parameters& p);
// A job's cost relative to other jobs, the key by which a study's jobs are queued (longest
// first, so that the study does not end on one long job running alone): estimated particles
// x estimated DEM steps x the pore fluid's cost per particle-step, as measured on the paper's
// study (bench/README.md, wet_study.sh): dry 1, partly saturated 1.2, saturated 2.2 sealed
// and 4.5 drained. A ranking, not a prediction of seconds.
double relative_run_cost(JobKind kind, const Parameters& p);
// The wall-time limit a job gets when neither it nor the server sets one: ten times a
// pessimistic estimate from the step and particle counts (wet runs cost more per step),
// plus ten minutes for set-up; at most a week.
double default_time_limit_s(JobKind kind, const Parameters& p);

}  // namespace porodem
