// Boundary conditions of the uniaxial compression test (issue 22; the same rows as the
// tension test, model-notes 1): bottom row vy = 0, the bottom-middle particle also held in
// x, top row vy = -v_top (toward the bottom), sides free. The end rows are free in x: the
// platens are frictionless unless platen_friction.hpp adds Coulomb friction to them.
#pragma once

#include "tension_boundary.hpp"

namespace porodem {

// Sets the prescribed velocity components from the specimen's roles, the top row moving
// down at v_top [m/s] (> 0); returns the two end rows.
EndRows apply_compression_boundary(ParticleState& p, const Specimen& specimen, double v_top);

}  // namespace porodem
