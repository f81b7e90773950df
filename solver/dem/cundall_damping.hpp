// Cundall's non-viscous damping (paper A7), applied to each force and torque component:
//   F_damp = F - alpha_d sgn(F v) F = F (1 - alpha_d sgn(F v))
// alpha_d [-] is the damping factor (0.08), v the component's current velocity. It removes
// the fraction alpha_d of the power of accelerating forces and adds it to decelerating
// ones; with no motion (v = 0) the force passes unchanged.
#pragma once

namespace porodem {

inline double cundall_damped(double force, double velocity, double alpha) {
  // Written without branches (the sign of F v is random from particle to particle, and the
  // mispredicted branches cost a third of the leapfrog step): 1 - alpha sign(F v) is exactly
  // 1 - alpha, 1 + alpha or 1, so the result is bit for bit the branching form's.
  const double p = force * velocity;
  const double sign = static_cast<double>((p > 0.0) - (p < 0.0));
  return force * (1.0 - alpha * sign);
}

}  // namespace porodem
