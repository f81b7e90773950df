// The paper's reported figures, each with where it comes from: docs/paper_reference.json,
// embedded into the binary at build time (jobs/CMakeLists.txt), so an installed service has
// the same file the bench scripts and the tests read.
#pragma once

#include <nlohmann/json.hpp>

namespace porodem {

// The text of docs/paper_reference.json as it was when this binary was built.
const char* paper_reference_text();
// The same, parsed once.
const nlohmann::json& paper_reference();

}  // namespace porodem
