// Forces of the pore fluid on the particles (paper B25-B28; model-notes section 3).
//
// Pressure (B26, B27), by virtual work: F_k = sum_p (P_p - P0) t dV_p/dx_k (see
// add_virtual_work_pressure_forces), t the specimen thickness [m] (model-notes: t = d50 for
// stress and fluid forces; the paper's 2 r_j is the sphere's own diameter, which t
// replaces). Gauge pressure P - P0 [Pa], so a specimen at its initial pressure feels no fluid
// force (the ambient P0 also acts on the outside); a uniform gauge pressure gives zero total
// force and moment on the specimen (a rigid motion changes no void).
//
// Shear (B25, B28): each channel's walls (particles a and b) feel F = tau_f0 T A with
// tau_f0 = (h / 2)(P_i - P_j) / L (B25) [Pa], T the unit vector along the channel centre
// line projected on the contact plane, pointing downstream, and A = t L [m2] (height t as
// above, L the channel length). It acts at the contact point and so gives a torque.
// Forces [N], torques [N m] about the particle centre (z component).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "flow/pore_geometry.hpp"
#include "flow/virtual_pore_network.hpp"

namespace porodem {

struct ForceAccumulator {
  std::span<double> fx, fy, torque;
};

// Pressure forces by virtual work, the ones the pore fluid applies: F_k = sum_p (P_p - P0) t
// dV_p/dx_k over the pores p whose void depends on particle k (pore_geometry's exact
// gradients, the B19 dV/dt per unit velocity), t the thickness over the unit depth of V.
// Unlike forces integrated over the wetted outline (an earlier version), these are the gradient of the fluid's energy
// in the particle positions: a pore's pressure pushes exactly where its volume grows, so the
// coupling can neither create energy nor give a negative stiffness. (The outline forces
// also load the contact faces, while the void counts the overlap lens as solid: pushing
// overlapping disks apart shrinks the void and raises its pressure further, a mode that
// grows without bound in a saturated specimen.) pore_gauge: P - P0 per pore. Adds to `out`.
void add_virtual_work_pressure_forces(const PoreGeometry& g, std::span<const double> pore_gauge,
                                      double thickness, ForceAccumulator out);

// shear_stress: tau_f0 of each network channel (net.channel_edge order), positive when the
// flow runs from the edge's left pore to its right pore. Adds to `out`.
void add_shear_forces(const PoreNetwork& net, const ParticleCoordinates& p, const PoreGeometry& g,
                      std::span<const double> shear_stress, double thickness, ForceAccumulator out);

}  // namespace porodem
