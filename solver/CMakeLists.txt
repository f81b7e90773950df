# porodem_solver: the physics. Depends on nothing of the project; no I/O beyond ResultSink.
file(GLOB_RECURSE SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(porodem_solver STATIC ${SOLVER_SOURCES})
# porodem/version.hpp comes from the build stamp (top-level CMakeLists.txt), at build time.
add_dependencies(porodem_solver porodem_build_stamp)
target_include_directories(porodem_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PORODEM_GENERATED_DIR})
target_link_libraries(porodem_solver
  PUBLIC nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE CGAL::CGAL Eigen3::Eigen porodem_warnings)
