// `porodem permeability`: Darcy permeability of a rigid specimen (paper section 3).
// `porodem eos`: Peng-Robinson density, molar volume and bulk modulus of water or gas, from
// the solver's own equation of state (solver/flow/peng_robinson), and of water vapour on the
// saturation line (solver/flow/water_vapour) where pore water cavitates.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/parameter_flags.hpp"
#include "flow/peng_robinson.hpp"
#include "flow/water_vapour.hpp"
#include "simulation.hpp"

namespace porodem::cli {
namespace {

const char* kPermeabilityUsage = R"(usage: porodem permeability [--params FILE.json] [--FIELD VALUE ...] [--json]

Darcy permeability of a rigid, liquid-saturated specimen (paper section 3): the pores along
the left side held at P0 + pressure_difference_mpa, those along the right side at P0, top
and bottom sealed; the pore fluid model runs to a steady flux and
kappa = Q mu_q L / (A dP). The specimen is generated from the specimen fields (the paper's
calibration uses --width_mm 10 --height_mm 10 and reports 4.0e-16 m2).
  --json               print the result as one JSON object on stdout

Parameter fields (specimen, fluid and permeability groups are used):)";

const char* kEosUsage = R"(usage: porodem eos --fluid water|gas --pressure-mpa P --temperature-k T [--json]
       porodem eos --fluid vapour --temperature-k T [--pressure-mpa P] [--json]

Peng-Robinson equation of state with the Peneloux shift (B10-B17, B21, B22), the same code
the pore fluid uses: water on its liquid branch, gas (air) on its supercritical branch,
water vapour (what cavitating pore water turns into) on the vapour branch of water.
Prints density_kg_m3, molar_volume_m3_kmol and bulk_modulus_pa (K = rho dP/drho); for
vapour also saturation_pressure_pa, p_sat(T) of the Wagner-Pruss saturation line (IAPWS),
the pressure at which pore water cavitates.
  --fluid water|gas|vapour  the phase
  --pressure-mpa P          pressure in MPa, in [1e-06, 1000]; for vapour optional, the
                            vapour is taken at p_sat(T) without it
  --temperature-k T         temperature in K, in [150, 1000]; for vapour in (0, 647.096),
                            below the critical point of water
  --json                    print one JSON object on stdout
)";

std::string number_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// The flag's value when it is a finite number from `lo` to `hi`; `open` leaves out the ends
// (the saturation line has none: p_sat is not defined at 0 K nor at the critical point).
double number_flag(const ParsedFlags& f, const std::string& name, double lo, double hi,
                   const char* unit, bool open = false) {
  const auto text = f.option(name);
  const std::string range = "a number in " + std::string(open ? "(" : "[") + number_text(lo) +
                            ", " + number_text(hi) + (open ? ")" : "]") + " " + unit;
  if (!text) throw UsageError("--" + name + " is required: " + range + " (see --help)");
  double v = 0;
  std::size_t used = 0;
  try {
    v = std::stod(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const bool inside = open ? v > lo && v < hi : v >= lo && v <= hi;
  if (used != text->size() || !std::isfinite(v) || !inside)
    throw UsageError("--" + name + " must be " + range + ", got \"" + *text + "\"");
  return v;
}

// The state `porodem eos` reports.
struct EosState {
  double pressure = 0, temperature = 0, density = 0, molar_volume = 0, bulk_modulus = 0;
  double saturation_pressure = 0;  // vapour only [Pa]
};

// Density from pressure on `branch`, and what follows from it. A pressure the branch does
// not reach is the user's to change; `pressure_named` says which pressure that was.
EosState on_branch(const FluidComponent& component, EosBranch branch, double p, double t,
                   const std::string& phase, const std::string& pressure_named) {
  const PengRobinson eos(component, t, branch);
  EosState s;
  s.pressure = p;
  s.temperature = t;
  try {
    s.density = eos.density(p);
  } catch (const std::domain_error&) {
    throw UsageError(pressure_named + " is outside the " + phase +
                     " branch of the equation of state at " + number_text(t) + " K");
  }
  s.molar_volume = eos.molar_volume(s.density);
  s.bulk_modulus = eos.bulk_modulus(s.density);
  return s;
}

// Water vapour: the phase cavitation opens in a pore whose water falls to p_sat(T). Taken at
// p_sat unless --pressure-mpa names another pressure (below p_sat the vapour is
// undersaturated; above it metastable, as far as the vapour branch reaches). p_sat is only
// defined below the critical point, hence the open temperature interval.
EosState vapour_state(const ParsedFlags& f) {
  const double t = number_flag(f, "temperature-k", 0, kWater.critical_temperature, "K", true);
  const double p_sat = saturation_pressure(t);
  EosState s;
  if (f.option("pressure-mpa")) {
    const double p_mpa = number_flag(f, "pressure-mpa", 1e-6, 1000, "MPa");
    s = on_branch(kWater, EosBranch::vapour, p_mpa * 1e6, t, "vapour",
                  "--pressure-mpa " + number_text(p_mpa));
  } else {
    // Far below the triple point p_sat underflows to 0 Pa: there is no vapour to speak of.
    if (!(p_sat > 0))
      throw UsageError("the saturation pressure of water at " + number_text(t) +
                       " K is below the smallest number representable (p_sat = 0 Pa): "
                       "give a higher --temperature-k, or a --pressure-mpa");
    s = on_branch(kWater, EosBranch::vapour, p_sat, t, "vapour",
                  "the saturation pressure " + number_text(p_sat) + " Pa");
  }
  s.saturation_pressure = p_sat;
  return s;
}

}  // namespace

int permeability_command(const Args& args) {
  return guarded("permeability", [&] {
    const ParsedFlags f = parse_flags(args, {}, {"json"});
    if (f.help) {
      std::cout << kPermeabilityUsage << parameter_help();
      return 0;
    }
    const nlohmann::json r = run_permeability_test(f.params, RunControl{});
    if (f.has("json")) {
      std::cout << r.dump() << "\n";
    } else {
      std::cout << "permeability_m2 " << number_text(r.at("permeability_m2").get<double>())
                << "   (paper: 4.0e-16 m2)\n"
                << "flux_m3_s " << number_text(r.at("flux_m3_s").get<double>()) << "\n"
                << "pressure_difference_pa " << number_text(r.at("pressure_difference_pa").get<double>()) << "\n"
                << "particles " << r.at("particles") << "  pores " << r.at("pores") << "  channels "
                << r.at("channels") << "  steps " << r.at("steps") << "\n"
                << "converged " << (r.at("converged").get<bool>() ? "yes" : "no") << "  wall_s "
                << number_text(r.at("wall_s").get<double>()) << "\n";
    }
    return r.at("converged").get<bool>() ? 0 : 1;
  });
}

int eos_command(const Args& args) {
  return guarded("eos", [&] {
    const ParsedFlags f = parse_flags(args, {"fluid", "pressure-mpa", "temperature-k"}, {"json"});
    if (f.help) {
      std::cout << kEosUsage;
      return 0;
    }
    const auto fluid = f.option("fluid");
    const char* choices = "one of \"water\" \"gas\" \"vapour\"";
    if (!fluid) throw UsageError(std::string("--fluid is required: ") + choices + " (see --help)");
    if (*fluid != "water" && *fluid != "gas" && *fluid != "vapour")
      throw UsageError(std::string("--fluid must be ") + choices + ", got \"" + *fluid + "\"");
    const bool vapour = *fluid == "vapour";
    EosState s;
    if (vapour) {
      s = vapour_state(f);
    } else {
      const double p_mpa = number_flag(f, "pressure-mpa", 1e-6, 1000, "MPa");
      const double t = number_flag(f, "temperature-k", 150, 1000, "K");
      const bool water = *fluid == "water";
      s = on_branch(water ? kWater : kAir, water ? EosBranch::liquid : EosBranch::vapour,
                    p_mpa * 1e6, t, water ? "liquid" : "gas",
                    "--pressure-mpa " + number_text(p_mpa));
    }
    if (f.has("json")) {
      nlohmann::json j = {{"fluid", *fluid},
                          {"pressure_pa", s.pressure},
                          {"temperature_k", s.temperature},
                          {"density_kg_m3", s.density},
                          {"molar_volume_m3_kmol", s.molar_volume},
                          {"bulk_modulus_pa", s.bulk_modulus}};
      if (vapour) j["saturation_pressure_pa"] = s.saturation_pressure;
      std::cout << j.dump() << "\n";
    } else {
      if (vapour)
        std::cout << "saturation_pressure_pa " << number_text(s.saturation_pressure) << "\n";
      std::cout << "density_kg_m3 " << number_text(s.density) << "\n"
                << "molar_volume_m3_kmol " << number_text(s.molar_volume) << "\n"
                << "bulk_modulus_pa " << number_text(s.bulk_modulus) << "\n";
    }
    return 0;
  });
}

}  // namespace porodem::cli
