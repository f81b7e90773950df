// The permeability test (paper section 3): a rigid specimen generated from the parameters
// (width_mm x height_mm; the paper's calibration is 10 x 10 mm), Darcy permeability of the
// liquid-saturated pore network (flow/darcy_permeability.hpp).
#include <nlohmann/json.hpp>

#include "dem/dem_model.hpp"
#include "flow/darcy_permeability.hpp"
#include "model_parameters.hpp"
#include "parameters.hpp"
#include "simulation.hpp"
#include "specimen/initial_state.hpp"
#include "specimen/specimen.hpp"

namespace porodem {

nlohmann::json run_permeability_test(const Parameters& params, const RunControl& control) {
  const ModelParameters m = to_model(params);
  SpecimenReport report;
  Specimen s = generate_specimen(m.specimen, &report);
  // The specimen's initial state reaches B1 through its contact forces (rigid: the
  // particles stay where the initial state left them).
  const double dt = specimen_time_step(s, m);
  InitialStateReport initial =
      bond_specimen(s, m.initial_state, m.contact, dt, m.loading.threads, control);
  DemModel dem(s, s.bonds, m.contact, m.loading.threads);
  dem.compute_forces(dt);
  describe_initial_state(dem, s, m.specimen.thickness, initial);
  const Interactions& it = dem.interactions();
  const InteractionView interactions{it.size(), it.a.data(), it.b.data(), it.fn.data(),
                                     it.state.data(), it.version};
  const auto r = darcy_permeability(s.x, s.y, s.radius, s.width, s.height, m.specimen.thickness,
                                    m.fluid, control, {}, interactions);
  return {{"permeability_m2", r.permeability},
          {"paper_permeability_m2", 4.0e-16},
          {"flux_m3_s", r.flux},
          {"inflow_m3_s", r.inflow},
          {"outflow_m3_s", r.outflow},
          {"pressure_difference_pa", r.pressure_difference},
          {"length_m", r.length},
          {"area_m2", r.area},
          {"particles", s.size()},
          {"void_fraction", report.void_fraction},
          {"pores", r.pores},
          {"cells", r.cells},
          {"channels", r.channels},
          {"inlet_pores", r.inlet_pores},
          {"outlet_pores", r.outlet_pores},
          {"steps", r.steps},
          {"dt_fluid_s", r.dt_fluid},
          {"simulated_time_s", r.simulated_time},
          {"converged", r.converged},
          {"initial_state", params.initial_state},
          {"initial_mean_compressive_contact_stress_mpa", initial.mean_compressive_stress * 1e-6},
          {"initial_bonds_in_tension_fraction", initial.tension_fraction},
          {"initial_relaxation_steps", initial.relaxation_steps},
          {"wall_s", r.wall_s}};
}

}  // namespace porodem
