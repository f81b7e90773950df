// A virtual lateral gauge (issue 22, compression): the specimen's width change read off a
// set of particles chosen at t = 0, as the least-squares slope of their horizontal
// displacement over their initial abscissa,
//   eps_x = sum (x0_i - mean x0) (x_i - x0_i) / sum (x0_i - mean x0)^2            [-]
// expansion positive (a uniform stretch x = x0 (1 + eps) reads exactly eps; a rigid shift or
// a rotation-free sway reads 0). Two gauges: over the gauged middle (the particles whose
// centre lies within gauge_length / 2 of mid-height, end rows excluded), which gives
// Poisson's ratio and the volumetric strain; and at the end rows (every particle of the top
// and bottom rows), which beside the middle's gives the barrel shape of a run between rough
// platens. A fit over every particle of the band rather than the two edge columns: a
// specimen a few particles wide has edge columns of one or two particles.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace porodem {

struct LateralGauge {
  std::vector<std::int32_t> set;  // particle indices
  std::vector<double> x0;         // their centres at t = 0 [m]
  double mean_x0 = 0, sxx = 0;    // mean x0 [m], sum (x0 - mean)^2 [m2]
  bool valid() const { return set.size() >= 2 && sxx > 0; }
};

// x, y at t = 0 [m]; role: the specimen's roles (1 bottom, 2 top, 3 fixed); H0 and the
// gauge length L [m]. `ends`: the end-row gauge instead of the middle one.
LateralGauge place_lateral_gauge(const double* x, const double* y, const std::uint8_t* role,
                                 std::size_t n, double height, double gauge_length, bool ends);

// eps_x for the current centres x [m]; 0 when the gauge holds fewer than two particles.
double lateral_strain(const LateralGauge& g, const double* x);

}  // namespace porodem
