// Forces of the pore fluid on the particles (paper B25-B28; model-notes section 3).
//
// Pressure (B26, B27): F_j = -sum_k (P_i - P0) n A_k over every piece of particle j's
// surface wetted by virtual pore i, A_k = t e_k: the height of the cylinder is the specimen
// thickness t [m] (model-notes: t = d50 for stress and fluid forces; the paper's 2 r_j is
// the sphere's own diameter, which t replaces), e_k [m] the length of the piece. The pieces
// are integrated exactly rather than over a discretised outline: for a circular arc
// \int n de = r (\int cos, \int sin) dtheta. Gauge pressure P - P0 [Pa], so a specimen at
// its initial pressure feels no fluid force (the ambient P0 also acts on the outside).
//
// Which surface is wetted: particle j owns the region D_j n C_j of its disk inside its
// power cell C_j (the regular triangulation's dual). Its boundary is
//   - the arcs of its circle outside every neighbour's disk (exactly circle n C_j), each
//     assigned to the pore whose angular sector at j contains it, and
//   - the pieces of the radical lines with overlapping neighbours k inside D_j (the contact
//     faces of the S2S channels), loaded by the channel's pressure: the mean of the two
//     pores' (the one pore's at the specimen boundary).
// The boundary is closed, so a uniform pressure gives exactly zero net force and torque on
// every particle that is wetted all round; trimmed faces and the outside are at P0 (zero
// gauge), so boundary particles feel the pressure difference to the ambient.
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

// The pressure forces are linear in the gauge pressures: F_j = sum_f g_f c_jf over the
// wetted arcs (per face f) plus sum_e g_e c_je over the contact faces (per edge e), with
// geometric coefficients c [N/Pa] (torque [N m/Pa]) that change only as the particles move.
struct PressureForceCoefficients {
  std::vector<std::int32_t> arc_particle, arc_face;
  std::vector<double> arc_fx, arc_fy;
  std::vector<std::int32_t> contact_particle, contact_edge;
  std::vector<double> contact_fx, contact_fy, contact_torque;
};
void pressure_force_coefficients(const PoreNetwork& net, const ParticleCoordinates& p,
                                 double thickness, PressureForceCoefficients& out);

// face_gauge: P - P0 of each face's pore (0 for trimmed faces); edge_gauge: the S2S
// channel pressure of each network edge (see above). Adds to `out`.
void add_pressure_forces(const PressureForceCoefficients& c, std::span<const double> face_gauge,
                         std::span<const double> edge_gauge, ForceAccumulator out);
void add_pressure_forces(const PoreNetwork& net, const ParticleCoordinates& p,
                         std::span<const double> face_gauge, std::span<const double> edge_gauge,
                         double thickness, ForceAccumulator out);

// Pressure forces by virtual work, the ones the pore fluid applies: F_k = sum_p (P_p - P0) t
// dV_p/dx_k over the pores p whose void depends on particle k (pore_geometry's exact
// gradients, the B19 dV/dt per unit velocity), t the thickness over the unit depth of V.
// Unlike the wetted-outline forces above, these are the gradient of the fluid's energy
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
