// Reading what a Slurm task reports: the progress and summary `porodem run` leaves in the
// task's folder, and the states and exit codes Slurm's commands (squeue, sacct) print. Pure
// functions of text, used by SlurmCluster (slurm_cluster.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "jobs/job_record.hpp"

namespace porodem {

// progress.json as `porodem run --progress-file` writes it; nullopt for anything else.
std::optional<JobProgress> parse_progress(const std::string& text);
// The checkpoint step a run continued, as its progress file or summary (`porodem run --json`)
// names it ("resumed_from_step"); -1 when it started from step 0 or the object does not say.
std::int64_t resumed_from_step_of(const nlohmann::json& progress_or_summary);
// The latest complete progress line `porodem run` wrote to stderr:
// "strain 0.01234 %  stress 2.345 MPa  12345 steps/s  ETA 12 s". The fraction is the
// strain over the run's maximum strain (a run that softens early ends sooner).
std::optional<JobProgress> progress_from_log(const std::string& tail, double max_strain_percent);
// The summary object `porodem run --json` printed: the whole output, or its last JSON line.
nlohmann::json parse_summary(const std::string& out);

// Slurm job states (squeue %T, sacct State) the task has ended in / not yet started in.
bool is_final_slurm_state(const std::string& state);
bool is_pending_slurm_state(const std::string& state);
// What a final Slurm state means to a user, beyond its name ("" when its name says it).
std::string explain_slurm_state(const std::string& state);
// "signal 9 (SIGKILL)"
std::string signal_text(int sig);
// "3:0" (sacct, scontrol) or a raw wait status "768" (squeue) -> "exit code 3" / "killed by
// signal 9 (SIGKILL)"; "" for a clean exit.
std::string describe_exit(const std::string& code);

}  // namespace porodem
