#include "platen_friction.hpp"

#include <algorithm>
#include <cmath>

namespace porodem {

double add_platen_friction(ParticleState& p, const std::vector<std::int32_t>& row, int up,
                           double mu_p, double dt) {
  if (!(mu_p > 0)) return 0.0;
  double total = 0;
  for (std::int32_t i : row) {
    if (p.fix_x[i]) continue;
    const double normal = std::max(0.0, static_cast<double>(up) * p.fy[i]);
    const double limit = mu_p * normal;
    const double stick = -(p.fx[i] + p.mass[i] * p.vx[i] / dt);
    const double f = std::clamp(stick, -limit, limit);
    p.fx[i] += f;
    total += std::fabs(f);
  }
  return total;
}

}  // namespace porodem
