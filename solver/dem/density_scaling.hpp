// Density (mass) scaling for slow loading (issue 20, lever 1; YADE's densityScaling, PFC's
// mass scaling). A quasi-static test needs no real inertia: multiplying every particle's
// mass and moment of inertia by f >= 1 lengthens the DEM step by sqrt(f) (time_step.hpp:
// dt ~ sqrt(m_min / k_max)) while physical time, the strain rate and every fluid time
// scale stay as they are. It is quasi-static as long as the loading stays slow against the
// specimen's own elastic waves:
//   N = (eps_ref / strain_rate) / (H0 / c),  c = sqrt(E_c / (f rho))            (transits)
// with eps_ref = 2e-4 (the paper's strain at peak, 0.02 %), H0 the height [m], E_c the contact
// modulus [Pa] and rho the density [kg/m3]. `auto` takes the largest whole f with N >= 900,
//   f = floor((N_1 / 900)^2),  N_1 = N at f = 1,
// bounded to [1, kMaxDensityScaling]; at 1.0 1/s N_1 is about 13, so a dynamic run is never
// scaled. For the default specimen at 0.01 1/s N_1 is about 1290 and f = 2. The 900 comes
// from bench/density_scaling_guard.sh: with 300 transits (f = 18) one seed of three (seed 3)
// failed at its first crack instead of arresting it (f_t -15 %), as it did from f = 4 up.
#pragma once

#include <cstdint>

namespace porodem {

inline constexpr double kDensityScalingTransits = 900;  // N the auto factor keeps [-]
inline constexpr double kDensityScalingStrain = 2e-4;   // eps_ref [-]
inline constexpr double kMaxDensityScaling = 10000;     // upper bound of any factor [-]

// Wave transits of the specimen height during the loading to eps_ref, unscaled (N_1).
double loading_wave_transits(double strain_rate, double height, double contact_modulus,
                             double density);

// The auto factor f >= 1 (whole number).
double auto_density_scaling(double strain_rate, double height, double contact_modulus,
                            double density);

// flow_solve_steps = auto (0) by the same criterion (docs/MODEL.md 5.12b): the multi-rate
// coupling's guarded M where the loading is quasi-static (N_1 >= 900, unscaled), else 1. At
// 1.0 1/s the guard's pressure curve differed by up to 3.4 % of its range at M = 20.
inline constexpr std::int64_t kQuasiStaticFlowSolveSteps = 20;
// The density scaling's criterion at f = 1: N_1 >= 900 transits (the auto of
// flow_solve_steps and flow_between_solves).
bool quasi_static_loading(double strain_rate, double height, double contact_modulus, double density);
std::int64_t auto_flow_solve_steps(double strain_rate, double height, double contact_modulus,
                                   double density);

}  // namespace porodem
