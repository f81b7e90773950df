#include "dem/particle_state.hpp"

#include <numbers>

namespace porodem {

ParticleState make_particle_state(const Specimen& s, double density) {
  ParticleState p;
  const std::size_t n = s.size();
  p.x = s.x;
  p.y = s.y;
  p.radius = s.radius;
  p.rotation.assign(n, 0.0);
  p.vx.assign(n, 0.0);
  p.vy.assign(n, 0.0);
  p.spin.assign(n, 0.0);
  p.fx.assign(n, 0.0);
  p.fy.assign(n, 0.0);
  p.torque.assign(n, 0.0);
  p.mass.resize(n);
  p.inertia.resize(n);
  p.inv_mass.resize(n);
  p.inv_inertia.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = s.radius[i];
    p.mass[i] = particle_mass(density, r);
    p.inertia[i] = 0.4 * p.mass[i] * r * r;
    p.inv_mass[i] = 1.0 / p.mass[i];
    p.inv_inertia[i] = 1.0 / p.inertia[i];
  }
  p.fix_x.assign(n, 0);
  p.fix_y.assign(n, 0);
  p.x_built = p.x;
  p.y_built = p.y;
  return p;
}

}  // namespace porodem
