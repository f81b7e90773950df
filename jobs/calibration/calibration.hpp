// Calibration of micro-parameters: which parameters may be free, which figures may be
// targets, the request as validated, and the step from one iteration to the next (a
// Broyden update in log space: E is close to linear in the contact modulus, f_t in the
// bond strength, the permeability in the aperture cubed, so log-log slopes are near
// constants and a prior Jacobian of those slopes starts the iteration well).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "jobs/job_record.hpp"

namespace porodem {

// A figure a calibration can aim at: where it comes from (the job kind and its summary key).
struct CalibrationTarget {
  std::string_view name;   // as in the job summary (summary_to_json, permeability test)
  JobKind kind;
  std::string_view unit;
  std::string_view label;  // for messages and the browser
};
const std::vector<CalibrationTarget>& calibration_targets();

// A parameter a calibration can vary, with the prior log-log slopes d log(target) /
// d log(parameter), one per calibration_targets() entry, in that order.
struct FreeParameter {
  std::string_view name;   // a parameter field (parameter_fields())
  std::vector<double> prior_slope;
  std::string_view at_least;  // a field it must not fall below (h0 >= h_inf), or empty
};
const std::vector<FreeParameter>& free_parameters();

// Limits on what one calibration may ask of the machine.
inline constexpr std::size_t kMaxCalibrationSeeds = 10;
inline constexpr std::int64_t kMaxCalibrationIterations = 30;
inline constexpr std::int64_t kDefaultCalibrationIterations = 12;
inline constexpr double kMinCalibrationTolerance = 1e-3, kMaxCalibrationTolerance = 0.5;

struct CalibrationRequest {
  nlohmann::json base;                 // parameter fields (validated), without seed
  std::vector<std::string> free;       // in the order given
  std::vector<std::pair<std::string, double>> targets;  // in calibration_targets() order
  std::vector<std::int64_t> seeds;
  double tolerance = 0.02;
  std::int64_t max_iterations = kDefaultCalibrationIterations;

  nlohmann::json to_json() const;
  // The job kinds an iteration runs (tension and/or permeability), in a fixed order.
  std::vector<JobKind> kinds() const;
};

// Validates a POST body (or a stored to_json()); throws InputError naming the field
// ("free[1]", "targets.x", ...).
CalibrationRequest parse_calibration_request(const nlohmann::json& body);

// The iteration's state in log space: u = log(free values), r = log(measured / target).
struct CalibrationPoint {
  std::vector<double> u, r;
};
struct CalibrationStep {
  std::vector<double> u;                    // where the next iteration runs
  std::vector<std::vector<double>> jacobian;  // targets x free, after the update
  std::optional<std::string> unreachable;   // set: stop, and why
};

// A number to `digits` significant digits, as the calibration's messages show it.
std::string significant(double v, int digits);

// The prior Jacobian of this request (targets x free).
std::vector<std::vector<double>> prior_jacobian(const CalibrationRequest& request);

// The next guess from the best point so far. `jacobian` is updated (Broyden) with the last
// step (previous -> last) when `previous` is given. The step is the least
// squares solution of J du = -r (damped), at most a factor kMaxStepFactor per parameter,
// clamped to each field's range; `unreachable` says which target cannot be reached and why.
inline constexpr double kMaxStepFactor = 3.0;
CalibrationStep next_calibration_step(const CalibrationRequest& request,
                                      std::vector<std::vector<double>> jacobian,
                                      const CalibrationPoint* previous, const CalibrationPoint& last,
                                      const CalibrationPoint& best);

}  // namespace porodem
