// The service's real JobRunner and SinkFactory: the solver's tension and permeability
// tests, writing tension results through Hdf5ResultWriter (atomic: <path>.part, renamed
// when the run finishes).
#pragma once

#include "jobs/execution/executor.hpp"

namespace porodem {

JobRunner solver_runner();
SinkFactory hdf5_sinks();

}  // namespace porodem
