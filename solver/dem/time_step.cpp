#include "dem/time_step.hpp"

#include <algorithm>
#include <cmath>

#include "dem/cohesive_contact.hpp"

namespace porodem {

double dem_time_step(const ParticleState& p, double modulus, double safety, double dt_cap) {
  if (p.size() == 0) return dt_cap > 0 ? dt_cap : 1.0;
  const double m_min = *std::min_element(p.mass.begin(), p.mass.end());
  const double r_max = *std::max_element(p.radius.begin(), p.radius.end());
  return dem_time_step(m_min, r_max, modulus, safety, dt_cap);
}

double dem_time_step(double lightest_mass, double largest_radius, double modulus, double safety,
                     double dt_cap) {
  const double dt =
      safety * std::sqrt(lightest_mass / normal_stiffness(modulus, largest_radius, largest_radius));
  return dt_cap > 0 ? std::min(dt, dt_cap) : dt;
}

}  // namespace porodem
