#include "jobs/execution/checkpointed_run.hpp"

#include <chrono>
#include <optional>

#include "jobs/execution/checkpoint_file.hpp"
#include "simulation.hpp"
#include "state_archive.hpp"

namespace porodem {
namespace fs = std::filesystem;

namespace {

void remove_quietly(const fs::path& p) {
  std::error_code ignored;
  if (!p.empty()) fs::remove(p, ignored);
}

}  // namespace

CheckpointedRun run_checkpointed(const Parameters& params, const Specimen* given, ResultSink& sink,
                                 const RunControl& control, const CheckpointPlan& plan,
                                 const std::function<void(const std::string&)>& log) {
  auto note = [&](const std::string& line) {
    if (log) log(line);
  };
  CheckpointedRun out;
  // What to continue: the run's own checkpoint first (it is later than any final state).
  std::optional<RunCheckpoint> resume;
  if (!plan.checkpoint.empty()) {
    CheckpointRead r = read_checkpoint_file(plan.checkpoint, params);
    if (r.checkpoint) {
      resume = std::move(r.checkpoint);
      out.resumed_from = "checkpoint";
    } else if (!r.refused.empty()) {
      out.refused = "checkpoint " + plan.checkpoint.string() + " not resumed: " + r.refused;
      remove_quietly(plan.checkpoint);
    }
  }
  if (!resume && !plan.continue_from.empty()) {
    CheckpointRead r = read_checkpoint_file(plan.continue_from, params);
    if (!r.checkpoint)
      throw std::runtime_error("cannot continue the final state " + plan.continue_from.string() + ": " +
                               (r.refused.empty() ? std::string("it does not exist") : r.refused));
    resume = std::move(r.checkpoint);
    out.resumed_from = "final_state";
  }
  if (!out.refused.empty()) note(out.refused + "; starting from step 0");

  RunControl c = control;
  if (!plan.checkpoint.empty() || !plan.final_state.empty()) {
    c.checkpoint_interval_s = plan.checkpoint.empty() ? 0.0 : plan.interval_s;
    c.keep_final_state = !plan.final_state.empty();
    c.checkpoint = [&](const RunCheckpoint& state) {
      const fs::path& where = state.final ? plan.final_state : plan.checkpoint;
      if (where.empty()) return;
      out.checkpoint_encode_s += state.encode_s;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        write_checkpoint_file(where, state, params);
        ++out.checkpoints_written;
        out.last_checkpoint_bytes = state.state.size();
        out.checkpoint_write_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      } catch (const std::exception& e) {
        ++out.checkpoint_write_failures;
        note(std::string(e.what()) + "; the run goes on" +
             (state.final ? "" : ", the previous checkpoint kept"));
      }
    };
  }
  auto run = [&](const RunCheckpoint* from) {
    c.resume = from;
    out.summary = run_tension_test(params, given, sink, c);
  };
  if (resume) {
    try {
      run(&*resume);
      out.resumed_from_step = resume->step;
    } catch (const CheckpointError& e) {
      // Refused by the solver itself, before the sink was touched.
      if (out.resumed_from == "final_state") throw std::runtime_error("cannot continue the final state: " + std::string(e.what()));
      out.refused = "checkpoint " + plan.checkpoint.string() + " not resumed: " + e.what();
      note(out.refused + "; starting from step 0");
      remove_quietly(plan.checkpoint);
      out.resumed_from.clear();
      run(nullptr);
    }
  } else {
    run(nullptr);
  }
  // The result is complete: nothing left to resume.
  remove_quietly(plan.checkpoint);
  return out;
}

}  // namespace porodem
