# porodem: the one executable (CLI commands, Beast HTTP transport, static files).
file(GLOB_RECURSE SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER SERVER_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(porodem_server STATIC ${SERVER_SOURCES})
target_include_directories(porodem_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(porodem_server PUBLIC porodem_api Boost::boost Threads::Threads
                      PRIVATE porodem_warnings)
target_compile_definitions(porodem_server PRIVATE
  PORODEM_WEB_DIR="${PORODEM_WEB_DIST}")
add_executable(porodem main.cpp)
target_link_libraries(porodem PRIVATE porodem_server porodem_warnings)
set_target_properties(porodem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
