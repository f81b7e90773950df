#include "dem/density_scaling.hpp"

#include <algorithm>
#include <cmath>

namespace porodem {

double loading_wave_transits(double strain_rate, double height, double contact_modulus,
                             double density) {
  const double wave_speed = std::sqrt(contact_modulus / density);
  return (kDensityScalingStrain / strain_rate) / (height / wave_speed);
}

double auto_density_scaling(double strain_rate, double height, double contact_modulus,
                            double density) {
  const double ratio = loading_wave_transits(strain_rate, height, contact_modulus, density) /
                       kDensityScalingTransits;
  return std::clamp(std::floor(ratio * ratio), 1.0, kMaxDensityScaling);
}

bool quasi_static_loading(double strain_rate, double height, double contact_modulus, double density) {
  return loading_wave_transits(strain_rate, height, contact_modulus, density) >= kDensityScalingTransits;
}

std::int64_t auto_flow_solve_steps(double strain_rate, double height, double contact_modulus,
                                   double density) {
  return quasi_static_loading(strain_rate, height, contact_modulus, density) ? kQuasiStaticFlowSolveSteps : 1;
}

}  // namespace porodem
