// The DEM time step (model-notes 2): from the stiffest particle pair and the lightest
// particle,
//   dt = safety sqrt(m_min / k_max),  k_max = Ec R_max (the largest Kn of A3, two R_max spheres)
// optionally capped at dt_cap (the paper capped at 1e-8 s). safety [-] absorbs the
// coordination (about six bonds per particle put the critical step near 0.6 sqrt(m/k)).
#pragma once

#include "dem/particle_state.hpp"

namespace porodem {

// dt_cap <= 0 means no cap. Returns seconds.
double dem_time_step(const ParticleState& p, double modulus, double safety, double dt_cap);
// The same rule from the two extremes alone, for a specimen not built yet (the step count
// estimate of a job, estimated_time_step in parameters.hpp): `lightest_mass` [kg] and the
// radius of the largest particle [m].
double dem_time_step(double lightest_mass, double largest_radius, double modulus, double safety,
                     double dt_cap);

}  // namespace porodem
