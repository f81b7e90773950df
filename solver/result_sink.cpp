#include "result_sink.hpp"


namespace porodem {

nlohmann::json summary_to_json(const Summary& s) {
  nlohmann::json j = {
      {"tensile_strength_mpa", s.tensile_strength * 1e-6},
      {"strain_at_peak_percent", s.strain_at_peak * 100.0},
      {"elastic_modulus_gpa", s.elastic_modulus * 1e-9},
      {"elastic_modulus_boundary_gpa", s.elastic_modulus_boundary * 1e-9},
      {"broken_fraction_at_peak", s.broken_fraction_at_peak},
      {"particles", s.particles},
      {"bonds", s.bonds},
      {"steps", s.steps},
      {"dt_s", s.dt},
      {"dt_fluid_s", s.dt_fluid},
      {"wall_s", s.wall_time},
      {"achieved_porosity", s.achieved_porosity},
      {"coordination_number", s.coordination_number},
      {"stop_reason", s.stop_reason},
      {"mean_pressure_max_mpa", s.mean_pressure_max * 1e-6},
      {"mean_pressure_min_mpa", s.mean_pressure_min * 1e-6},
      {"mean_fluid_speed_max_m_s", s.mean_fluid_speed_max},
      {"max_fluid_speed_at_peak_m_s", s.max_fluid_speed_at_peak},
      {"liquid_mass_drift_rel", s.water_mass_drift_rel},  // deprecated name (docs/API.md)
      {"gas_mass_drift_rel", s.gas_mass_drift_rel},
      {"water_mass_drift_rel", s.water_mass_drift_rel},
      {"cavitated_fraction_max", s.cavitated_fraction_max},
      {"vapour_mass_max_rel", s.vapour_mass_max_rel},
      {"remeshes", s.remeshes},
      {"wall_dem_s", s.time_dem},
      {"wall_fluid_s", s.time_fluid},
      {"wall_remesh_s", s.time_remesh},
  };
  if (s.test == "compression") {
    j.erase("tensile_strength_mpa");
    j["compressive_strength_mpa"] = s.compressive_strength * 1e-6;
    j["test"] = s.test;
  }
  for (const auto& [k, v] : s.extra.items()) j[k] = v;
  return j;
}

}  // namespace porodem
