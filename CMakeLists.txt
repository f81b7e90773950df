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

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Boost 1.74 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

# The code version stored with every result (and part of the result-reuse key).
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE PORODEM_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT PORODEM_GIT_DESCRIBE)
  set(PORODEM_GIT_DESCRIBE "unknown")
endif()
set(PORODEM_VERSION_STRING "${PROJECT_VERSION}+${PORODEM_GIT_DESCRIBE}")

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
