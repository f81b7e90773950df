# PoroDEM: coupled DEM/CFD simulation service for wet concrete.
# Layers (one-way): solver <- jobs <- api <- server. Target link dependencies enforce it.
cmake_minimum_required(VERSION 3.25)
project(PoroDEM VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Release, Debug, RelWithDebInfo or Sanitize" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ProjectOptions)
# Before find_package(CGAL): CGAL's config declares BUILD_TESTING with default OFF.
include(CTest)

# Eigen: the sparse Cholesky of the implicit fluid step (solver/flow/implicit_pressure.cpp)
# and the damped least-squares step of the calibrations (jobs/calibration/calibration.cpp).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Boost 1.74 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

# The code version stored with every result and the solver identity in the result-reuse
# key: stamped at build time by cmake/build_stamp.cmake (a rebuild without reconfiguring
# must not keep an old version), into generated headers that change only when they differ.
# (solver/generated: where configure_file wrote version.hpp before, so no flag changes.)
set(PORODEM_GENERATED_DIR ${CMAKE_BINARY_DIR}/solver/generated)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
set(PORODEM_BUILD_CONFIG "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}}")
add_custom_target(porodem_build_stamp ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT_DIR=${PORODEM_GENERATED_DIR}
          -DPROJECT_VERSION=${PROJECT_VERSION} "-DBUILD_CONFIG=${PORODEM_BUILD_CONFIG}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_stamp.cmake
  BYPRODUCTS ${PORODEM_GENERATED_DIR}/porodem/version.hpp ${PORODEM_GENERATED_DIR}/porodem/solver_identity.hpp
  COMMENT "Stamping the version and the solver identity"
  VERBATIM)

add_subdirectory(solver)
add_subdirectory(jobs)
add_subdirectory(api)
add_subdirectory(web)
add_subdirectory(server)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
