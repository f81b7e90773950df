// `porodem permeability`: Darcy permeability of a rigid specimen (paper section 3).
// `porodem eos`: Peng-Robinson density, molar volume and bulk modulus of water or gas, from
// the solver's own equation of state (solver/flow/peng_robinson).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/parameter_flags.hpp"
#include "flow/peng_robinson.hpp"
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

Peng-Robinson equation of state with the Peneloux shift (B10-B17, B21, B22), the same code
the pore fluid uses: water on its liquid branch, gas (air) on its supercritical branch.
Prints density_kg_m3, molar_volume_m3_kmol and bulk_modulus_pa (K = rho dP/drho).
  --fluid water|gas      the phase
  --pressure-mpa P       pressure in MPa, in [1e-06, 1000]
  --temperature-k T      temperature in K, in [150, 1000]
  --json                 print one JSON object on stdout
)";

std::string number_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

double number_flag(const ParsedFlags& f, const std::string& name, double lo, double hi,
                   const char* unit) {
  const auto text = f.option(name);
  const std::string range = "a number in [" + number_text(lo) + ", " + number_text(hi) + "] " + unit;
  if (!text) throw UsageError("--" + name + " is required: " + range + " (see --help)");
  double v = 0;
  std::size_t used = 0;
  try {
    v = std::stod(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text->size() || !std::isfinite(v) || v < lo || v > hi)
    throw UsageError("--" + name + " must be " + range + ", got \"" + *text + "\"");
  return v;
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
    if (!fluid) throw UsageError("--fluid is required: one of \"water\" \"gas\" (see --help)");
    if (*fluid != "water" && *fluid != "gas")
      throw UsageError("--fluid must be one of \"water\" \"gas\", got \"" + *fluid + "\"");
    const double p_mpa = number_flag(f, "pressure-mpa", 1e-6, 1000, "MPa");
    const double t_k = number_flag(f, "temperature-k", 150, 1000, "K");
    const bool water = *fluid == "water";
    const PengRobinson eos(water ? kWater : kAir, t_k, water ? EosBranch::liquid : EosBranch::vapour);
    double rho = 0;
    try {
      rho = eos.density(p_mpa * 1e6);
    } catch (const std::domain_error&) {
      throw UsageError("--pressure-mpa " + number_text(p_mpa) + " is outside the " +
                       (water ? "liquid" : "gas") + " branch of the equation of state at " +
                       number_text(t_k) + " K");
    }
    const double v = eos.molar_volume(rho), k = eos.bulk_modulus(rho);
    if (f.has("json")) {
      const nlohmann::json j = {{"fluid", *fluid},           {"pressure_pa", p_mpa * 1e6},
                                {"temperature_k", t_k},      {"density_kg_m3", rho},
                                {"molar_volume_m3_kmol", v}, {"bulk_modulus_pa", k}};
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "density_kg_m3 " << number_text(rho) << "\n"
                << "molar_volume_m3_kmol " << number_text(v) << "\n"
                << "bulk_modulus_pa " << number_text(k) << "\n";
    }
    return 0;
  });
}

}  // namespace porodem::cli
