# porodem_jobs: queue, workers, SQLite job store, HDF5 result files. Depends on the solver only.
file(GLOB_RECURSE JOBS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(porodem_jobs STATIC ${JOBS_SOURCES})
target_include_directories(porodem_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${HDF5_INCLUDE_DIRS})
target_link_libraries(porodem_jobs PUBLIC porodem_solver SQLite::SQLite3 ${HDF5_C_LIBRARIES}
                      Threads::Threads PRIVATE Eigen3::Eigen porodem_warnings)
# Eigen: the Levenberg-Marquardt step of calibration.cpp (its one user; no header shows it).
# jobs/job_input.cpp reads porodem/solver_identity.hpp from the build stamp.
add_dependencies(porodem_jobs porodem_build_stamp)
