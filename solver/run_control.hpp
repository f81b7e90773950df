// How a caller follows, stops, saves and continues a run: a progress callback, a
// cancellation flag and checkpoints. The solver calls `report` a few times a second (never
// per step) and checks `cancelled()` at least every 1000 steps, then throws RunCancelled.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace porodem {

struct Progress {
  double fraction = 0;      // 0-1 of the expected run (strain / max strain, or better estimate)
  double strain = 0;        // [-]
  double stress = 0;        // [Pa]
  long long steps = 0;
  double steps_per_s = 0;
  double eta_s = 0;         // estimated seconds left
  // This segment continued an interrupted run's checkpoint of that step (not a finished
  // run's final state); -1: none.
  long long resumed_from_step = -1;
};

class RunCancelled : public std::runtime_error {
 public:
  RunCancelled() : std::runtime_error("run cancelled") {}
};

// A run's whole state at the end of one step: what a bit-identical continuation needs
// (tension_simulation.cpp). `state` is its StateWriter encoding (state_archive.hpp), which
// also names the solver and the run's inputs; the caller stores it (jobs/execution/checkpoint_file.hpp).
struct RunCheckpoint {
  std::int64_t step = 0;        // the last step done
  double time = 0, strain = 0;  // [s], [-] at that step
  double wall_time = 0;         // wall seconds of the run so far, all its segments [s]
  bool final = false;           // the run had ended: continued only to a later end
  double encode_s = 0;          // wall seconds spent encoding `state` [s]
  std::string state;
};

struct RunControl {
  std::function<void(const Progress&)> report;   // may be empty
  const std::atomic<bool>* cancel = nullptr;     // may be null
  double report_interval_s = 0.25;

  // Checkpoints: `checkpoint` (may be empty) receives the run's state every
  // checkpoint_interval_s of wall time (0: never), when the run is cancelled (just before
  // RunCancelled) and, with keep_final_state, once when the run has ended (final = true),
  // before its last outputs. A throwing callback stops the run: it must report its own
  // failures (a full disk) and return.
  std::function<void(const RunCheckpoint&)> checkpoint;
  double checkpoint_interval_s = 0;
  // Also at every multiple of this many steps (0: never), whatever the wall time: a cut at a
  // chosen place (tests, reproducing an interruption). A multiple of 256.
  std::int64_t checkpoint_every_steps = 0;
  bool keep_final_state = false;
  // Continue from this state instead of from step 0 (null: a fresh run). Its inputs must be
  // the run's, except the end condition (max_strain, stop_stress_fraction).
  const RunCheckpoint* resume = nullptr;

  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
};

}  // namespace porodem
