// Cohesive contact law with brittle bond breakage (paper A1-A6, model-notes 2).
//
//   Normal (A1):   Fn = Kn (U - U0)                       intact bond   [N], compression > 0
//                  Fn = Kn max(0, U - U0)                 broken bond or contact (U0 = 0)
//   Shear (A2):    Fs <- Fs + Ks dXs,  dXs = (relative tangential velocity at the contact) dt
//   Stiffness (A3): Kn = Ec 2 RA RB / (RA + RB),  Ks = nu_c Kn   [N/m]
//   Breakage (A4, A6), intact bonds, Rs = min(RA, RB):
//                  tension when Fn < -T Rs^2,
//                  shear   when |Fs| > C Rs^2 + Fn tan(mu_c)
//   Friction (A5): broken bonds and contacts, |Fs| <= Fn tan(mu_c)
//
// U = RA + RB - |xB - xA| is the overlap [m]; n = (xB - xA) / |xB - xA|, t = (-n_y, n_x).
// The contact point lies mid-overlap, at lA = RA - U/2 from A and lB = RB - U/2 from B, so
// the relative tangential velocity is (vB - vA).t - wA lA - wB lB. In 2D a scalar Fs along
// the current tangent is the exact rotation of the shear force with the contact.
// Parameters: Ec [Pa], nu_c [-], C [Pa], T [Pa], mu_c [rad]. A bond of a weak particle
// (notch) has C = T = 0. A broken bond never heals and keeps its U0.
#pragma once

#include <cstdint>

#include "dem/interactions.hpp"
#include "dem/particle_state.hpp"
#include "model_parameters.hpp"
#include "specimen/specimen.hpp"

namespace porodem {

// Normal and shear stiffness of a pair (A3) [N/m]: Kn from the contact modulus, Ks = nu Kn.
inline double normal_stiffness(double modulus, double ra, double rb) {
  return modulus * 2.0 * ra * rb / (ra + rb);
}
inline double shear_stiffness(double poisson_ratio, double kn) { return poisson_ratio * kn; }

// The bond entries of an interaction list from the specimen's bond table: stiffness (A3),
// limits (A6), and C = T = 0 for every bond of a weak particle.
void add_bonds(Interactions& c, const Specimen& specimen, const BondTable& bonds,
               const ContactParameters& params);

// Forces of every interaction for positions x(t) and half-step velocities v(t - dt/2)
// (A1-A6). Fills fn, fxa, fya, ta, tb; updates fs and state; sets `broke` on the bonds
// that break now. Returns the number of bonds broken in this call. Bit-identical for any
// thread count.
std::int64_t compute_contact_forces(const ParticleState& p, Interactions& c, double dt,
                                    double tan_friction, int threads);

}  // namespace porodem
