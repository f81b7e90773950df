# porodem_solver: the physics. Depends on nothing of the project; no I/O beyond ResultSink.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/porodem/version.hpp @ONLY)
file(GLOB_RECURSE SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(porodem_solver STATIC ${SOLVER_SOURCES})
target_include_directories(porodem_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(porodem_solver
  PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE CGAL::CGAL porodem_warnings)
