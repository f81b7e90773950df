// A tension run that survives interruption (docs/MODEL.md, "Checkpoints"): it continues
// its own checkpoint when that is valid, else the final state of the finished run it
// continues, else it starts from step 0; it writes checkpoints as it goes and keeps its final
// state when asked. Used by the service's workers (solver_runner.cpp) and by `porodem run`.
//
// A checkpoint that cannot be resumed (another solver, other inputs, truncated, corrupt) is
// deleted and the run starts from step 0, saying why (`refused`, and the log). A checkpoint
// that cannot be written (disk full) is logged and skipped: the previous one stays, the run
// goes on.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "parameters.hpp"
#include "result_sink.hpp"
#include "run_control.hpp"
#include "specimen/specimen.hpp"

namespace porodem {

struct CheckpointPlan {
  std::filesystem::path checkpoint;     // written and resumed from; empty: none
  double interval_s = 0;                // wall seconds between two; 0: only when cancelled
  std::filesystem::path final_state;    // where the final state is kept; empty: not kept
  std::filesystem::path continue_from;  // a finished run's final state to continue; empty: none
};

struct CheckpointedRun {
  Summary summary;
  std::int64_t resumed_from_step = -1;  // -1: from step 0
  std::string resumed_from;             // "checkpoint", "final_state" or ""
  std::string refused;                  // why a checkpoint found was not resumed ("" none)
  std::int64_t checkpoints_written = 0, checkpoint_write_failures = 0;
  // Their cost (bench/checkpoint.sh): the last one's size, and the wall seconds spent
  // encoding the states and writing the files (with fsync), over the run.
  std::uint64_t last_checkpoint_bytes = 0;
  double checkpoint_encode_s = 0, checkpoint_write_s = 0;
};

// `log` receives one line per event worth a log (refused, resumed, write failed); may be empty.
CheckpointedRun run_checkpointed(const Parameters& params, const Specimen* given, ResultSink& sink,
                                 const RunControl& control, const CheckpointPlan& plan,
                                 const std::function<void(const std::string&)>& log);

}  // namespace porodem
