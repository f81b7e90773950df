#include "build_stamp.hpp"

#include "porodem/solver_identity.hpp"
#include "porodem/version.hpp"

namespace porodem {

const char* code_version() { return PORODEM_VERSION_STRING; }
const char* solver_identity() { return PORODEM_SOLVER_ID; }

}  // namespace porodem
