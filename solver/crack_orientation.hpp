// The orientation of the cracks of a compression run (issue 22; docs/MODEL.md 4a, "Crack
// pattern in compression"), measured from the broken bonds:
//   crack plane of a broken bond: the line through its contact point perpendicular to the
//     bond normal n = (xB - xA) / |xB - xA| (positions at the end of the run); its
//     inclination from the horizontal  theta = atan2(|n_x|, |n_y|)  in [0, 90] deg
//     (0: a horizontal crack as in tension, 90: an axial one, along the load);
//   mean_plane_inclination: the mean theta over the broken bonds [deg];
//   macro inclination: the direction of the largest principal axis of the macro-crack's
//     break points (the eigenvector of their 2 x 2 covariance), from the horizontal, in
//     [0, 90] deg, and its elongation 1 - lambda_min / lambda_max [-] (0: a round cloud);
//   pattern: "none" (fewer than 3 breaks in the macro-crack), "axial_splitting" (macro
//     inclination >= 70 deg), "inclined_band" (20 to 70 deg), "horizontal" (below 20 deg).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace porodem {

struct CrackOrientation {
  double mean_plane_inclination_deg = 0;
  double macro_inclination_deg = 0;
  double macro_elongation = 0;
  std::string pattern = "none";
};

// x, y: particle centres at the end [m]; particle_a/b: each broken bond's particles (all
// breaks, `breaks` rows); macro_x/y: the macro-crack's break points (`macro` rows) [m].
CrackOrientation measure_crack_orientation(const double* x, const double* y,
                                           const std::int32_t* particle_a,
                                           const std::int32_t* particle_b, std::size_t breaks,
                                           const double* macro_x, const double* macro_y,
                                           std::size_t macro);

// The thresholds of `pattern` [deg].
inline constexpr double kSplittingInclinationDeg = 70.0;
inline constexpr double kBandInclinationDeg = 20.0;

}  // namespace porodem
