// When the pore fluid is advanced, and over how long (issue 20, first correctness item).
//
// The fluid is advanced every m DEM steps, m re-chosen after each advance from the interval
// the fluid then allows (tension_simulation.cpp, FluidCoupling). An advance integrates the
// pore volumes' change since the previous advance, so it must also integrate the flows over
// that same time: the DEM steps since the previous advance, not the interval chosen for the
// next one (which, while m changes, as in partly saturated runs at every advance, is
// another length). The advance at step 0 has no deformation to integrate; it covers the
// first interval ahead, as it always has.
#pragma once

#include <cstdint>

namespace porodem {

class FluidAdvanceSchedule {
 public:
  // first: DEM steps the advance at step 0 covers (the first interval) [-].
  explicit FluidAdvanceSchedule(std::int64_t first) : every_(first) {}

  bool due(std::int64_t step) const { return step == next_; }
  // DEM steps the advance due at `step` integrates: those since the previous advance.
  std::int64_t steps_to_integrate(std::int64_t step) const { return step == 0 ? every_ : step - last_; }
  // After the advance at `step`: the next one is `every` steps later.
  void advanced(std::int64_t step, std::int64_t every) {
    last_ = step;
    every_ = every;
    next_ = step + every;
  }
  std::int64_t every() const { return every_; }

  template <class Archive>
  void describe(Archive& a) {  // checkpoints (state_archive.hpp)
    a("every", every_), a("last", last_), a("next", next_);
  }

 private:
  std::int64_t every_;
  std::int64_t last_ = 0, next_ = 0;
};

}  // namespace porodem
