// Contact detection (model-notes 2): a cell grid finds every never-bonded pair closer than
// RA + RB + skin, and that list is reused until some particle has moved more than skin/2
// since the build, so no pair can come into contact unseen. Cost per build and per step
// is linear in the particle count. The bonds are never searched: they stay in the list.
// A contact present before and after a rebuild keeps its shear force.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/cell_grid.hpp"
#include "dem/interactions.hpp"
#include "dem/particle_state.hpp"
#include "model_parameters.hpp"

namespace porodem {

class VerletList {
 public:
  // `c` holds the bonds only (entries [0, c.bonds)). skin [m] > 0.
  VerletList(const ParticleState& p, const Interactions& c, double skin);

  double skin() const { return skin_; }
  // max_d2: the largest squared displacement since the last build (leapfrog_step()).
  bool needs_rebuild(double max_d2) const { return 4.0 * max_d2 > skin_ * skin_; }
  // Replace the contact entries of `c`, rebuild its adjacency, mark the build positions.
  void rebuild(ParticleState& p, Interactions& c, const ContactParameters& params);
  std::int64_t builds() const { return builds_; }
  // Checkpoints (state_archive.hpp): the bond partners and the skin come from the specimen,
  // the grid is rebuilt at each build.
  template <class Archive>
  void describe(Archive& a) {
    a("builds", builds_);
  }

 private:
  double skin_;
  double r_max_ = 0;
  std::vector<std::int32_t> bond_start_, bond_partner_;  // partners j > i of each particle i
  CellGrid grid_;
  std::int64_t builds_ = 0;
};

}  // namespace porodem
