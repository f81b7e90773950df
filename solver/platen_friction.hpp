// Coulomb friction of a rough platen on the end-row particles of the compression test
// (issue 22, `platen_friction`; ours: the paper's compression runs do not describe their
// platens). The platens do not move sideways; on an end-row particle i that the platen
// presses on with the normal reaction
//   N_i = max(0, fy_i)  top row,   N_i = max(0, -fy_i)  bottom row     [N]
// (fy_i the vertical force the specimen and the fluid exert on it this step), the platen
// exerts the horizontal force
//   F_i = clamp(-(fx_i + m_i vx_i / dt), -mu_p N_i, mu_p N_i)          [N]
// i.e. the force that stops the particle's sliding within this step (stick), bounded by
// Coulomb's limit mu_p N_i (slip). fx_i: the other horizontal forces on it [N]; m_i its
// mass [kg]; vx_i its half-step velocity [m/s]; dt the DEM step [s]; mu_p = platen_friction
// [-]. mu_p = 0: frictionless platens (no force at all). Fixed-in-x particles are skipped.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/particle_state.hpp"

namespace porodem {

// Adds F_i to p.fx for every particle of `row`; up = +1 for the top row (pressed from
// below by the specimen), -1 for the bottom row. Returns the sum of the |F_i| [N].
double add_platen_friction(ParticleState& p, const std::vector<std::int32_t>& row, int up,
                           double mu_p, double dt);

}  // namespace porodem
