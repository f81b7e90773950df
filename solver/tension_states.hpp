// States of a tension run kept for output: one instant as the result writer stores it
// (particle snapshot, force network, fluid totals), and the rolling peak copies that
// become the "pre_peak", "peak" and "post_peak" snapshots once the run has ended and the
// peak is known (tension_simulation.cpp).
#pragma once

#include <deque>
#include <string>

#include "dem/dem_model.hpp"
#include "flow/pore_fluid.hpp"
#include "result_sink.hpp"
#include "specimen/specimen.hpp"

namespace porodem {

// One instant: the snapshot (label set when it is emitted; displacements from the
// specimen's t = 0 positions), the force network when asked for, and the fluid's totals.
struct RunState {
  bool valid = false;
  Snapshot snapshot;
  ForceNetwork network;  // empty unless captured with_network
  FluidTotals fluid_totals;
  double stress() const { return snapshot.stress; }
  double time() const { return snapshot.time; }
};

template <class Archive>
void describe(Archive& a, RunState& s) {  // checkpoints (state_archive.hpp)
  a("valid", s.valid), a("snapshot", s.snapshot), a("network", s.network), a("fluid_totals", s.fluid_totals);
}

void capture(RunState& state, const DemModel& dem, const PoreFluid* fluid, const Specimen& specimen,
             double time, double strain, double stress, bool with_network);

// The snapshots around the peak (docs/MODEL.md 4, "Snapshots and peak detection"):
//   peak      the state within 0.5 % of the running maximum stress (with its force network),
//   pre_peak  the state of a ladder of earlier ones (one per 4 % of stress rise, last 8)
//             closest to 80 % of the peak,
//   post_peak the first state below 70 % of the maximum after it.
class PeakStates {
 public:
  // Called every step after the stress is known; new_peak: stress is a new maximum.
  void observe(bool new_peak, double peak, const DemModel& dem, const PoreFluid* fluid,
               const Specimen& specimen, double time, double strain, double stress);
  // Emits pre_peak, peak (and its force network), then post_peak (`now` when the stress
  // never fell below 70 % of the peak).
  void emit(ResultSink& sink, double peak, const RunState& now) const;
  const RunState& peak_state() const { return peak_; }

  template <class Archive>
  void describe(Archive& a) {  // checkpoints (state_archive.hpp)
    a("peak", peak_), a("post_peak", post_), a("ladder", ladder_), a("ladder_level", ladder_level_);
  }

 private:
  RunState peak_, post_;
  std::deque<RunState> ladder_;
  double ladder_level_ = 0;
};

}  // namespace porodem
