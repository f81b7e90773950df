#include "jobs/solver_runner.hpp"

#include "jobs/hdf5_result_writer.hpp"
#include "solver/simulation.hpp"

namespace porodem {

JobRunner solver_runner() {
  return [](const JobSpec& job, ResultSink& sink, const RunControl& control) -> nlohmann::json {
    if (job.kind == JobKind::permeability) return run_permeability_test(job.params, control);
    return summary_to_json(run_tension_test(job.params, nullptr, sink, control));
  };
}

SinkFactory hdf5_sinks() {
  return [](const JobSpec& job) -> std::unique_ptr<ResultSink> {
    if (job.result_path.empty()) return std::make_unique<NullResultSink>();
    return std::make_unique<Hdf5ResultWriter>(job.result_path);
  };
}

}  // namespace porodem
