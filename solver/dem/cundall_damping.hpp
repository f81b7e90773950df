// Cundall's non-viscous damping (paper A7), applied to each force and torque component:
//   F_damp = F - alpha_d sgn(F v) F = F (1 - alpha_d sgn(F v))
// alpha_d [-] is the damping factor (0.08), v the component's current velocity. It removes
// the fraction alpha_d of the power of accelerating forces and adds it to decelerating
// ones; with no motion (v = 0) the force passes unchanged.
#pragma once

namespace porodem {

inline double cundall_damped(double force, double velocity, double alpha) {
  const double p = force * velocity;
  return p > 0.0 ? force * (1.0 - alpha) : (p < 0.0 ? force * (1.0 + alpha) : force);
}

}  // namespace porodem
