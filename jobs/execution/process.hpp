// Running a command without a shell and collecting its output, with a time limit: how the
// Slurm code calls sbatch, squeue, scontrol, scancel and sacct (and the tests call porodem).
#pragma once

#include <string>
#include <vector>

namespace porodem {

// Output of a finished command.
struct ProcessResult {
  int exit_status = -1;  // the exit code, or 128 + signal, or -1 when it could not start
  std::string out, err;
  bool timed_out = false;
};

// Runs argv[0] (looked up in PATH) without a shell, stdin from /dev/null, collecting stdout
// and stderr; killed (SIGKILL) once `timeout_s` has passed. Safe to call from many threads.
ProcessResult run_process(const std::vector<std::string>& argv, double timeout_s);

}  // namespace porodem
