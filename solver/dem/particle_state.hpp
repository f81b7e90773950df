// Particle state of the DEM as a structure of arrays (SI). Spheres of radius R with their
// centres on z = 0 that move in x, y and spin about z only (model-notes 2):
//   m = rho (4/3) pi R^3 [kg],  I = (2/5) m R^2 [kg m^2],  rho the mass density [kg/m3].
// Velocities are leap-frog half-step values v(t - dt/2).
#pragma once

#include <cstdint>
#include <numbers>
#include <vector>

#include "specimen/specimen.hpp"

namespace porodem {

// m = rho (4/3) pi R^3 [kg].
inline double particle_mass(double density, double radius) {
  return density * (4.0 / 3.0) * std::numbers::pi * radius * radius * radius;
}

struct ParticleState {
  std::vector<double> x, y, rotation;   // centre [m], rotation about z [rad]
  std::vector<double> vx, vy, spin;     // [m/s], [rad/s]
  std::vector<double> fx, fy, torque;   // resultant of this step [N], [N m]
  std::vector<double> radius, mass, inertia, inv_mass, inv_inertia;
  // Prescribed velocity components: the component keeps its value and ignores forces.
  std::vector<std::uint8_t> fix_x, fix_y;
  // Positions at the last contact-list build (Verlet skin check).
  std::vector<double> x_built, y_built;

  std::size_t size() const { return x.size(); }
};

// Checkpoints (state_archive.hpp): every array, the derived ones included.
template <class Archive>
void describe(Archive& a, ParticleState& p) {
  a("x", p.x), a("y", p.y), a("rotation", p.rotation);
  a("vx", p.vx), a("vy", p.vy), a("spin", p.spin);
  a("fx", p.fx), a("fy", p.fy), a("torque", p.torque);
  a("radius", p.radius), a("mass", p.mass), a("inertia", p.inertia);
  a("inv_mass", p.inv_mass), a("inv_inertia", p.inv_inertia);
  a("fix_x", p.fix_x), a("fix_y", p.fix_y);
  a("x_built", p.x_built), a("y_built", p.y_built);
}

// Particles of a specimen at rest, with sphere mass and inertia for density rho [kg/m3].
ParticleState make_particle_state(const Specimen& specimen, double density);

}  // namespace porodem
