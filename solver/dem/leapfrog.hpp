// Time integration (model-notes 2): gather of the interaction forces per particle, then the
// leap-frog (velocity Verlet) update of x, y and the spin about z:
//   v(t + dt/2) = v(t - dt/2) + F_damp(t) / m dt,   x(t + dt) = x(t) + v(t + dt/2) dt
// (the same for the spin with the torque and I). F_damp is Cundall's damping (A7) per
// component. A prescribed component (fix_x / fix_y) keeps its velocity and ignores forces.
#pragma once

#include "dem/interactions.hpp"
#include "dem/particle_state.hpp"

namespace porodem {

// fx, fy, torque of every particle = sum of its interactions in CSR order (fixed order,
// independent of the thread count). Overwrites the previous values.
void gather_forces(const Interactions& c, ParticleState& p, int threads);

// One leap-frog step with damping factor alpha [-]. Returns the largest squared
// displacement of a particle since its last contact-list build [m^2].
double leapfrog_step(ParticleState& p, double dt, double alpha, int threads);

}  // namespace porodem
