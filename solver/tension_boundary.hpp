// Boundary conditions of the tension test (model-notes 1): bottom row vy = 0 and free in x,
// the bottom-middle particle also held in x, top row vy = v_top and free in x, sides free.
// The compression test (compression_boundary.hpp) holds the same rows, moving the top one
// the other way: both set them through apply_end_rows.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/particle_state.hpp"
#include "specimen/specimen.hpp"

namespace porodem {

struct EndRows {
  std::vector<std::int32_t> top, bottom;  // ascending; bottom includes the fixed particle
};

// Sets the prescribed velocity components from the specimen's roles, the top row moving at
// vy_top [m/s] (> 0 up); returns the two end rows.
EndRows apply_end_rows(ParticleState& p, const Specimen& specimen, double vy_top);

// Sets the prescribed velocity components from the specimen's roles; returns the top row
// (ascending indices), whose received vertical force defines sigma_y.
std::vector<std::int32_t> apply_tension_boundary(ParticleState& p, const Specimen& specimen,
                                                 double v_top);

}  // namespace porodem
