// A virtual extensometer over the middle of the specimen (docs/MODEL.md section 4, "Strain
// as a lab measures it"): two gauge lines at mid-height +- L/2, each the set of particles
// whose centre lay within `band` of the line at t = 0. The gauge strain is
//   eps_g = (mean y of the upper set - mean y of the lower set) / (the same at t = 0) - 1  [-]
// It reads the material between the lines, not the boundary rows, so under a stress wave
// (1.0 1/s) it follows the specimen's own deformation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace porodem {

struct Extensometer {
  std::vector<std::int32_t> lower, upper;  // particle indices
  double length0 = 0;                      // mean y upper - mean y lower at t = 0 [m]
  bool valid() const { return !lower.empty() && !upper.empty() && length0 > 0; }
};

// y: particle centres at t = 0 [m]; height H0 [m]; gauge_length L [m]; band [m].
Extensometer place_extensometer(const double* y, std::size_t n, double height, double gauge_length,
                                double band);

// eps_g for the current centres y [m]; 0 when the extensometer holds no particles.
double gauge_strain(const Extensometer& g, const double* y);

}  // namespace porodem
