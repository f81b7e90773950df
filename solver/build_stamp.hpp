// What this build of the solver is, stamped at build time (cmake/build_stamp.cmake): the
// version stored with every result, and the identity that decides result reuse.
#pragma once

namespace porodem {

// "<project version>+<git describe --dirty>" of the build.
const char* code_version();

// SHA-256 (16 hex digits) of the solver sources and their build settings: two builds
// share results only when this is equal (jobs/store/job_store.cpp).
const char* solver_identity();

}  // namespace porodem
