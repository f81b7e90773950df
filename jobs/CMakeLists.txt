# porodem_jobs: queue, workers, SQLite job store, HDF5 result files. Depends on the solver only.
file(GLOB_RECURSE JOBS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(porodem_jobs STATIC ${JOBS_SOURCES})
target_include_directories(porodem_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${HDF5_INCLUDE_DIRS})
target_link_libraries(porodem_jobs PUBLIC porodem_solver SQLite::SQLite3 ${HDF5_C_LIBRARIES}
                      Threads::Threads PRIVATE Eigen3::Eigen porodem_warnings)
# Eigen: the damped least-squares step of calibration.cpp (its one user; no header shows it).

# The paper's reference figures (docs/paper_reference.json) compiled in: configure runs again
# when the file changes, so the binary never carries a stale copy.
set(PORODEM_PAPER_REFERENCE ${PROJECT_SOURCE_DIR}/docs/paper_reference.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PORODEM_PAPER_REFERENCE})
file(READ ${PORODEM_PAPER_REFERENCE} PORODEM_PAPER_REFERENCE_JSON)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/reproduction/paper_reference.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/paper_reference.cpp @ONLY)
target_sources(porodem_jobs PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/paper_reference.cpp)
