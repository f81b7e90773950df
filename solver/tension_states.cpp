#include "tension_states.hpp"

#include <cmath>

namespace porodem {
namespace {

// Post-peak stress level that marks the "post_peak" snapshot, as a fraction of f_t.
constexpr double kPostPeakFraction = 0.7;
// Stress level of the "pre_peak" snapshot, as a fraction of f_t.
constexpr double kPrePeakFraction = 0.8;
// Rolling peak copy refreshed whenever the stress exceeds it by this factor (<= 1 % error).
constexpr double kPeakCopyStep = 1.005;
// Ladder of pre-peak copies: one per 4 % of stress rise, the last 8 kept.
constexpr double kLadderStep = 1.04;
constexpr std::size_t kLadderSize = 8;

Snapshot labelled(const RunState& s, const char* label) {
  Snapshot out = s.snapshot;
  out.label = label;
  return out;
}

}  // namespace

void capture(RunState& c, const DemModel& dem, const PoreFluid* fluid, const Specimen& spec,
             double time, double strain, double stress, bool with_network) {
  const ParticleState& p = dem.particles();
  const Interactions& it = dem.interactions();
  Snapshot& s = c.snapshot;
  c.valid = true;
  s.time = time;
  s.strain = strain;
  s.stress = stress;
  s.x = p.x;
  s.y = p.y;
  s.ux.resize(p.size());
  s.uy.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    s.ux[i] = p.x[i] - spec.x[i];
    s.uy[i] = p.y[i] - spec.y[i];
  }
  s.rotation = p.rotation;
  s.vx = p.vx;
  s.vy = p.vy;
  s.bond_intact.resize(it.bonds);
  for (std::size_t k = 0; k < it.bonds; ++k) s.bond_intact[k] = it.state[k] == kBonded ? 1 : 0;
  if (fluid) {
    s.fluid = fluid->snapshot();
    c.fluid_totals = fluid->totals();
  }
  if (!with_network) return;
  ForceNetwork& n = c.network;
  n.time = time;
  n.strain = strain;
  n.particle_a.clear();
  n.particle_b.clear();
  n.normal_force.clear();
  n.shear_force.clear();
  n.bonded.clear();
  for (std::size_t k = 0; k < it.size(); ++k) {
    const bool intact = it.state[k] == kBonded;
    if (!intact && it.fn[k] == 0.0) continue;
    n.particle_a.push_back(it.a[k]);
    n.particle_b.push_back(it.b[k]);
    n.normal_force.push_back(it.fn[k]);
    n.shear_force.push_back(it.fs[k]);
    n.bonded.push_back(intact ? 1 : 0);
  }
}

void PeakStates::observe(bool new_peak, double peak, const DemModel& dem, const PoreFluid* fluid,
                         const Specimen& spec, double time, double strain, double stress) {
  if (new_peak) {
    post_.valid = false;
    if (stress > 0 && (!peak_.valid || stress > peak_.stress() * kPeakCopyStep))
      capture(peak_, dem, fluid, spec, time, strain, stress, true);
    if (stress > 0 && stress > ladder_level_ * kLadderStep) {
      ladder_.emplace_back();
      capture(ladder_.back(), dem, fluid, spec, time, strain, stress, false);
      ladder_level_ = stress;
      if (ladder_.size() > kLadderSize) ladder_.pop_front();
    }
  } else if (!post_.valid && peak > 0 && stress < kPostPeakFraction * peak) {
    capture(post_, dem, fluid, spec, time, strain, stress, false);
  }
}

void PeakStates::emit(ResultSink& sink, double peak, const RunState& now) const {
  if (peak_.valid) {
    const RunState* pre = nullptr;
    for (const auto& c : ladder_)
      if (c.time() < peak_.time() &&
          (!pre || std::fabs(c.stress() - kPrePeakFraction * peak) <
                       std::fabs(pre->stress() - kPrePeakFraction * peak)))
        pre = &c;
    if (pre) sink.snapshot(labelled(*pre, "pre_peak"));
    sink.snapshot(labelled(peak_, "peak"));
    sink.force_network(peak_.network);
  }
  sink.snapshot(labelled(post_.valid ? post_ : now, "post_peak"));
}

}  // namespace porodem
