// Job parameters: the one list of fields shared by the CLI flags, the JSON files, the REST
// API and its OpenAPI schema. Fields carry user-facing units in their names (`width_mm`,
// `initial_pressure_mpa`); `to_model()` converts them once, at the edge, into the SI
// structs the physics uses (model_parameters.hpp).
#pragma once

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "model_parameters.hpp"
#include "parameter_error.hpp"

namespace porodem {

// Every user-settable field of a job. Defaults: the paper's Table 1 and model-notes.
struct Parameters {
  // Specimen (model-notes section 1)
  std::int64_t seed = 1;
  double width_mm = 50.0;
  double height_mm = 50.0;
  double d_min_mm = 1.0;
  double d_max_mm = 1.8;
  double porosity = 0.05;          // 2D void fraction, 0-1
  double notch_depth_mm = 2.5;
  double notch_height_mm = 1.4;
  double thickness_mm = 0.0;       // 0: the mean diameter (d_min + d_max) / 2
  // Weak particles per notch (replaces notch_depth_mm; 0 = the depth notch). 5: chosen from
  // the crack pattern by the rule in docs/MODEL.md section 2 ("The default notch").
  std::int64_t notch_particles = 5;

  // Initial state (model-notes 1, docs/MODEL.md 3.3)
  std::string initial_state = "stress_free";   // stress_free | residual
  double bonding_stress_mpa = 0.0;             // mean Fn / Rs^2 at bonding (residual)
  double relaxation_damping = 0.7;             // alpha_d while the residual field relaxes
  double relaxation_kinetic_fraction = 1e-4;   // relaxed once E_kin < this x its peak
  std::int64_t relaxation_max_steps = 400000;  // bound on the relaxation steps

  // DEM contact law (Appendix A, Table 1)
  double contact_modulus_gpa = 27.0;     // E_c
  double contact_poisson_ratio = 0.2;    // nu_c
  double cohesion_mpa = 120.0;           // C
  double contact_tensile_strength_mpa = 24.0;  // T
  double friction_angle_deg = 18.0;      // mu_c
  double density_kg_m3 = 2600.0;         // rho
  double damping = 0.08;                 // alpha_d (A7)
  // Mass scaling of the particles for slow loading (dem/density_scaling.hpp): a factor >= 1,
  // NaN = "auto" (the largest factor that keeps the loading quasi-static).
  double density_scaling = 1.0;

  // Loading and run control
  std::string test = "tension";          // tension | compression (issue 22)
  double platen_friction = 0.0;          // compression: Coulomb coefficient of the platens, 0 smooth
  double strain_rate_per_s = 0.01;
  double max_strain_percent = 0.05;
  double stop_stress_fraction = 0.3;     // stop once stress < this x peak after the peak; 0 = never
  double time_step_safety = 0.2;         // dt = safety x sqrt(m_min / k_max)
  double dt_cap_s = 0.0;                 // 0: no cap (the paper capped at 1e-8 s)
  double curve_interval_strain_percent = 0.0002;
  double snapshot_interval_strain_percent = 0.005;
  double gauge_length_mm = 0.0;          // virtual extensometer over mid-height; 0 = H0 / 2
  std::int64_t threads = 1;

  // Pore fluid (Appendix B). saturation = 0 switches the fluid off entirely (pure DEM).
  double saturation = 0.0;                     // alpha_q, 0-1
  double liquid_viscosity_pa_s = 10.02e-4;     // mu_q
  double gas_viscosity_pa_s = 2.0507e-5;       // mu_p
  double initial_pressure_mpa = 0.1;           // P0
  double temperature_k = 293.15;               // T
  std::string boundary = "sealed";             // sealed | drained
  double aperture_h_inf_m = 4.5e-7;            // B1
  double aperture_h0_m = 3.25e-6;              // B1
  double aperture_beta = 1.0;                  // B1
  double aperture_gamma = 0.012;               // B2
  double remesh_distance_mm = 0.05;
  double fluid_time_step_safety = 0.5;         // fraction of the explicit fluid stability limit
  double min_cell_volume_fraction = 0.1;       // pores below this x mean pore void merge into a cell
  double geometry_update_distance_mm = 1e-4;   // exact pore geometry after this much deformation
  std::string liquid_eos = "peng_robinson";    // peng_robinson (the paper) | tait
  std::string cavitation = "on";               // on | off (no phase change, the paper's model)
  // Pressure at which pore water cavitates; NaN (JSON null): the saturation vapour pressure
  // of water at temperature_k. Below it (even negative): a tensile limit.
  double cavitation_pressure_mpa = std::numeric_limits<double>::quiet_NaN();
  std::int64_t max_fluid_sub_steps = 10000;    // per fluid advance; beyond it the run fails
  std::string fluid_scheme = "implicit";       // implicit | explicit (the paper's scheme)
  double implicit_step_ratio = 1000;           // implicit: longest fluid step / explicit limit
  std::int64_t flow_solve_steps = 0;           // implicit: DEM steps between two flow solves; 0 auto
  std::string flow_between_solves = "auto";    // auto | none (cells undrained) | linear

  // Permeability test (section 3)
  double pressure_difference_mpa = 0.01;
};

// One row of the field table. Exactly one of the member pointers is set.
struct FieldSpec {
  std::string_view name;
  std::string_view unit;
  std::string_view description;
  std::string_view group;  // specimen, contact, loading, output, fluid, permeability
  std::variant<double Parameters::*, std::int64_t Parameters::*, std::string Parameters::*> member;
  double min = 0.0;        // inclusive range for numbers
  double max = 0.0;
  std::vector<std::string_view> choices;  // allowed values for strings
  // A number that may be left unset (JSON null, NaN in Parameters): `unset` says what
  // applies then.
  bool nullable = false;
  std::string_view unset = {};
  // A word accepted in place of a number (density_scaling: "auto"), stored as NaN and shown
  // as the word; empty: none.
  std::string_view keyword = {};
  // Where the field stands among the few a researcher sets every time, the question this
  // service answers (saturation, viscosity, strain rate) and the specimen: 1 first; 0 = not
  // one of them (the forms keep it in its collapsed group).
  int primary = 0;
  // The paper's value or values for this field, as text ("1.0 (dynamic) and 0.01
  // (quasi-static)"); empty: the default is the paper's.
  std::string_view paper = {};
  // Where the default comes from (the paper's table or equation, the model notes, or "ours"
  // with the reason), as docs/MODEL.md's field table shows it (`porodem fields --markdown`).
  std::string_view source = {};
};

// One of the paper's cases, which fills the forms: the fields it sets (over the defaults)
// and, for a series, the sweep of a study.
struct ParameterPreset {
  std::string_view name;   // dry_quasi_static, saturated_dynamic, saturation_series
  std::string_view label;
  std::string_view description;
  nlohmann::json params;   // field -> value
  nlohmann::json sweep;    // field -> [values]; empty object: a single job
};

// The field's value as JSON (null for an unset nullable number).
nlohmann::json field_value(const Parameters& p, const FieldSpec& f);

// All fields, in display order.
const std::vector<FieldSpec>& parameter_fields();
const FieldSpec* find_field(std::string_view name);
// The paper's cases, in the order the forms offer them.
const std::vector<ParameterPreset>& parameter_presets();

// The one parser from JSON to parameters, used by jobs/ (API requests, studies,
// calibrations, stored jobs) and the CLI (--params files). Every refusal is a
// ParameterError whose code, field and message callers pass on unchanged.
//
// Set one field from JSON: known name (unknown_field), JSON type (wrong_type), range or
// choices (out_of_range). `shown_as` is the field as the request names it
// ("sweep.saturation"), for the error's field and message; empty: `name`.
void set_field(Parameters& p, std::string_view name, const nlohmann::json& value,
               std::string_view shown_as = {});
// Set one field from a command-line string ("0.3", "sealed"); text that is no number is
// wrong_type. Throws ParameterError.
void set_field_from_string(Parameters& p, std::string_view name, std::string_view text);
// Set every key of a JSON object, without the cross-field checks (the CLI applies its
// --FIELD flags after a --params file, then validates). `field_prefix` ("base.") is put
// before field names in errors; a non-object is wrong_type on the prefix's field.
void set_fields(Parameters& p, const nlohmann::json& fields, std::string_view field_prefix = {});
// set_fields() over the defaults, then validate() (its errors' fields prefixed too).
Parameters parameters_from_json(const nlohmann::json& fields, std::string_view field_prefix = {});
nlohmann::json to_json(const Parameters& p);
// The inputs a checkpoint must share with the run that continues it: every field but the
// end condition (max_strain_percent, stop_stress_fraction), which a continued run moves.
nlohmann::json resumable_inputs(const Parameters& p);
// The first field in which `stored` (a resumable_inputs() of some run) differs from this
// run's; empty when they agree.
std::string differing_input(const nlohmann::json& stored, const Parameters& p);

// Cross-field checks (d_min <= d_max, notch fits, ...: invalid_value; particle count over
// kMaxParticlesPerJob: too_many_particles). Throws ParameterError.
void validate(const Parameters& p);

// Estimated particle count of the specimen these parameters describe.
double estimated_particle_count(const Parameters& p);
// The DEM time step of that specimen before it is built (dem_time_step, the solver's rule):
// its lightest particle has diameter d_min, its stiffest pair two of d_max [s].
double estimated_time_step(const Parameters& p);
// Refusal limit for one job, so that a request cannot exhaust the machine.
inline constexpr double kMaxParticlesPerJob = 200000.0;

// The JSON schema (OpenAPI 3 flavour) of the parameter object, built from the table.
nlohmann::json parameters_schema();

// Validates (validate()) and converts to the physics' SI structs. Throws ParameterError.
ModelParameters to_model(const Parameters& p);

}  // namespace porodem
