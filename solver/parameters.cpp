#include "parameters.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>

#include "dem/density_scaling.hpp"
#include "dem/time_step.hpp"
#include "flow/water_vapour.hpp"
#include "model_parameters.hpp"

namespace porodem {
namespace {

using P = Parameters;

std::vector<FieldSpec> build_fields() {
  std::vector<FieldSpec> f;
  auto real = [&](std::string_view name, double P::*m, double lo, double hi,
                  std::string_view unit, std::string_view group, std::string_view desc) {
    f.push_back(FieldSpec{name, unit, desc, group, m, lo, hi, {}});
  };
  auto integer = [&](std::string_view name, std::int64_t P::*m, double lo, double hi,
                     std::string_view unit, std::string_view group, std::string_view desc) {
    f.push_back(FieldSpec{name, unit, desc, group, m, lo, hi, {}});
  };
  auto choice = [&](std::string_view name, std::string P::*m,
                    std::vector<std::string_view> choices, std::string_view group,
                    std::string_view desc) {
    f.push_back(FieldSpec{name, "", desc, group, m, 0, 0, std::move(choices)});
  };

  integer("seed", &P::seed, 0, 9.0e15, "", "specimen", "random seed of the specimen generator");
  real("width_mm", &P::width_mm, 2, 1000, "mm", "specimen", "specimen width W0");
  real("height_mm", &P::height_mm, 2, 1000, "mm", "specimen", "specimen height H0");
  real("d_min_mm", &P::d_min_mm, 0.05, 50, "mm", "specimen", "smallest sphere diameter");
  real("d_max_mm", &P::d_max_mm, 0.05, 50, "mm", "specimen", "largest sphere diameter");
  real("porosity", &P::porosity, 0.01, 0.30, "-", "specimen",
       "target 2D void fraction of the specimen (0.05 = 5 %)");
  real("notch_depth_mm", &P::notch_depth_mm, 0, 500, "mm", "specimen",
       "depth of each weak element (notch) from the side edge, used when notch_particles "
       "is 0 (setting it alone sets notch_particles to 0); 0 = no notches");
  real("notch_height_mm", &P::notch_height_mm, 0, 100, "mm", "specimen",
       "height of the weak elements, centred at mid-height");
  real("thickness_mm", &P::thickness_mm, 0, 100, "mm", "specimen",
       "specimen thickness t for stress and fluid forces; 0 = mean diameter");
  integer("notch_particles", &P::notch_particles, 0, 1000, "", "specimen",
          "weak particles in each notch: the ones of the mid-height band (notch_height_mm) "
          "nearest the side edge; 0 = every particle within notch_depth_mm of the edge "
          "(setting notch_depth_mm alone selects that)");
  choice("initial_state", &P::initial_state, {"stress_free", "residual"}, "specimen",
         "bonds at t = 0: stress_free (U0 = the overlap at bonding) or residual (bonded under "
         "bonding_stress_mpa, then relaxed without walls to a self-equilibrated field)");
  real("bonding_stress_mpa", &P::bonding_stress_mpa, 0, 200, "MPa", "specimen",
       "mean contact normal stress Fn / Rs^2 under which the specimen is bonded "
       "(initial_state residual)");
  real("relaxation_damping", &P::relaxation_damping, 0, 0.99, "-", "specimen",
       "Cundall damping while the residual field relaxes (does not change the relaxed state)");
  real("relaxation_kinetic_fraction", &P::relaxation_kinetic_fraction, 1e-12, 0.1, "-",
       "specimen", "the residual field is relaxed once the kinetic energy is below this "
       "fraction of its peak");
  integer("relaxation_max_steps", &P::relaxation_max_steps, 100, 1e8, "", "specimen",
          "most DEM steps of the relaxation; a specimen that has not relaxed by then fails");

  real("contact_modulus_gpa", &P::contact_modulus_gpa, 0.1, 1000, "GPa", "contact",
       "modulus of elasticity of contact E_c (A3)");
  real("contact_poisson_ratio", &P::contact_poisson_ratio, 0, 1, "-", "contact",
       "Poisson's ratio of contact nu_c, Ks = nu_c Kn (A3)");
  real("cohesion_mpa", &P::cohesion_mpa, 0, 10000, "MPa", "contact",
       "cohesion at contact C, F_max^s = C Rs^2 (A6)");
  real("contact_tensile_strength_mpa", &P::contact_tensile_strength_mpa, 0, 10000, "MPa",
       "contact", "tensile strength of contact T, F_min^n = T Rs^2 (A6)");
  real("friction_angle_deg", &P::friction_angle_deg, 0, 89, "deg", "contact",
       "inter-particle friction angle mu_c (A4, A5)");
  real("density_kg_m3", &P::density_kg_m3, 100, 50000, "kg/m3", "contact",
       "mass density of the spheres");
  real("damping", &P::damping, 0, 0.99, "-", "contact", "Cundall damping factor alpha_d (A7)");
  f.push_back(FieldSpec{"density_scaling", "-",
                        "factor on every particle's mass and inertia for slow loading (1 = real "
                        "inertia); \"auto\": the largest whole factor that keeps at least 900 "
                        "elastic wave transits over the loading to 0.02 % strain (1 at 1.0 1/s)",
                        "contact", &P::density_scaling, 1, 10000, {}, false, {}, "auto"});

  choice("test", &P::test, {"tension", "compression"}, "loading",
         "the test: tension (the top row pulled away from the bottom row) or compression (the "
         "top row pushed toward it; give max_strain_percent of about 1 % for a whole curve)");
  real("platen_friction", &P::platen_friction, 0, 2, "-", "loading",
       "compression: Coulomb friction coefficient of the platens on the end rows; 0 = "
       "frictionless platens (test compression only)");
  real("strain_rate_per_s", &P::strain_rate_per_s, 1e-4, 100, "1/s", "loading",
       "vertical strain rate of the top row (0.01 quasi-static, 1.0 dynamic)");
  real("max_strain_percent", &P::max_strain_percent, 1e-4, 10, "%", "loading",
       "stop at this vertical strain");
  real("stop_stress_fraction", &P::stop_stress_fraction, 0, 1, "-", "loading",
       "stop once the stress has fallen below this fraction of the peak; 0 = run to max strain");
  real("time_step_safety", &P::time_step_safety, 0.01, 1, "-", "loading",
       "DEM time step as a fraction of sqrt(m_min / k_max)");
  real("dt_cap_s", &P::dt_cap_s, 0, 1e-3, "s", "loading",
       "upper limit of the time step; 0 = none (the paper used 1e-8)");
  real("curve_interval_strain_percent", &P::curve_interval_strain_percent, 1e-7, 1, "%",
       "output", "strain between two recorded points of the curve");
  real("snapshot_interval_strain_percent", &P::snapshot_interval_strain_percent, 1e-5, 10, "%",
       "output", "strain between two periodic particle snapshots");
  real("gauge_length_mm", &P::gauge_length_mm, 0, 1000, "mm", "output",
       "length of the virtual extensometer centred at mid-height, which gives E and the gauge "
       "strain; 0 = half the specimen height");
  integer("threads", &P::threads, 1, 256, "", "loading", "worker threads of this one run");

  real("saturation", &P::saturation, 0, 1, "-", "fluid",
       "initial liquid fraction alpha_q; 0 = dry (fluid model off)");
  real("liquid_viscosity_pa_s", &P::liquid_viscosity_pa_s, 1e-6, 10, "Pa s", "fluid",
       "dynamic viscosity of the liquid mu_q");
  real("gas_viscosity_pa_s", &P::gas_viscosity_pa_s, 1e-7, 1, "Pa s", "fluid",
       "dynamic viscosity of the gas mu_p");
  real("initial_pressure_mpa", &P::initial_pressure_mpa, 0.001, 100, "MPa", "fluid",
       "initial pore pressure P0 (also the ambient pressure)");
  real("temperature_k", &P::temperature_k, 250, 600, "K", "fluid", "fluid temperature T");
  choice("boundary", &P::boundary, {"sealed", "drained"}, "fluid",
         "outer fluid boundary: sealed (no flow) or drained (outer pores held at P0)");
  real("aperture_h_inf_m", &P::aperture_h_inf_m, 1e-9, 1e-3, "m", "fluid",
       "S2S aperture at infinite normal stress h_inf (B1)");
  real("aperture_h0_m", &P::aperture_h0_m, 1e-9, 1e-3, "m", "fluid",
       "S2S aperture at zero normal stress h0 (B1)");
  real("aperture_beta", &P::aperture_beta, 1e-3, 1e3, "-", "fluid",
       "aperture coefficient beta (B1)");
  real("aperture_gamma", &P::aperture_gamma, 1e-5, 1, "-", "fluid",
       "T2T reduction factor gamma (B2)");
  real("remesh_distance_mm", &P::remesh_distance_mm, 1e-4, 10, "mm", "fluid",
       "re-triangulate when a particle has moved this far since the last triangulation");
  real("fluid_time_step_safety", &P::fluid_time_step_safety, 0.01, 1, "-", "fluid",
       "fluid time step as a fraction of its explicit stability limit");
  real("min_cell_volume_fraction", &P::min_cell_volume_fraction, 0, 1, "-", "fluid",
       "pores whose void is below this fraction of the mean pore void are merged with their "
       "best-connected neighbour into one fluid cell (bounds the explicit fluid time step)");
  real("geometry_update_distance_mm", &P::geometry_update_distance_mm, 1e-9, 1, "mm", "fluid",
       "re-evaluate the exact pore volumes once two neighbours have moved this much relative "
       "to each other (first-order volumes in between)");
  choice("liquid_eos", &P::liquid_eos, {"peng_robinson", "tait"}, "fluid",
         "equation of state of the liquid: peng_robinson (the paper, B10) or tait (water's "
         "measured compressibility)");
  choice("cavitation", &P::cavitation, {"on", "off"}, "fluid",
         "pore water that would fall below the cavitation pressure forms vapour (on), or is "
         "stretched without limit (off, the paper's model)");
  f.push_back(FieldSpec{"cavitation_pressure_mpa", "MPa",
                        "pressure at which pore water cavitates; below the vapour pressure "
                        "(even negative) it is a tensile limit; null: the vapour pressure",
                        "fluid", &P::cavitation_pressure_mpa, -100, 0.05, {}, true,
                        "the saturation vapour pressure of water at temperature_k"});
  integer("max_fluid_sub_steps", &P::max_fluid_sub_steps, 10, 1e7, "", "fluid",
          "most explicit fluid sub-steps in one fluid advance (one or more DEM steps); a run "
          "that needs more fails with the reason instead of hanging");
  choice("fluid_scheme", &P::fluid_scheme, {"implicit", "explicit"}, "fluid",
         "fluid mass balance: implicit (one linearly implicit pressure step per fluid advance, "
         "which may span many DEM steps) or explicit (sub-steps below the stability limit, "
         "the paper's scheme)");
  real("implicit_step_ratio", &P::implicit_step_ratio, 1, 1e6, "-", "fluid",
       "implicit scheme: the longest fluid step as a multiple of the explicit stability limit "
       "(beside the limit on each pore's pressure change by deformation)");
  integer("flow_solve_steps", &P::flow_solve_steps, 0, 1000, "", "fluid",
          "implicit scheme: DEM steps between two solves of the flow between pores (multi-rate "
          "coupling); in between, pores holding only liquid follow their own volume change "
          "undrained at every step; 1 = a solve at every advance; 0 = auto: 20 where the "
          "loading is quasi-static (at least 900 elastic wave transits to 0.02 % strain, the "
          "density scaling's criterion), else 1 (the explicit scheme always solves at every "
          "advance)");
  choice("flow_between_solves", &P::flow_between_solves, {"auto", "none", "linear"}, "fluid",
         "multi-rate coupling (flow_solve_steps > 1), between two flow solves: none (each pore "
         "holding only liquid follows its own volume change undrained), linear (water also "
         "flows between pores on the last solve's conductances, a linear implicit step from it); "
         "auto: none where the loading is quasi-static (the criterion of flow_solve_steps), "
         "else linear");
  real("pressure_difference_mpa", &P::pressure_difference_mpa, 1e-6, 10, "MPa", "permeability",
       "pressure difference across the permeability specimen");

  // The question and the specimen: the fields a researcher sets every time, in the order
  // the forms lead with them, each with the paper's value.
  auto lead = [&](std::string_view name, int order, std::string_view paper) {
    for (auto& row : f)
      if (row.name == name) {
        row.primary = order;
        row.paper = paper;
        return;
      }
    throw std::logic_error("parameter table: no field " + std::string(name));
  };
  lead("saturation", 1, "0 (dry) to 1.0 (saturated): the series 0, 0.3, 0.5, 0.7, 1.0");
  lead("liquid_viscosity_pa_s", 2, "10.02e-4 (water, Table 1); 5.01e-4 the halved case");
  lead("strain_rate_per_s", 3, "0.01 (quasi-static) and 1.0 (dynamic)");
  lead("boundary", 4, "sealed");
  lead("seed", 5, "one specimen per seed; the spread over seeds 1-3");
  lead("width_mm", 6, "50 (50 x 50 mm specimen)");
  lead("height_mm", 7, "50");
  // Where each default comes from: docs/MODEL.md's field table (porodem fields --markdown).
  auto cite = [&](std::string_view name, std::string_view source) {
    for (auto& row : f)
      if (row.name == name) {
        row.source = source;
        return;
      }
    throw std::logic_error("parameter table: no field " + std::string(name));
  };
  cite("seed", "ours");
  cite("width_mm", "paper §3, model-notes 1");
  cite("height_mm", "paper §3, model-notes 1");
  cite("d_min_mm", "paper §3, model-notes 1");
  cite("d_max_mm", "paper §3, model-notes 1");
  cite("porosity", "Table 1 (p = 5 %), model-notes 1");
  cite("notch_depth_mm",
       "model-notes 1; used when notch_particles is 0 (setting it alone sets notch_particles to 0)");
  cite("notch_height_mm", "model-notes 1 (\"one particle row high\", read as d50 = 1.4 mm: ours)");
  cite("thickness_mm", "paper §3, model-notes 1; 0 = d50 = 1.4 mm");
  cite("notch_particles",
       "chosen from the crack pattern by a rule fixed first (section 2, \"The default notch\"); 0 = set by notch_depth_mm");
  cite("initial_state", "model-notes 1 (decided by measurement: section 2, \"Initial state\")");
  cite("bonding_stress_mpa", "calibrated (section 2, \"Initial state\")");
  cite("relaxation_damping", "ours (moves only how fast the field relaxes)");
  cite("relaxation_kinetic_fraction", "ours (tested: 1e-5 moves f_t < 1 %)");
  cite("relaxation_max_steps", "ours");
  cite("contact_modulus_gpa", "Table 1 (E_c, A3)");
  cite("contact_poisson_ratio", "Table 1 (nu_c, A3)");
  cite("cohesion_mpa", "Table 1 (C, A6)");
  cite("contact_tensile_strength_mpa", "Table 1 (T, A6)");
  cite("friction_angle_deg", "Table 1 (mu_c, A4, A5)");
  cite("density_kg_m3", "Table 1 (rho)");
  cite("damping", "Table 1 (alpha_d, A7)");
  cite("density_scaling", "ours (section 3, \"Density scaling\")");
  cite("test", "tension: the paper's test; compression: the companion papers' (section 4a)");
  cite("platen_friction", "ours: 0 = frictionless platens; compression only (section 4a)");
  cite("strain_rate_per_s", "paper §3 (0.01 quasi-static, 1.0 dynamic)");
  cite("max_strain_percent", "ours (2.5 x the paper's peak strain)");
  cite("stop_stress_fraction", "ours");
  cite("time_step_safety", "ours (model-notes 2 asks for \"a safety factor\")");
  cite("dt_cap_s", "model-notes 2 (the paper's 1e-8 s cap kept as an option, not the default); 0 = no cap");
  cite("threads", "ours");
  cite("curve_interval_strain_percent", "ours");
  cite("snapshot_interval_strain_percent", "ours");
  cite("gauge_length_mm",
       "ours (section 4, \"Strain as a lab measures it\"); 0 = H0 / 2, at most H0 - 2 d_max");
  cite("saturation", "ours: 0 = dry (the paper's wet runs use 0.3, 0.5, 0.7, 1.0: Table 1, paper §5)");
  cite("liquid_viscosity_pa_s", "Table 1 (mu_q; 5.01e-4 is the paper's \"halved\" case)");
  cite("gas_viscosity_pa_s", "Table 1 (mu_p)");
  cite("initial_pressure_mpa", "model-notes 3 (P0)");
  cite("temperature_k", "model-notes 3");
  cite("boundary", "model-notes 3");
  cite("aperture_h_inf_m", "Table 1 (B1)");
  cite("aperture_h0_m", "Table 1 (B1)");
  cite("aperture_beta", "Table 1 (B1)");
  cite("aperture_gamma", "Table 1 (B2)");
  cite("remesh_distance_mm", "ours (model-notes 3: \"a set distance\")");
  cite("fluid_time_step_safety", "ours");
  cite("min_cell_volume_fraction", "ours (tiny-pore merging, section 5.10)");
  cite("geometry_update_distance_mm", "ours (section 5.11)");
  cite("liquid_eos",
       "model-notes 3 (Peng-Robinson with the Peneloux shift, B10-B17, section 5.8); tait as an option (section 5.8b)");
  cite("cavitation",
       "model-notes 3 (revised: \"water vapor or moist air\", the paper's feature 6); off = the paper's text (section 5.8a)");
  cite("cavitation_pressure_mpa",
       "model-notes 3: unset = the saturation vapour pressure at temperature_k (section 5.8a)");
  cite("max_fluid_sub_steps", "ours (a bound, so that no advance hangs)");
  cite("fluid_scheme", "ours (section 5.12a; explicit is the paper's scheme)");
  cite("implicit_step_ratio", "ours (section 5.12a)");
  cite("flow_solve_steps", "ours (section 5.12b; 0 = auto)");
  cite("flow_between_solves", "ours (section 5.12c; auto = none quasi-static, else linear)");
  cite("pressure_difference_mpa", "ours");
  for (const auto& row : f)
    if (row.source.empty()) throw std::logic_error("parameter table: field " + std::string(row.name) + " has no source");
  return f;
}

std::vector<ParameterPreset> build_presets() {
  using nlohmann::json;
  return {
      {"dry_quasi_static", "Dry, quasi-static",
       "the paper's dry specimen at 0.01 1/s (Figs. 2-6)",
       json{{"saturation", 0.0}, {"strain_rate_per_s", 0.01}}, json::object()},
      {"saturated_dynamic", "Saturated, dynamic",
       "fully saturated (alpha_q 1), sealed, at 1.0 1/s (Figs. 11-18)",
       json{{"saturation", 1.0}, {"strain_rate_per_s", 1.0}, {"boundary", "sealed"}}, json::object()},
      {"saturation_series", "Saturation series",
       "alpha_q 0, 0.3, 0.5, 0.7 and 1.0 at 1.0 1/s over seeds 1-3 (Figs. 9 and 10)",
       json{{"strain_rate_per_s", 1.0}},
       json{{"saturation", {0.0, 0.3, 0.5, 0.7, 1.0}}, {"seed", {1, 2, 3}}}},
  };
}

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string range_text(const FieldSpec& f) {
  if (!f.choices.empty()) {
    std::string s = "one of";
    for (auto c : f.choices) s += std::string(" \"") + std::string(c) + "\"";
    return s;
  }
  std::string unit = (f.unit.empty() || f.unit == "-") ? "" : " " + std::string(f.unit);
  return "a " + std::string(std::holds_alternative<std::int64_t P::*>(f.member) ? "whole " : "") +
         "number in [" + format_number(f.min) + ", " + format_number(f.max) + "]" + unit +
         (f.nullable ? " or null" : "") +
         (f.keyword.empty() ? "" : " or \"" + std::string(f.keyword) + "\"");
}

using Code = ParameterError::Code;

[[noreturn]] void fail(Code code, const FieldSpec& f, const std::string& shown,
                       const std::string& got) {
  throw ParameterError(code, shown, shown + " must be " + range_text(f) + ", got " + got);
}

void set_number(Parameters& p, const FieldSpec& f, double v, const std::string& shown,
                const std::string& got) {
  if (!std::isfinite(v) || v < f.min || v > f.max) fail(Code::out_of_range, f, shown, got);
  if (auto m = std::get_if<double P::*>(&f.member)) {
    p.*(*m) = v;
  } else if (auto mi = std::get_if<std::int64_t P::*>(&f.member)) {
    if (std::floor(v) != v) fail(Code::out_of_range, f, shown, got);
    p.*(*mi) = static_cast<std::int64_t>(v);
  }
  // A notch is given either by its depth or by its particle count: naming a depth asks for
  // the depth notch, so scripts that set notch_depth_mm keep their notch whatever the
  // default count (a notch_particles given beside it is applied after it and wins).
  if (f.name == "notch_depth_mm") p.notch_particles = 0;
}

const FieldSpec& require_field(std::string_view name, const std::string& shown) {
  const FieldSpec* f = find_field(name);
  if (!f) {
    throw ParameterError(Code::unknown_field, shown,
                         "unknown parameter \"" + shown +
                             "\" (`porodem run --help` or GET /api/v1/parameters lists them)");
  }
  return *f;
}

}  // namespace

const std::vector<FieldSpec>& parameter_fields() {
  static const std::vector<FieldSpec> fields = build_fields();
  return fields;
}

const std::vector<ParameterPreset>& parameter_presets() {
  static const std::vector<ParameterPreset> presets = build_presets();
  return presets;
}

const FieldSpec* find_field(std::string_view name) {
  for (const auto& f : parameter_fields())
    if (f.name == name) return &f;
  return nullptr;
}

nlohmann::json field_value(const Parameters& p, const FieldSpec& f) {
  nlohmann::json j;
  std::visit([&](auto m) { j = p.*m; }, f.member);
  if (j.is_number() && std::isnan(j.get<double>())) {
    if (!f.keyword.empty()) return std::string(f.keyword);
    if (f.nullable) return nullptr;
  }
  return j;
}

void set_field(Parameters& p, std::string_view name, const nlohmann::json& value,
               std::string_view shown_as) {
  const std::string shown(shown_as.empty() ? name : shown_as);
  const FieldSpec& f = require_field(name, shown);
  if ((f.nullable && value.is_null()) ||
      (!f.keyword.empty() && value.is_string() && value.get<std::string>() == f.keyword)) {
    p.*std::get<double P::*>(f.member) = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  const auto string_member = std::get_if<std::string P::*>(&f.member);
  const bool type_ok = string_member ? value.is_string() : value.is_number() && !value.is_boolean();
  if (!type_ok)
    throw ParameterError(Code::wrong_type, shown,
                         shown + " must be a " +
                             (string_member        ? std::string("string")
                              : f.nullable         ? std::string("number or null")
                              : !f.keyword.empty() ? "number or \"" + std::string(f.keyword) + "\""
                                                   : std::string("number")) +
                             ", got " + value.dump());
  if (string_member) {
    const auto s = value.get<std::string>();
    for (auto c : f.choices)
      if (c == s) {
        p.*(*string_member) = s;
        return;
      }
    fail(Code::out_of_range, f, shown, value.dump());
  }
  set_number(p, f, value.get<double>(), shown, value.dump());
}

void set_field_from_string(Parameters& p, std::string_view name, std::string_view text) {
  const std::string shown(name);
  const FieldSpec& f = require_field(name, shown);
  if (std::holds_alternative<std::string P::*>(f.member)) {
    set_field(p, name, nlohmann::json(std::string(text)));
    return;
  }
  if (f.nullable && text == "null") {
    set_field(p, name, nullptr);
    return;
  }
  if (!f.keyword.empty() && text == f.keyword) {
    set_field(p, name, nlohmann::json(std::string(text)));
    return;
  }
  double v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end) fail(Code::wrong_type, f, shown, "\"" + std::string(text) + "\"");
  set_number(p, f, v, shown, std::string(text));
}

void set_fields(Parameters& p, const nlohmann::json& fields, std::string_view field_prefix) {
  if (!fields.is_object()) {
    const std::string whole(field_prefix.substr(0, field_prefix.empty() ? 0 : field_prefix.size() - 1));
    throw ParameterError(Code::wrong_type, whole,
                         "parameters must be a JSON object, got " + fields.dump().substr(0, 60));
  }
  for (const auto& [key, value] : fields.items())
    if (key != "notch_particles") set_field(p, key, value, std::string(field_prefix) + key);
  // After notch_depth_mm, which resets it (set_number).
  if (fields.contains("notch_particles"))
    set_field(p, "notch_particles", fields["notch_particles"], std::string(field_prefix) + "notch_particles");
}

Parameters parameters_from_json(const nlohmann::json& fields, std::string_view field_prefix) {
  Parameters p;
  set_fields(p, fields, field_prefix);
  try {
    validate(p);
  } catch (const ParameterError& e) {
    if (field_prefix.empty() || e.field().empty()) throw;
    throw ParameterError(e.code(), std::string(field_prefix) + e.field(), e.what());
  }
  return p;
}

nlohmann::json to_json(const Parameters& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& f : parameter_fields()) {
    j[std::string(f.name)] = field_value(p, f);
  }
  return j;
}

nlohmann::json resumable_inputs(const Parameters& p) {
  nlohmann::json j = to_json(p);
  j.erase("max_strain_percent");
  j.erase("stop_stress_fraction");
  return j;
}

std::string differing_input(const nlohmann::json& stored, const Parameters& p) {
  const nlohmann::json expected = resumable_inputs(p);
  if (stored == expected) return "";
  for (const auto& [k, v] : expected.items())
    if (!stored.is_object() || !stored.contains(k) || stored[k] != v) return k;
  return "?";  // the same fields and values, and more besides
}

double estimated_particle_count(const Parameters& p) {
  const double d_mean = 0.5 * (p.d_min_mm + p.d_max_mm);
  // Overlapping packing at a few % void fraction holds about 1.2 disks' area per unit area.
  return 1.2 * p.width_mm * p.height_mm / (std::numbers::pi * 0.25 * d_mean * d_mean);
}

double estimated_time_step(const Parameters& p) {
  const ModelParameters m = to_model(p);
  return dem_time_step(particle_mass(m.contact.density, 0.5e-3 * p.d_min_mm), 0.5e-3 * p.d_max_mm,
                       m.contact.modulus, m.loading.time_step_safety, m.loading.dt_cap);
}

void validate(const Parameters& p) {
  if (p.d_min_mm > p.d_max_mm)
    throw ParameterError(Code::invalid_value, "d_min_mm", "d_min_mm must not exceed d_max_mm (" +
                                         format_number(p.d_max_mm) + "), got " +
                                         format_number(p.d_min_mm));
  const double size = std::min(p.width_mm, p.height_mm);
  if (p.d_max_mm * 4 > size)
    throw ParameterError(Code::invalid_value, "d_max_mm", "d_max_mm must be at most a quarter of the smaller specimen "
                                     "side (" + format_number(size / 4) + " mm), got " +
                                         format_number(p.d_max_mm));
  if (2 * p.notch_depth_mm >= p.width_mm)
    throw ParameterError(Code::invalid_value, "notch_depth_mm", "notch_depth_mm must be below half the width (" +
                                               format_number(p.width_mm / 2) + " mm), got " +
                                               format_number(p.notch_depth_mm));
  if (p.gauge_length_mm > 0 && p.gauge_length_mm > p.height_mm - 2 * p.d_max_mm)
    throw ParameterError(Code::invalid_value, "gauge_length_mm",
                         "gauge_length_mm must leave a largest particle between each gauge line and "
                         "the boundary row (at most height_mm - 2 d_max_mm = " +
                             format_number(p.height_mm - 2 * p.d_max_mm) + " mm), got " +
                             format_number(p.gauge_length_mm));
  if (p.test != "compression" && p.platen_friction > 0)
    throw ParameterError(Code::invalid_value, "platen_friction",
                         "platen_friction applies only with test \"compression\", got " +
                             format_number(p.platen_friction) + " with \"" + p.test + "\"");
  if (p.initial_state == "stress_free" && p.bonding_stress_mpa > 0)
    throw ParameterError(Code::invalid_value, "bonding_stress_mpa",
                         "bonding_stress_mpa applies only with initial_state \"residual\", got " +
                             format_number(p.bonding_stress_mpa) + " with \"stress_free\"");
  const double n = estimated_particle_count(p);
  if (n > kMaxParticlesPerJob)
    throw ParameterError(Code::too_many_particles, "width_mm", "specimen too large: about " + format_number(std::round(n)) +
                                         " particles, the limit is " +
                                         format_number(kMaxParticlesPerJob) +
                                         " (reduce width_mm/height_mm or raise d_min_mm)");
  if (p.cavitation == "on" && p.saturation > 0) {
    const double p_cav =
        cavitation_pressure(p.temperature_k, p.cavitation_pressure_mpa * 1e6) * 1e-6;
    if (!(p.initial_pressure_mpa > p_cav))
      throw ParameterError(Code::invalid_value, "initial_pressure_mpa",
                           "initial_pressure_mpa must be above the cavitation pressure (" +
                               format_number(p_cav) + " MPa) when cavitation is on, got " +
                               format_number(p.initial_pressure_mpa));
  }
  if (p.aperture_h_inf_m > p.aperture_h0_m)
    throw ParameterError(Code::invalid_value, "aperture_h_inf_m", "aperture_h_inf_m must not exceed aperture_h0_m (" +
                                                 format_number(p.aperture_h0_m) + "), got " +
                                                 format_number(p.aperture_h_inf_m));
}

nlohmann::json parameters_schema() {
  nlohmann::json props = nlohmann::json::object();
  const Parameters defaults;
  for (const auto& f : parameter_fields()) {
    nlohmann::json s;
    s["description"] = std::string(f.description) +
                       (f.unit.empty() || f.unit == "-" ? "" : " [" + std::string(f.unit) + "]");
    s["default"] = field_value(defaults, f);
    if (f.nullable) {
      s["nullable"] = true;
      s["description"] = s["description"].get<std::string>() + "; null: " + std::string(f.unset);
    }
    if (!f.choices.empty()) {
      s["type"] = "string";
      for (auto c : f.choices) s["enum"].push_back(std::string(c));
    } else {
      s["type"] = std::holds_alternative<std::int64_t P::*>(f.member) ? "integer" : "number";
      s["minimum"] = f.min;
      s["maximum"] = f.max;
    }
    if (!f.keyword.empty()) {
      // A number in range, or the keyword.
      nlohmann::json number = {{"type", s["type"]}, {"minimum", f.min}, {"maximum", f.max}};
      nlohmann::json word = {{"type", "string"}, {"enum", {std::string(f.keyword)}}};
      s.erase("type");
      s.erase("minimum");
      s.erase("maximum");
      s["anyOf"] = {number, word};
    }
    s["x-unit"] = std::string(f.unit);
    s["x-group"] = std::string(f.group);
    props[std::string(f.name)] = s;
  }
  return {{"type", "object"}, {"additionalProperties", false}, {"properties", props}};
}

ModelParameters to_model(const Parameters& p) {
  validate(p);
  ModelParameters m;
  auto& s = m.specimen;
  s.width = p.width_mm * 1e-3;
  s.height = p.height_mm * 1e-3;
  s.d_min = p.d_min_mm * 1e-3;
  s.d_max = p.d_max_mm * 1e-3;
  s.porosity = p.porosity;
  s.seed = static_cast<std::uint64_t>(p.seed);
  s.notch_depth = p.notch_depth_mm * 1e-3;
  s.notch_height = p.notch_height_mm * 1e-3;
  s.notch_particles = static_cast<int>(p.notch_particles);
  s.thickness = (p.thickness_mm > 0 ? p.thickness_mm : 0.5 * (p.d_min_mm + p.d_max_mm)) * 1e-3;

  auto& is = m.initial_state;
  is.kind = p.initial_state == "residual" ? InitialStateKind::residual : InitialStateKind::stress_free;
  is.bonding_stress = p.bonding_stress_mpa * 1e6;
  is.relaxation_damping = p.relaxation_damping;
  is.kinetic_fraction = p.relaxation_kinetic_fraction;
  is.max_steps = p.relaxation_max_steps;

  auto& c = m.contact;
  c.modulus = p.contact_modulus_gpa * 1e9;
  c.poisson_ratio = p.contact_poisson_ratio;
  c.cohesion = p.cohesion_mpa * 1e6;
  c.tensile_strength = p.contact_tensile_strength_mpa * 1e6;
  c.friction_angle = p.friction_angle_deg * std::numbers::pi / 180.0;
  // Mass scaling multiplies the density the DEM sees (mass, inertia and with them dt).
  const double scaling =
      std::isnan(p.density_scaling)
          ? auto_density_scaling(p.strain_rate_per_s, p.height_mm * 1e-3, p.contact_modulus_gpa * 1e9, p.density_kg_m3)
          : p.density_scaling;
  c.density = p.density_kg_m3 * scaling;
  c.density_scaling = scaling;
  c.damping = p.damping;

  auto& l = m.loading;
  l.test = p.test == "compression" ? LoadingTest::compression : LoadingTest::tension;
  l.platen_friction = p.platen_friction;
  l.strain_rate = p.strain_rate_per_s;
  l.max_strain = p.max_strain_percent * 1e-2;
  l.stop_stress_fraction = p.stop_stress_fraction;
  l.time_step_safety = p.time_step_safety;
  l.dt_cap = p.dt_cap_s;
  l.curve_interval_strain = p.curve_interval_strain_percent * 1e-2;
  l.snapshot_interval_strain = p.snapshot_interval_strain_percent * 1e-2;
  l.gauge_length = (p.gauge_length_mm > 0 ? p.gauge_length_mm : 0.5 * p.height_mm) * 1e-3;
  l.threads = static_cast<int>(p.threads);

  auto& fl = m.fluid;
  fl.enabled = p.saturation > 0.0;
  fl.saturation = p.saturation;
  fl.liquid_viscosity = p.liquid_viscosity_pa_s;
  fl.gas_viscosity = p.gas_viscosity_pa_s;
  fl.initial_pressure = p.initial_pressure_mpa * 1e6;
  fl.temperature = p.temperature_k;
  fl.boundary = p.boundary == "drained" ? FluidBoundary::drained : FluidBoundary::sealed;
  fl.h_inf = p.aperture_h_inf_m;
  fl.h0 = p.aperture_h0_m;
  fl.beta = p.aperture_beta;
  fl.gamma = p.aperture_gamma;
  fl.remesh_distance = p.remesh_distance_mm * 1e-3;
  fl.time_step_safety = p.fluid_time_step_safety;
  fl.pressure_difference = p.pressure_difference_mpa * 1e6;
  fl.min_cell_volume_fraction = p.min_cell_volume_fraction;
  fl.geometry_update_distance = p.geometry_update_distance_mm * 1e-3;
  fl.max_sub_steps = p.max_fluid_sub_steps;
  fl.liquid_eos = p.liquid_eos == "tait" ? LiquidEosKind::tait : LiquidEosKind::peng_robinson;
  fl.cavitation = p.cavitation == "on";
  fl.scheme = p.fluid_scheme == "explicit" ? FluidScheme::explicit_euler : FluidScheme::implicit_euler;
  fl.implicit_step_ratio = p.implicit_step_ratio;
  fl.flow_solve_steps = p.flow_solve_steps > 0
                            ? p.flow_solve_steps
                            : auto_flow_solve_steps(p.strain_rate_per_s, p.height_mm * 1e-3,
                                                    p.contact_modulus_gpa * 1e9, p.density_kg_m3);
  const bool quasi_static =
      quasi_static_loading(p.strain_rate_per_s, p.height_mm * 1e-3, p.contact_modulus_gpa * 1e9, p.density_kg_m3);
  fl.between_solves = p.flow_between_solves == "linear" || (p.flow_between_solves == "auto" && !quasi_static)
                          ? BetweenSolves::linear_flow
                          : BetweenSolves::undrained;
  fl.cavitation_pressure = p.cavitation_pressure_mpa * 1e6;  // NaN stays NaN
  return m;
}

}  // namespace porodem
