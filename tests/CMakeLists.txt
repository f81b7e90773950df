# One GoogleTest executable per layer; tests/ mirrors the source tree.
# Reference values with tolerances live in tests/data and are read by the tests.
set(PORODEM_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(PORODEM_TEST_OUTPUT ${CMAKE_BINARY_DIR}/test-output)
file(MAKE_DIRECTORY ${PORODEM_TEST_OUTPUT})

function(porodem_test_layer name dir lib)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${lib} GTest::gtest_main porodem_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PORODEM_TEST_DATA="${PORODEM_TEST_DATA}"
    PORODEM_TEST_OUTPUT="${PORODEM_TEST_OUTPUT}" PORODEM_BINARY="$<TARGET_FILE:porodem>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

porodem_test_layer(porodem_solver_tests solver porodem_solver)
porodem_test_layer(porodem_jobs_tests jobs porodem_jobs)
porodem_test_layer(porodem_api_tests api porodem_api)
porodem_test_layer(porodem_server_tests server porodem_server)
add_subdirectory(web)  # browser tests (tests/web/CMakeLists.txt)

# The OpenAPI document against Redocly CLI's recommended rules (web/ installs @redocly/cli).
add_test(NAME api.openapi_lint
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/api/openapi_lint.sh $<TARGET_FILE:porodem>
                 ${CMAKE_SOURCE_DIR}/web/node_modules/.bin/redocly
                 ${CMAKE_CURRENT_SOURCE_DIR}/api/redocly.yaml ${PORODEM_TEST_OUTPUT}/openapi)
set_tests_properties(api.openapi_lint PROPERTIES TIMEOUT 120)

# The Python client (clients/python) with pytest against a real `porodem serve`. Debian's
# interpreter: it sees the Debian packages numpy, h5py, matplotlib and pytest.
find_program(PORODEM_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT PORODEM_SYSTEM_PYTHON)
  find_program(PORODEM_SYSTEM_PYTHON python3)
endif()
add_test(NAME clients.python
         COMMAND ${PORODEM_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/clients/python)
set_tests_properties(clients.python PROPERTIES TIMEOUT 900
  ENVIRONMENT "PORODEM_BINARY=$<TARGET_FILE:porodem>;PORODEM_TEST_OUTPUT=${PORODEM_TEST_OUTPUT}")
