#include "dem/dem_model.hpp"

#include <algorithm>
#include <cmath>

#include "dem/cohesive_contact.hpp"
#include "dem/leapfrog.hpp"
#include "loop_threads.hpp"

namespace porodem {
namespace {

// Verlet skin: a tenth of the smallest radius. The skin changes only which non-touching
// pairs are listed (they carry exactly zero force), never the result.
double default_skin(const Specimen& s) {
  double r_min = s.radius.empty() ? 1.0 : s.radius[0];
  for (double r : s.radius) r_min = std::min(r_min, r);
  return 0.1 * r_min;
}

Interactions bonded(const Specimen& s, const BondTable& bonds, const ContactParameters& prm) {
  Interactions c;
  add_bonds(c, s, bonds, prm);
  return c;
}

}  // namespace

DemModel::DemModel(const Specimen& s, const BondTable& bonds, const ContactParameters& params,
                   int threads)
    : params_(params),
      tan_mu_(std::tan(params.friction_angle)),
      threads_(std::max(1, threads)),
      p_(make_particle_state(s, params.density)),
      c_(bonded(s, bonds, params)),
      verlet_(p_, c_, default_skin(s)) {
  verlet_.rebuild(p_, c_, params_);
}

void DemModel::compute_forces(double dt) {
  for (std::int32_t k : broken_now_) c_.broke[k] = 0;
  broken_now_.clear();
  const std::int64_t breaks = compute_contact_forces(p_, c_, dt, tan_mu_, loop_threads(threads_, c_.size()));
  if (breaks > 0) {
    for (std::size_t k = 0; k < c_.bonds; ++k) {
      if (c_.broke[k]) broken_now_.push_back(static_cast<std::int32_t>(k));
    }
    broken_total_ += breaks;
  }
  gather_forces(c_, p_, loop_threads(threads_, p_.size()));
}

void DemModel::advance(double dt) {
  const double max_d2 = leapfrog_step(p_, dt, params_.damping, loop_threads(threads_, p_.size()));
  if (verlet_.needs_rebuild(max_d2)) verlet_.rebuild(p_, c_, params_);
}

double DemModel::kinetic_energy() const {
  double e = 0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    e += 0.5 * (p_.mass[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]) +
                p_.inertia[i] * p_.spin[i] * p_.spin[i]);
  return e;
}

double DemModel::elastic_energy() const {
  double e = 0;
  for (std::size_t k = 0; k < c_.size(); ++k) {
    if (c_.kn[k] > 0) e += 0.5 * c_.fn[k] * c_.fn[k] / c_.kn[k];
    if (c_.ks[k] > 0) e += 0.5 * c_.fs[k] * c_.fs[k] / c_.ks[k];
  }
  return e;
}

}  // namespace porodem
