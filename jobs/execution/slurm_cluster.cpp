#include "jobs/execution/slurm_cluster.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "jobs/execution/process.hpp"
#include "jobs/execution/slurm_task_report.hpp"
#include "jobs/text_utilities.hpp"

namespace porodem {
namespace fs = std::filesystem;

namespace {

// Written beside and renamed, so that a reader never sees half a file.
void write_file_atomic(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw SlurmError("cannot write " + tmp.string());
    out << text;
    out.flush();
    if (!out) throw SlurmError("cannot write " + tmp.string());
  }
  fs::rename(tmp, p);
}

std::string random_token() {
  std::random_device rd;
  std::mt19937_64 gen((static_cast<std::uint64_t>(rd()) << 32) ^ rd());
  static const char* digits = "0123456789abcdefghijklmnopqrstuvwxyz";
  std::string t;
  for (int i = 0; i < 8; ++i) t += digits[gen() % 36];
  return t;
}

std::string this_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("porodem") : p.string();
}

// `porodem run`'s exit status for "interrupted, checkpoint written" (server/cli/run_command.cpp).
constexpr int kInterruptedWithCheckpoint = 75;

// "123_4" -> "123"
std::string array_of(const std::string& slurm_id) { return slurm_id.substr(0, slurm_id.find('_')); }

void substitute(std::string& text, const std::string& name, const std::string& value) {
  for (auto at = text.find(name); at != std::string::npos; at = text.find(name, at + value.size()))
    text.replace(at, name.size(), value);
}

// 60 -> "60", 0.5 -> "0.5": what `porodem run --checkpoint-interval` reads back exactly.
std::string number_text(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// One task of a job array; @JOBS@, @RESULTS@ and @BIN@ are filled in (shell-quoted).
//
// Why it runs porodem in the background: Slurm's warning before the time limit
// (sbatch --signal=B:USR1@grace) reaches this shell only, and a shell runs its traps only
// between commands, so a porodem in the foreground would never hear of it. The trap passes
// the signal on; porodem writes its checkpoint and exits 75; the task then requeues itself
// and its next run continues from the checkpoint (which the start of the script keeps).
// TERM means Slurm is ending the task (scancel, preemption, the time limit itself): every
// process gets it, porodem checkpoints, and the task leaves no exit file, so that Slurm's
// state tells the service how it ended (CANCELLED, TIMEOUT, or back to PENDING when Slurm
// requeues a preempted task). A scancel is never undone: only USR1 without TERM requeues.
constexpr const char* kTaskScript = R"task(#!/bin/bash
# One task of a PoroDEM job array (written by the service's Slurm executor).
set -u
job=$(sed -n "$((SLURM_ARRAY_TASK_ID + 1))p" @JOBS@)
[ -n "$job" ] || { echo "no job for task $SLURM_ARRAY_TASK_ID" >&2; exit 2; }
cd @RESULTS@/job-"$job" || exit 2
# A requeued task runs this again: what says how the last run ended goes, the checkpoint
# (result.h5.checkpoint) and the log stay.
rm -f exit summary.json progress.json
echo "${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID} ${SLURM_JOB_ID} $(hostname) $$ ${SLURM_RESTART_COUNT:-0}" > started.tmp && mv -f started.tmp started
[ "${SLURM_RESTART_COUNT:-0}" -gt 0 ] && echo "porodem task: run $((SLURM_RESTART_COUNT + 1)) of Slurm task ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID} (requeued)" >> task.log
export OMP_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
bin=@BIN@
if [ "$(cat kind)" = permeability ]; then
  args=(permeability --params params.json --json)
else
  args=(run --params params.json --out result.h5 --json)
  # An older binary may lack these: then no progress file, no checkpoints.
  help=$("$bin" run --help 2>&1)
  grep -q -- --progress-file <<<"$help" && args+=(--progress-file progress.json)
  grep -q -- --checkpoint <<<"$help" &&
    args+=(--checkpoint result.h5.checkpoint --checkpoint-interval "$(cat checkpoint_interval_s 2>/dev/null || echo 60)")
fi
child="" warned="" ended="" again=""
pass_on() {
  again=1
  if [ "$1" = USR1 ]; then warned=1; else ended=1; fi
  [ -n "$child" ] && kill -s "$1" "$child" 2>/dev/null
}
trap 'pass_on USR1' USR1
trap 'pass_on TERM' TERM
"$bin" "${args[@]}" > summary.json.tmp 2>> task.log &
child=$!
# A trapped signal ends wait early: wait again, until porodem itself has ended.
again=1
while [ -n "$again" ]; do again=""; wait "$child"; rc=$?; done
child=""  # ended: its PID is no longer its own to signal
# When Slurm ends the task, its TERM to this shell can be a moment behind the one that ended
# porodem (a process dies at once, wait returns, then the trap runs): give it that moment.
[ $rc -ne 0 ] && [ -z "$ended" ] && sleep 1
if [ $rc -eq 75 ] && [ -n "$warned" ] && [ -z "$ended" ]; then
  # Near the time limit, state saved: back into the queue. Slurm ends this script as it
  # requeues it; only a refused requeue gets past this line.
  echo "porodem task: checkpoint written; requeueing Slurm job $SLURM_JOB_ID to continue" >> task.log
  scontrol requeue "$SLURM_JOB_ID" >> task.log 2>&1 && exit 0
  echo "porodem task: the requeue was refused" >> task.log
elif [ -n "$ended" ] && [ $rc -ne 0 ]; then
  exit $rc
fi
[ $rc -eq 0 ] && mv -f summary.json.tmp summary.json
echo $rc > exit.tmp && mv -f exit.tmp exit
exit $rc
)task";

}  // namespace

std::string_view to_string(SlurmTaskState::Phase phase) {
  switch (phase) {
    case SlurmTaskState::Phase::pending: return "pending";
    case SlurmTaskState::Phase::running: return "running";
    case SlurmTaskState::Phase::succeeded: return "succeeded";
    case SlurmTaskState::Phase::failed: return "failed";
    case SlurmTaskState::Phase::cancelled: return "cancelled";
    case SlurmTaskState::Phase::unknown: return "unknown";
  }
  return "unknown";
}

SlurmCluster::SlurmCluster(SlurmSettings settings) : settings_(std::move(settings)) {
  if (settings_.results_dir.empty()) throw std::invalid_argument("Slurm executor: no results folder");
  fs::create_directories(settings_.results_dir);
  settings_.results_dir = fs::canonical(settings_.results_dir);
  if (settings_.porodem_binary.empty()) settings_.porodem_binary = this_executable();
  check_slurm_settings(settings_);
}

fs::path SlurmCluster::job_dir(std::int64_t job_id) const {
  return settings_.results_dir / ("job-" + std::to_string(job_id));
}

fs::path SlurmCluster::result_path(std::int64_t job_id) const {
  return job_dir(job_id) / "result.h5";
}

std::vector<std::string> SlurmCluster::submit(const std::vector<SlurmJob>& jobs,
                                              const std::string& label) {
  if (jobs.empty()) return {};
  const std::string token = random_token();
  const fs::path batch = settings_.results_dir / "batches" / token;
  fs::create_directories(batch);

  std::string index;
  for (const auto& job : jobs) {
    const fs::path dir = job_dir(job.job_id);
    // A job submitted again (after a failed sbatch, or a folder left by another database)
    // starts from an empty folder, so that nothing of an older run can be taken for its own.
    fs::remove_all(dir);
    fs::create_directories(dir);
    write_file_atomic(dir / "params.json", job.params.dump(2) + "\n");
    write_file_atomic(dir / "kind", std::string(to_string(job.kind)) + "\n");
    write_file_atomic(dir / "batch", token + "\n");
    write_file_atomic(dir / "checkpoint_interval_s", number_text(job.checkpoint_interval_s) + "\n");
    index += std::to_string(job.job_id) + "\n";
  }
  write_file_atomic(batch / "jobs.txt", index);

  // The task: look up its job, record where it runs, run porodem, record how it ended.
  // Its own files are what the service trusts first; Slurm's states fill in what a task
  // killed from outside could not write.
  std::string script = kTaskScript;
  substitute(script, "@JOBS@", shell_quote((batch / "jobs.txt").string()));
  substitute(script, "@RESULTS@", shell_quote(settings_.results_dir.string()));
  substitute(script, "@BIN@", shell_quote(settings_.porodem_binary));
  write_file_atomic(batch / "task.sh", script);
  fs::permissions(batch / "task.sh", fs::perms::owner_all | fs::perms::group_read |
                                         fs::perms::group_exec | fs::perms::others_read |
                                         fs::perms::others_exec);

  std::string array = "--array=0-" + std::to_string(jobs.size() - 1);
  if (settings_.array_throttle > 0) array += "%" + std::to_string(settings_.array_throttle);
  std::vector<std::string> argv = {
      "sbatch", "--parsable", array, "--job-name=porodem-" + label + "-" + token,
      "--cpus-per-task=" + std::to_string(settings_.cpus_per_task),
      "--output=" + (batch / "task-%a.out").string(), "--chdir=" + settings_.results_dir.string()};
  if (!settings_.partition.empty()) argv.push_back("--partition=" + settings_.partition);
  if (!settings_.account.empty()) argv.push_back("--account=" + settings_.account);
  if (!settings_.time_limit.empty()) argv.push_back("--time=" + settings_.time_limit);
  // A task near its time limit is warned (its batch shell gets USR1), checkpoints and requeues
  // itself; a preempted or node-failed one is requeued by Slurm. Either way it continues.
  argv.push_back("--requeue");
  if (settings_.signal_grace_s > 0) argv.push_back("--signal=B:USR1@" + std::to_string(settings_.signal_grace_s));
  argv.insert(argv.end(), settings_.extra_sbatch_args.begin(), settings_.extra_sbatch_args.end());
  argv.push_back((batch / "task.sh").string());

  const ProcessResult r = run_process(argv, settings_.command_timeout_s);
  const std::string array_id = trim(split(trim(r.out), ';').empty() ? "" : split(trim(r.out), ';')[0]);
  if (r.exit_status != 0 || array_id.empty() ||
      array_id.find_first_not_of("0123456789") != std::string::npos) {
    const std::string message = trim(r.err.empty() ? r.out : r.err);
    const bool unreachable = r.timed_out || message.find("Unable to contact") != std::string::npos ||
                             message.find("Socket timed out") != std::string::npos ||
                             message.find("temporarily unavailable") != std::string::npos ||
                             message.find("connect failure") != std::string::npos;
    throw SlurmError("sbatch failed" + std::string(r.timed_out ? " (timed out)" : "") + ": " + message,
                     unreachable);
  }
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    ids.push_back(array_id + "_" + std::to_string(i));
    write_file_atomic(job_dir(jobs[i].job_id) / "slurm_id", ids.back() + "\n");
  }
  return ids;
}

std::map<std::string, SlurmCluster::ClusterRow> SlurmCluster::query_cluster(
    const std::vector<std::string>& slurm_ids, const std::map<std::string, std::string>& raw_ids) {
  std::map<std::string, ClusterRow> rows;
  if (slurm_ids.empty()) return rows;
  std::set<std::string> arrays;
  for (const auto& id : slurm_ids) arrays.insert(array_of(id));

  // squeue: every task of these arrays, finished ones included while the controller keeps
  // them (MinJobAge). An array it no longer knows makes it fail only when it knows none.
  const ProcessResult q = run_process(
      {"squeue", "--noheader", "--array", "--states=all",
       "--jobs=" + join(std::vector<std::string>(arrays.begin(), arrays.end()), ","),
       "--Format=JobArrayID:|,State:|,Reason:|,JobID:|,exit_code:|"},
      settings_.command_timeout_s);
  if (q.exit_status != 0 && q.err.find("Invalid job id") == std::string::npos)
    throw SlurmError("squeue failed: " + trim(q.err));
  for (const auto& line : non_blank_lines(q.out)) {
    const auto f = split(line, '|');
    if (f.size() < 5) continue;
    rows[trim(f[0])] = ClusterRow{trim(f[1]), trim(f[2]), trim(f[3]), trim(f[4])};
  }

  std::vector<std::string> missing;
  for (const auto& id : slurm_ids)
    if (!rows.count(id)) missing.push_back(id);
  if (missing.empty()) return rows;

  // Forgotten by the controller: accounting (slurmdbd) knows array task ids ...
  const ProcessResult a = run_process(
      {"sacct", "--noheader", "--parsable2", "--allocations", "--format=JobID,State,ExitCode,Reason",
       "--jobs=" + join(missing, ",")},
      settings_.command_timeout_s);
  if (a.exit_status == 0) {
    for (const auto& line : non_blank_lines(a.out)) {
      const auto f = split(line, '|');
      if (f.size() < 3) continue;
      // "CANCELLED by 0" -> "CANCELLED"
      const std::string state = trim(f[1]).substr(0, trim(f[1]).find(' '));
      rows[trim(f[0])] = ClusterRow{state, f.size() > 3 ? trim(f[3]) : "", "", trim(f[2])};
    }
    return rows;
  }
  // ... and without slurmdbd, the job completion file (jobcomp/filetxt) knows raw job ids.
  std::map<std::string, std::string> by_raw;
  for (const auto& id : missing)
    if (auto it = raw_ids.find(id); it != raw_ids.end() && !it->second.empty()) by_raw[it->second] = id;
  if (by_raw.empty()) return rows;
  std::vector<std::string> raws;
  for (const auto& [raw, id] : by_raw) raws.push_back(raw);
  const ProcessResult c = run_process(
      {"sacct", "--completion", "--noheader", "--parsable2", "--format=JobID,State,ExitCode",
       "--jobs=" + join(raws, ",")},
      settings_.command_timeout_s);
  if (c.exit_status != 0) return rows;
  for (const auto& line : non_blank_lines(c.out)) {
    const auto f = split(line, '|');
    if (f.size() < 3) continue;
    if (auto it = by_raw.find(trim(f[0])); it != by_raw.end())
      rows[it->second] = ClusterRow{trim(f[1]).substr(0, trim(f[1]).find(' ')), "", trim(f[0]), trim(f[2])};
  }
  return rows;
}

std::string SlurmCluster::log_tail(std::int64_t job_id, const std::string& slurm_id) const {
  std::string tail;
  if (auto log = read_tail(job_dir(job_id) / "task.log", 64 * 1024); log && !trim(as_shown(*log)).empty())
    tail = last_lines(as_shown(*log), 20, 2000);
  // The batch output holds what went wrong before porodem ran (and Slurm's own messages,
  // such as "DUE TO TIME LIMIT").
  if (auto token = read_file(job_dir(job_id) / "batch")) {
    const std::string index = slurm_id.substr(slurm_id.find('_') + 1);
    const fs::path out =
        settings_.results_dir / "batches" / trim(*token) / ("task-" + index + ".out");
    if (auto text = read_tail(out, 16 * 1024); text && !trim(*text).empty())
      tail += (tail.empty() ? "" : "\n") + last_lines(as_shown(*text), 10, 1000);
  }
  return tail;
}

SlurmTaskState SlurmCluster::from_files(std::int64_t job_id, const std::string& slurm_id) {
  SlurmTaskState s;
  const fs::path dir = job_dir(job_id);
  s.result_path = result_path(job_id).string();
  if (auto p = read_file(dir / "progress.json")) {
    s.progress = parse_progress(*p);
    s.resumed_from_step = resumed_from_step_of(nlohmann::json::parse(*p, nullptr, false));
  } else if (auto tail = read_tail(dir / "task.log", 4096)) {
    double max_strain = 0;
    if (auto params = read_file(dir / "params.json")) {
      const auto j = nlohmann::json::parse(*params, nullptr, false);
      if (j.is_object()) max_strain = j.value("max_strain_percent", 0.0);
    }
    s.progress = progress_from_log(*tail, max_strain);
  }
  const auto exit_text = read_file(dir / "exit");
  if (!exit_text) return s;
  const int rc = std::atoi(trim(*exit_text).c_str());
  if (rc == 0) {
    const auto out = read_file(dir / "summary.json");
    nlohmann::json summary = out ? parse_summary(*out) : nlohmann::json();
    const auto kind = read_file(dir / "kind");
    const bool writes_file = !kind || trim(*kind) != "permeability";
    if (!writes_file) s.result_path.clear();
    if (summary.is_object() && (!writes_file || fs::exists(result_path(job_id)))) {
      s.phase = SlurmTaskState::Phase::succeeded;
      s.resumed_from_step = resumed_from_step_of(summary);
      s.summary = std::move(summary);
      return s;
    }
    s.phase = SlurmTaskState::Phase::failed;
    s.error = "porodem run ended without a summary or result file";
  } else if (rc == kInterruptedWithCheckpoint) {
    // Interrupted, and the task did not requeue itself: Slurm refused the requeue (the log
    // says why), or porodem alone was signalled (a kill on the node, not Slurm's warning).
    s.phase = SlurmTaskState::Phase::failed;
    s.error = "porodem run was interrupted and wrote its checkpoint, but the task was not requeued "
              "to continue it";
  } else {
    s.phase = SlurmTaskState::Phase::failed;
    s.error = "porodem run " + (rc > 128 ? "was killed by " + signal_text(rc - 128)
                                         : "exited with status " + std::to_string(rc));
  }
  s.error += " (Slurm task " + slurm_id + ")";
  if (auto tail = log_tail(job_id, slurm_id); !tail.empty()) s.error += ":\n" + tail;
  return s;
}

std::map<std::int64_t, SlurmTaskState> SlurmCluster::observe(
    const std::map<std::int64_t, std::string>& slurm_ids) {
  std::map<std::int64_t, SlurmTaskState> states;
  std::vector<std::string> ask;
  std::map<std::string, std::string> raw_ids;
  for (const auto& [job, id] : slurm_ids) {
    SlurmTaskState s = from_files(job, id);
    if (s.phase == SlurmTaskState::Phase::succeeded || s.phase == SlurmTaskState::Phase::failed) {
      waiting_for_files_.erase(job);
      states[job] = std::move(s);
      continue;
    }
    if (auto started = read_file(job_dir(job) / "started")) {
      std::istringstream in(*started);
      std::string array_task, raw;
      in >> array_task >> raw;
      raw_ids[id] = raw;
    }
    states[job] = std::move(s);
    ask.push_back(id);
  }
  if (ask.empty()) return states;

  const auto rows = query_cluster(ask, raw_ids);
  for (const auto& [job, id] : slurm_ids) {
    SlurmTaskState& s = states[job];
    if (s.phase != SlurmTaskState::Phase::unknown) continue;
    const auto row = rows.find(id);
    if (row == rows.end()) continue;  // unknown: the caller decides how long to wait
    s.slurm_state = row->second.state;
    if (is_pending_slurm_state(s.slurm_state)) {
      s.phase = SlurmTaskState::Phase::pending;
    } else if (!is_final_slurm_state(s.slurm_state)) {
      s.phase = SlurmTaskState::Phase::running;
    } else if (++waiting_for_files_[job] <= 3 && (s.slurm_state == "COMPLETED" || s.slurm_state == "FAILED")) {
      // Ended by Slurm's account, but the exit file is not visible yet (the files were read
      // just before the task wrote it): report running until it is, or until three polls
      // have passed. A task that exits non-zero (FAILED; 75: interrupted with a checkpoint)
      // writes its exit file too, and that file says more than Slurm's state.
      s.phase = SlurmTaskState::Phase::running;
    } else {
      waiting_for_files_.erase(job);
      s.phase = s.slurm_state == "CANCELLED" ? SlurmTaskState::Phase::cancelled
                                             : SlurmTaskState::Phase::failed;
      std::string why = "Slurm task " + id + " ended " + s.slurm_state;
      if (auto what = describe_exit(row->second.exit_code); !what.empty()) why += ", " + what;
      if (auto meaning = explain_slurm_state(s.slurm_state); !meaning.empty()) why += ": " + meaning;
      const std::string& reason = row->second.reason;
      // Slurm gives a batch script killed by a signal the reason JobLaunchFailure even when
      // it ran for hours; the started file says whether it did.
      const bool launched = fs::exists(job_dir(job) / "started");
      if (!reason.empty() && reason != "None" && reason != "NonZeroExitCode" &&
          !(launched && reason == "JobLaunchFailure"))
        why += " (reason " + reason + ")";
      if (auto tail = log_tail(job, id); !tail.empty()) why += ":\n" + tail;
      s.error = why;
    }
  }
  return states;
}

void SlurmCluster::cancel(const std::vector<std::string>& slurm_ids) {
  if (slurm_ids.empty()) return;
  std::vector<std::string> argv = {"scancel"};
  argv.insert(argv.end(), slurm_ids.begin(), slurm_ids.end());
  const ProcessResult r = run_process(argv, settings_.command_timeout_s);
  // scancel reports a task that has already ended as an error; that is not one here.
  if (r.exit_status != 0 && r.err.find("already completing or completed") == std::string::npos &&
      r.err.find("Invalid job id") == std::string::npos)
    throw SlurmError("scancel failed: " + trim(r.err));
}

std::optional<std::string> SlurmCluster::recover_slurm_id(std::int64_t job_id,
                                                          const nlohmann::json& params) {
  const fs::path dir = job_dir(job_id);
  const auto stored = read_file(dir / "params.json");
  if (!stored || nlohmann::json::parse(*stored, nullptr, false) != params) return std::nullopt;
  if (auto id = read_file(dir / "slurm_id"); id && !trim(*id).empty()) return trim(*id);
  if (auto started = read_file(dir / "started")) {
    std::istringstream in(*started);
    std::string id;
    if (in >> id) return id;
  }
  // Stopped between sbatch and writing slurm_id: the array carries the batch token in its
  // name, and its index file gives the task.
  const auto token = read_file(dir / "batch");
  if (!token) return std::nullopt;
  const auto index = read_file(settings_.results_dir / "batches" / trim(*token) / "jobs.txt");
  if (!index) return std::nullopt;
  const auto ids = non_blank_lines(*index);
  const auto at = std::find(ids.begin(), ids.end(), std::to_string(job_id));
  if (at == ids.end()) return std::nullopt;
  const ProcessResult q = run_process(
      {"squeue", "--noheader", "--states=all", "--format=%F|%j"}, settings_.command_timeout_s);
  for (const auto& line : non_blank_lines(q.out)) {
    const auto f = split(line, '|');
    if (f.size() == 2 && trim(f[1]).size() > trim(*token).size() &&
        trim(f[1]).ends_with("-" + trim(*token)))
      return trim(f[0]) + "_" + std::to_string(at - ids.begin());
  }
  return std::nullopt;
}

}  // namespace porodem
