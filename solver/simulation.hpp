// The solver's entry points: the tension test (paper sections 3-5) and the permeability
// test (section 3). Everything else in solver/ serves these two.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "build_stamp.hpp"
#include "parameters.hpp"
#include "result_sink.hpp"
#include "run_control.hpp"
#include "specimen/specimen.hpp"

namespace porodem {

// Uniaxial tension of the specimen (generated from the parameters when `given` is null).
// Reports through `sink` and `control`; throws ParameterError for bad input and
// RunCancelled when cancelled (the sink's finish() is then never called).
Summary run_tension_test(const Parameters& params, const Specimen* given, ResultSink& sink,
                         const RunControl& control);

// Rigid specimen, pressure difference across two opposite sides, Darcy permeability.
// Returns at least {"permeability_m2", "flux_m3_s", "pressure_difference_pa", "pores",
// "channels", "steps", "wall_s"}.
nlohmann::json run_permeability_test(const Parameters& params, const RunControl& control);

}  // namespace porodem
