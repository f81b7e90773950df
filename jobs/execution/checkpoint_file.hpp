// Checkpoint files: a tension run's state (solver/run_control.hpp, RunCheckpoint) on disk,
// beside its result (<result>.checkpoint; the final state kept for a continuation is
// <result>.final-state). One text line of JSON, then the state's bytes:
//   {"format":"porodem-checkpoint","version":1,"solver_id":...,"inputs":{...},"step":...,
//    "time_s":...,"strain":...,"wall_s":...,"final":...,"platform":...,"state_bytes":N,
//    "state_fnv1a64":"..."}\n<N bytes>
// The header names what a resume must match (the solver build, the inputs, this platform's
// byte order and sizes) and a checksum of the state, so that a foreign, truncated or
// corrupt file is refused with its reason before the solver reads a byte of it.
//
// Written atomically: <path>.tmp, fsync, rename over <path>, fsync of the folder. A write
// that fails (disk full) removes its temporary file and leaves the previous checkpoint as it
// was.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "parameters.hpp"
#include "run_control.hpp"

namespace porodem {

std::filesystem::path checkpoint_path_of(const std::filesystem::path& result_path);
std::filesystem::path final_state_path_of(const std::filesystem::path& result_path);

// Throws std::runtime_error naming the file and the cause; the previous file is intact.
void write_checkpoint_file(const std::filesystem::path& path, const RunCheckpoint& checkpoint,
                           const Parameters& params);

struct CheckpointRead {
  std::optional<RunCheckpoint> checkpoint;  // set when it may be resumed
  std::string refused;                      // else why not ("" when there is no file)
};

// The checkpoint at `path` if it was written by this solver, for these inputs (all but the
// end condition) on this platform, and is whole.
CheckpointRead read_checkpoint_file(const std::filesystem::path& path, const Parameters& params);

}  // namespace porodem
