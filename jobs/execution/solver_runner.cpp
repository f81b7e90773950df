#include "jobs/execution/solver_runner.hpp"

#include <cstdio>

#include "jobs/execution/checkpoint_file.hpp"
#include "jobs/execution/checkpointed_run.hpp"
#include "jobs/results/hdf5_result_writer.hpp"
#include "solver/simulation.hpp"

namespace porodem {

JobRunner solver_runner() {
  return [](const JobSpec& job, ResultSink& sink, const RunControl& control) -> nlohmann::json {
    if (job.kind == JobKind::permeability) return run_permeability_test(job.params, control);
    if (job.result_path.empty()) return summary_to_json(run_tension_test(job.params, nullptr, sink, control));
    CheckpointPlan plan;
    plan.checkpoint = checkpoint_path_of(job.result_path);
    plan.interval_s = job.checkpoint_interval_s;
    if (job.keep_final_state) plan.final_state = final_state_path_of(job.result_path);
    plan.continue_from = job.continue_from;
    const CheckpointedRun run = run_checkpointed(job.params, nullptr, sink, control, plan, [&](const std::string& line) {
      std::fprintf(stderr, "porodem: job %lld: %s\n", static_cast<long long>(job.id), line.c_str());
    });
    nlohmann::json summary = summary_to_json(run.summary);
    if (!run.refused.empty()) summary["checkpoint_refused"] = run.refused;
    return summary;
  };
}

SinkFactory hdf5_sinks() {
  return [](const JobSpec& job) -> std::unique_ptr<ResultSink> {
    if (job.result_path.empty()) return std::make_unique<NullResultSink>();
    return std::make_unique<Hdf5ResultWriter>(job.result_path);
  };
}

}  // namespace porodem
