// How a caller follows and stops a run: a progress callback and a cancellation flag.
// The solver calls `report` a few times a second (never per step) and checks `cancelled()`
// at least every 1000 steps, then throws RunCancelled.
#pragma once

#include <atomic>
#include <functional>
#include <stdexcept>

namespace porodem {

struct Progress {
  double fraction = 0;      // 0-1 of the expected run (strain / max strain, or better estimate)
  double strain = 0;        // [-]
  double stress = 0;        // [Pa]
  long long steps = 0;
  double steps_per_s = 0;
  double eta_s = 0;         // estimated seconds left
};

class RunCancelled : public std::runtime_error {
 public:
  RunCancelled() : std::runtime_error("run cancelled") {}
};

struct RunControl {
  std::function<void(const Progress&)> report;   // may be empty
  const std::atomic<bool>* cancel = nullptr;     // may be null
  double report_interval_s = 0.25;

  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
};

}  // namespace porodem
