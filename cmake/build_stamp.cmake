# Run at every build (not at configure time), by the porodem_build_stamp target:
#   cmake -DSOURCE_DIR=... -DOUT_DIR=... -DPROJECT_VERSION=... -DBUILD_CONFIG=... -P build_stamp.cmake
# Writes OUT_DIR/porodem/version.hpp (PORODEM_VERSION_STRING: version + git describe) and
# OUT_DIR/porodem/solver_identity.hpp (PORODEM_SOLVER_ID: SHA-256 of every solver source,
# with the compiler and flags that build it). Each is rewritten only when its text changes,
# so an unchanged tree recompiles nothing. The solver identity is part of the result-reuse
# key: a rebuilt solver with any change never serves the results of the old one.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT describe)
  set(describe "unknown")
endif()

file(GLOB_RECURSE solver_files LIST_DIRECTORIES false
     ${SOURCE_DIR}/solver/*.cpp ${SOURCE_DIR}/solver/*.hpp ${SOURCE_DIR}/solver/*.in
     ${SOURCE_DIR}/solver/CMakeLists.txt)
list(SORT solver_files)
set(manifest "${BUILD_CONFIG}\n")
foreach(f IN LISTS solver_files)
  file(SHA256 ${f} hash)
  file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
  string(APPEND manifest "${rel} ${hash}\n")
endforeach()
string(SHA256 solver_id "${manifest}")
string(SUBSTRING ${solver_id} 0 16 solver_id)

function(write_if_changed path text)
  set(old "")
  if(EXISTS ${path})
    file(READ ${path} old)
  endif()
  if(NOT old STREQUAL text)
    file(WRITE ${path} "${text}")
  endif()
endfunction()

write_if_changed(${OUT_DIR}/porodem/version.hpp
  "#pragma once\n#define PORODEM_VERSION_STRING \"${PROJECT_VERSION}+${describe}\"\n")
write_if_changed(${OUT_DIR}/porodem/solver_identity.hpp
  "#pragma once\n// SHA-256 (first 16 hex digits) of the solver sources and their build settings.\n#define PORODEM_SOLVER_ID \"${solver_id}\"\n")
