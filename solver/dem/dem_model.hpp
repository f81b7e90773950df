// One DEM system: particles, interactions, contact detection and the law parameters.
// A step is split in two so that external forces (the pore fluid) can be added between the
// contact forces and the integration:
//   compute_forces(dt);  [add external forces to fx, fy, torque];  advance(dt);
#pragma once

#include <cstdint>
#include <vector>

#include "dem/interactions.hpp"
#include "dem/particle_state.hpp"
#include "dem/verlet_list.hpp"
#include "model_parameters.hpp"
#include "specimen/specimen.hpp"

namespace porodem {

class DemModel {
 public:
  // Bonds every pair of `bonds` (stress-free: each keeps its U0). threads >= 1.
  DemModel(const Specimen& specimen, const BondTable& bonds, const ContactParameters& params,
           int threads);

  ParticleState& particles() { return p_; }
  const ParticleState& particles() const { return p_; }
  const Interactions& interactions() const { return c_; }
  const ContactParameters& params() const { return params_; }
  int threads() const { return threads_; }
  std::int64_t contact_list_builds() const { return verlet_.builds(); }

  // Interaction forces (A1-A6) at the current positions and their per-particle sums.
  void compute_forces(double dt);
  // Damping (A7), leap-frog, contact-list upkeep.
  void advance(double dt);
  void step(double dt) {
    compute_forces(dt);
    advance(dt);
  }

  // Bonds (interaction indices) broken by the last compute_forces(), ascending.
  const std::vector<std::int32_t>& broken_now() const { return broken_now_; }
  std::int64_t broken_bonds() const { return broken_total_; }

  // Translational + rotational kinetic energy with the half-step velocities [J].
  double kinetic_energy() const;
  // Elastic energy of the last compute_forces(): sum Fn^2 / (2 Kn) + Fs^2 / (2 Ks) [J].
  double elastic_energy() const;

  // Checkpoints (state_archive.hpp): everything a step reads that the specimen and the
  // parameters do not give.
  template <class Archive>
  void describe(Archive& a) {
    a("particles", p_), a("interactions", c_), a("contact_list", verlet_);
    a("broken_now", broken_now_), a("broken_total", broken_total_);
  }

 private:
  ContactParameters params_;
  double tan_mu_;
  int threads_;
  ParticleState p_;
  Interactions c_;
  VerletList verlet_;
  std::vector<std::int32_t> broken_now_;
  std::int64_t broken_total_ = 0;
};

}  // namespace porodem
