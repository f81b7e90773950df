#include "jobs/calibration/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include <Eigen/Dense>

#include "jobs/job_input.hpp"
#include "solver/parameters.hpp"

namespace porodem {
namespace {

using nlohmann::json;

// Below this log-log slope a target counts as not responding to the free parameters: a
// tenfold change of them would move it by less than 12 %.
constexpr double kMinSlope = 0.05;

std::string number(double v) { return significant(v, 4); }

const CalibrationTarget& target_named(const std::string& name) {
  for (const auto& t : calibration_targets())
    if (t.name == name) return t;
  throw std::logic_error("unknown calibration target " + name);
}

std::size_t target_index(const std::string& name) {
  const auto& all = calibration_targets();
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all[i].name == name) return i;
  throw std::logic_error("unknown calibration target " + name);
}

const FreeParameter& free_named(const std::string& name) {
  for (const auto& f : free_parameters())
    if (f.name == name) return f;
  throw std::logic_error("unknown free parameter " + name);
}

std::string list_of(const auto& rows) {
  std::string s;
  for (const auto& r : rows) s += (s.empty() ? "" : ", ") + std::string(r.name);
  return s;
}

// The range a free parameter may take in log space: its field's range, above 0 (log), and
// above the field it must not fall below (h0 >= h_inf).
std::pair<double, double> log_bounds(const CalibrationRequest& request, const std::string& name) {
  const FieldSpec& f = *find_field(name);
  double lo = f.min > 0 ? f.min : 1e-6 * f.max;
  if (!free_named(name).at_least.empty()) {
    const Parameters base = parse_parameters(request.base);
    lo = std::max(lo, field_value(base, *find_field(free_named(name).at_least)).get<double>());
  }
  return {std::log(lo), std::log(f.max)};
}

}  // namespace

const std::vector<CalibrationTarget>& calibration_targets() {
  static const std::vector<CalibrationTarget> targets = {
      {"elastic_modulus_gpa", JobKind::tension, "GPa", "E"},
      {"tensile_strength_mpa", JobKind::tension, "MPa", "f_t"},
      {"strain_at_peak_percent", JobKind::tension, "%", "strain at peak"},
      {"permeability_m2", JobKind::permeability, "m2", "permeability"},
      // Issue 22: a compression run's f_c (the base sets test "compression").
      {"compressive_strength_mpa", JobKind::tension, "MPa", "f_c"},
  };
  return targets;
}

const std::vector<FreeParameter>& free_parameters() {
  // Prior slopes, in the order E, f_t, strain at peak, permeability, f_c: E ~ E_c; f_t ~ T
  // (and partly C, which bounds the shear of the same bonds); strain at peak ~ f_t / E;
  // permeability ~ h^3 (cubic law of the channels, B1 at zero stress); f_c: the f_t slopes
  // (the compressive failure of the bonded spheres is by tensile bond breaks, issue 22;
  // not measured: the iteration measures the Jacobian itself).
  static const std::vector<FreeParameter> params = {
      {"contact_modulus_gpa", {1.0, 0.0, -1.0, 0.0, 0.0}, ""},
      {"contact_tensile_strength_mpa", {0.0, 1.0, 1.0, 0.0, 1.0}, ""},
      {"cohesion_mpa", {0.0, 0.3, 0.3, 0.0, 0.3}, ""},
      {"aperture_h0_m", {0.0, 0.0, 0.0, 3.0, 0.0}, "aperture_h_inf_m"},
      // The residual field's bonding stress (base needs initial_state "residual"); slopes
      // measured between 10 and 15 MPa on seeds 111-115 (docs/VALIDATION.md).
      {"bonding_stress_mpa", {0.0, -0.25, -0.1, -0.9, -0.25}, ""},
  };
  return params;
}

json CalibrationRequest::to_json() const {
  json t = json::object();
  for (const auto& [name, value] : targets) t[name] = value;
  return {{"base", base}, {"free", free}, {"targets", t}, {"seeds", seeds},
          {"tolerance", tolerance}, {"max_iterations", max_iterations}};
}

std::vector<JobKind> CalibrationRequest::kinds() const {
  std::vector<JobKind> out;
  for (JobKind k : {JobKind::tension, JobKind::permeability})
    for (const auto& [name, value] : targets)
      if (target_named(name).kind == k) {
        out.push_back(k);
        break;
      }
  return out;
}

CalibrationRequest parse_calibration_request(const json& body) {
  if (!body.is_object()) throw InputError("invalid_json", "", "a calibration must be a JSON object");
  for (const auto& [k, v] : body.items())
    if (k != "base" && k != "free" && k != "targets" && k != "seeds" && k != "tolerance" &&
        k != "max_iterations")
      throw InputError("unknown_field", k,
                       "unknown field \"" + k +
                           "\" in a calibration (base, free, targets, seeds, tolerance, max_iterations)");
  CalibrationRequest r;

  r.base = body.value("base", json::object());
  if (!r.base.is_object())
    throw InputError("wrong_type", "base", "base must be a JSON object of parameter fields");
  for (const auto& [k, v] : r.base.items()) {
    if (k == "seed")
      throw InputError("invalid_value", "base.seed", "the seeds of a calibration come from \"seeds\", not base.seed");
    if (v.is_array())
      throw InputError("wrong_type", "base." + k, "base." + k + " must be a single value in a calibration");
  }
  const Parameters base = parse_parameters(r.base, "base.");

  if (!body.contains("free")) throw InputError("invalid_value", "free", "a calibration needs free parameters (" + list_of(free_parameters()) + ")");
  const json& free = body["free"];
  if (!free.is_array() || free.empty())
    throw InputError("wrong_type", "free", "free must be a non-empty list of parameter names (" + list_of(free_parameters()) + ")");
  for (std::size_t i = 0; i < free.size(); ++i) {
    const std::string shown = "free[" + std::to_string(i) + "]";
    if (!free[i].is_string()) throw InputError("wrong_type", shown, shown + " must be a parameter name");
    const auto name = free[i].get<std::string>();
    const bool known = std::any_of(free_parameters().begin(), free_parameters().end(),
                                   [&](const FreeParameter& f) { return f.name == name; });
    if (!known)
      throw InputError("out_of_range", shown, shown + " must be one of " + list_of(free_parameters()) + ", got \"" + name + "\"");
    if (std::find(r.free.begin(), r.free.end(), name) != r.free.end())
      throw InputError("invalid_value", shown, name + " is listed twice in free");
    const double start = field_value(base, *find_field(name)).get<double>();
    if (!(start > 0))
      throw InputError("invalid_value", "base." + name,
                       name + " must start above 0 (the calibration works in log space), got " + number(start));
    r.free.push_back(name);
  }

  if (!body.contains("targets")) throw InputError("invalid_value", "targets", "a calibration needs targets (" + list_of(calibration_targets()) + ")");
  const json& targets = body["targets"];
  if (!targets.is_object() || targets.empty())
    throw InputError("wrong_type", "targets", "targets must be a non-empty object: figure -> value (" + list_of(calibration_targets()) + ")");
  for (const auto& t : calibration_targets()) {
    if (!targets.contains(std::string(t.name))) continue;
    const std::string shown = "targets." + std::string(t.name);
    const json& v = targets[std::string(t.name)];
    if (!v.is_number() || !std::isfinite(v.get<double>()) || !(v.get<double>() > 0) || v.get<double>() > 1e30)
      throw InputError("out_of_range", shown, shown + " must be a number above 0 [" + std::string(t.unit) + "]");
    // A target no free parameter moves would never converge: refuse it now, naming the ones that would.
    const std::size_t ti = target_index(std::string(t.name));
    const bool moved = std::any_of(r.free.begin(), r.free.end(), [&](const std::string& f) {
      return free_named(f).prior_slope[ti] != 0.0;
    });
    if (!moved) {
      std::string movers;
      for (const auto& f : free_parameters())
        if (f.prior_slope[ti] != 0.0) movers += (movers.empty() ? "" : " or ") + std::string(f.name);
      throw InputError("invalid_value", shown,
                       std::string(t.name) + " depends on none of the free parameters; free " + movers);
    }
    r.targets.emplace_back(std::string(t.name), v.get<double>());
  }
  // One tension study per iteration: its test decides which strength it measures.
  const bool compression = base.test == "compression";
  for (const auto& [name, value] : r.targets) {
    if (name == "compressive_strength_mpa" && !compression)
      throw InputError("invalid_value", "targets." + name,
                       "targets.compressive_strength_mpa needs base.test \"compression\"");
    if (name == "tensile_strength_mpa" && compression)
      throw InputError("invalid_value", "targets." + name,
                       "targets.tensile_strength_mpa needs base.test \"tension\" (a compression run has f_c)");
  }
  for (const auto& [k, v] : targets.items()) {
    const bool known = std::any_of(calibration_targets().begin(), calibration_targets().end(),
                                   [&](const CalibrationTarget& t) { return t.name == k; });
    if (!known)
      throw InputError("unknown_field", "targets." + k,
                       "targets." + k + " is not a calibration target (" + list_of(calibration_targets()) + ")");
  }

  const json seeds = body.value("seeds", json::array({1}));
  if (!seeds.is_array() || seeds.empty() || seeds.size() > kMaxCalibrationSeeds)
    throw InputError(seeds.is_array() && !seeds.empty() ? "out_of_range" : "wrong_type", "seeds",
                     "seeds must be a list of 1 to " + std::to_string(kMaxCalibrationSeeds) + " seeds");
  const FieldSpec& seed_field = *find_field("seed");
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const std::string shown = "seeds[" + std::to_string(i) + "]";
    if (!seeds[i].is_number_integer() || seeds[i].get<double>() < seed_field.min || seeds[i].get<double>() > seed_field.max)
      throw InputError("out_of_range", shown, shown + " must be a whole number in [0, " + number(seed_field.max) + "]");
    const auto s = seeds[i].get<std::int64_t>();
    if (std::find(r.seeds.begin(), r.seeds.end(), s) != r.seeds.end())
      throw InputError("invalid_value", shown, "seed " + std::to_string(s) + " is listed twice");
    r.seeds.push_back(s);
  }

  const json tol = body.value("tolerance", json(0.02));
  if (!tol.is_number() || !(tol.get<double>() >= kMinCalibrationTolerance) || tol.get<double>() > kMaxCalibrationTolerance)
    throw InputError("out_of_range", "tolerance",
                     "tolerance must be a number in [" + number(kMinCalibrationTolerance) + ", " +
                         number(kMaxCalibrationTolerance) + "] (relative: 0.02 = 2 %)");
  r.tolerance = tol.get<double>();

  const json iters = body.value("max_iterations", json(kDefaultCalibrationIterations));
  if (!iters.is_number_integer() || iters.get<std::int64_t>() < 1 || iters.get<std::int64_t>() > kMaxCalibrationIterations)
    throw InputError("out_of_range", "max_iterations",
                     "max_iterations must be a whole number in [1, " + std::to_string(kMaxCalibrationIterations) + "]");
  r.max_iterations = iters.get<std::int64_t>();
  return r;
}

std::string significant(double v, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

std::vector<std::vector<double>> prior_jacobian(const CalibrationRequest& request) {
  std::vector<std::vector<double>> j;
  for (const auto& [name, value] : request.targets) {
    std::vector<double> row;
    for (const auto& f : request.free) row.push_back(free_named(f).prior_slope[target_index(name)]);
    j.push_back(row);
  }
  return j;
}

CalibrationStep next_calibration_step(const CalibrationRequest& request,
                                      std::vector<std::vector<double>> jacobian,
                                      const CalibrationPoint* previous, const CalibrationPoint& last,
                                      const CalibrationPoint& best) {
  const std::vector<double>& u_best = best.u;
  const std::vector<double>& r_best = best.r;
  const auto m = static_cast<Eigen::Index>(request.targets.size());
  const auto n = static_cast<Eigen::Index>(request.free.size());
  Eigen::MatrixXd J(m, n);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index k = 0; k < n; ++k) J(i, k) = jacobian[i][k];
  auto vec = [](const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())).eval();
  };
  const double log_tol = std::log1p(request.tolerance);
  CalibrationStep out;
  auto measured = [&](Eigen::Index i) { return request.targets[i].second * std::exp(r_best[i]); };
  auto target_text = [&](Eigen::Index i) {
    const auto& t = target_named(request.targets[i].first);
    return std::string(t.name) + " = " + number(request.targets[i].second) + " " + std::string(t.unit) +
           " (best so far " + number(measured(i)) + " " + std::string(t.unit) + ")";
  };

  if (previous) {
    // Broyden's rank-one update: the Jacobian now reproduces the response along the last step.
    const Eigen::VectorXd du = vec(last.u) - vec(previous->u);
    const Eigen::VectorXd dr = vec(last.r) - vec(previous->r);
    if (du.squaredNorm() > 1e-12) J += (dr - J * du) * du.transpose() / du.squaredNorm();
    for (Eigen::Index i = 0; i < m; ++i)
      if (std::abs(r_best[i]) > log_tol && J.row(i).norm() < kMinSlope) {
        out.unreachable = "target " + target_text(i) + " is out of reach: it hardly responds to the free parameters (measured log-log slope " +
                          number(J.row(i).norm()) + ")";
      }
  }
  out.jacobian.assign(m, std::vector<double>(n));
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index k = 0; k < n; ++k) out.jacobian[i][k] = J(i, k);
  out.u = u_best;
  if (out.unreachable) return out;

  // Least squares, slightly damped so that a free parameter no target depends on stays put
  // and more free parameters than targets give the smallest change.
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  const double damping = 1e-9 * std::max(1.0, JtJ.trace());
  Eigen::VectorXd du = (JtJ + damping * Eigen::MatrixXd::Identity(n, n)).ldlt().solve(-J.transpose() * vec(r_best));
  const double largest = du.cwiseAbs().maxCoeff();
  if (largest > std::log(kMaxStepFactor)) du *= std::log(kMaxStepFactor) / largest;

  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& name = request.free[k];
    const auto [lo, hi] = log_bounds(request, name);
    const double wanted = u_best[k] + du[k];
    const double clamped = std::clamp(wanted, lo, hi);
    const bool at_bound = std::abs(u_best[k] - clamped) < 1e-9 && std::abs(wanted - clamped) > 1e-9;
    if (at_bound) {
      // Already at the bound and the targets still pull past it: which target pulls hardest.
      Eigen::Index worst = 0;
      for (Eigen::Index i = 1; i < m; ++i)
        if (std::abs(J(i, k) * r_best[i]) > std::abs(J(worst, k) * r_best[worst])) worst = i;
      const FieldSpec& f = *find_field(name);
      out.unreachable = "target " + target_text(worst) + " is out of reach: it needs " + name + " " +
                        (wanted > clamped ? "above its maximum " : "below its minimum ") +
                        number(std::exp(clamped)) + " " + std::string(f.unit);
      return out;
    }
    out.u[k] = clamped;
  }
  return out;
}

}  // namespace porodem
