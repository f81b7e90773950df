// What the test loop does besides the physics, every 256 steps (tension_simulation.cpp): a
// cancel honoured after a last checkpoint, checkpoints at their interval or step count, and
// progress reports to the caller (run_control.hpp). Nothing here touches the run's state, so
// a run's results do not depend on how often it reports or saves.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>

#include "run_control.hpp"

namespace porodem {

class RunHousekeeping {
 public:
  using Clock = std::chrono::steady_clock;

  // wall0: when this segment started; first_step: its first DEM step; resumed_from: the
  // step of the interrupted run it continues (-1: none); rate [1/s], dt [s], max_strain [-].
  RunHousekeeping(const RunControl& control, Clock::time_point wall0, std::int64_t first_step,
                  std::int64_t resumed_from, double rate, double dt, double max_strain)
      : control_(control), wall0_(wall0), first_step_(first_step), resumed_from_(resumed_from),
        rate_(rate), dt_(dt), max_strain_(max_strain) {}

  // A resumed run says so at once, not at its first report: it may end before that.
  // `step`: the checkpoint's last step; `stress` its last recorded stress [Pa].
  void report_resumed(std::int64_t step, double stress) const {
    if (resumed_from_ < 0 || !control_.report) return;
    Progress pr;
    pr.strain = rate_ * static_cast<double>(step) * dt_;
    pr.fraction = std::min(1.0, pr.strain / max_strain_);
    pr.stress = stress;
    pr.steps = step;
    pr.resumed_from_step = resumed_from_;
    control_.report(pr);
  }

  // At `step` (a multiple of 256): `checkpoint()` gives the run's whole state now.
  template <class MakeCheckpoint>
  void tend(std::int64_t step, double strain, double stress, MakeCheckpoint&& checkpoint) {
    const bool checkpoints = static_cast<bool>(control_.checkpoint);
    if (control_.cancelled()) {
      if (checkpoints) control_.checkpoint(checkpoint());
      throw RunCancelled();
    }
    // Never more than 1/kCheckpointCostRatio of the wall time in checkpoints, whatever the
    // interval: a large specimen's state takes seconds to write.
    constexpr double kCheckpointCostRatio = 50;
    const bool at_step = control_.checkpoint_every_steps > 0 && step > 0 && step % control_.checkpoint_every_steps == 0;
    if (checkpoints && (at_step || (control_.checkpoint_interval_s > 0 &&
                                    seconds_since(last_checkpoint_) >=
                                        std::max(control_.checkpoint_interval_s, kCheckpointCostRatio * checkpoint_cost_)))) {
      const auto t0 = Clock::now();
      control_.checkpoint(checkpoint());
      checkpoint_cost_ = seconds_since(t0);
      last_checkpoint_ = Clock::now();
    }
    if (control_.report && seconds_since(last_report_) >= control_.report_interval_s) {
      last_report_ = Clock::now();
      Progress pr;
      pr.fraction = std::min(1.0, strain / max_strain_);
      pr.strain = strain;
      pr.stress = stress;
      pr.steps = step;
      pr.resumed_from_step = resumed_from_;
      const double elapsed = seconds_since(wall0_);
      pr.steps_per_s = elapsed > 0 ? static_cast<double>(step - first_step_) / elapsed : 0.0;
      const double rate_of_strain = elapsed > 0 ? (strain - rate_ * static_cast<double>(first_step_) * dt_) / elapsed : 0.0;
      pr.eta_s = rate_of_strain > 0 ? (max_strain_ - strain) / rate_of_strain : 0.0;
      control_.report(pr);
    }
  }

 private:
  static double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

  const RunControl& control_;
  Clock::time_point wall0_;
  std::int64_t first_step_, resumed_from_;
  double rate_, dt_, max_strain_;
  Clock::time_point last_report_ = Clock::now(), last_checkpoint_ = Clock::now();
  double checkpoint_cost_ = 0;  // wall seconds the last checkpoint took
};

}  // namespace porodem
