# porodem_api: routes, JSON, validation. dispatch(request) -> response, no sockets.
file(GLOB_RECURSE API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(porodem_api STATIC ${API_SOURCES})
target_include_directories(porodem_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(porodem_api PUBLIC porodem_jobs PRIVATE porodem_warnings)
