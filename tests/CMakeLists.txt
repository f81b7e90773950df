# One GoogleTest executable per layer; tests/ mirrors the source tree.
# Reference values with tolerances live in tests/data and are read by the tests.
set(PORODEM_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(PORODEM_TEST_OUTPUT ${CMAKE_BINARY_DIR}/test-output)
file(MAKE_DIRECTORY ${PORODEM_TEST_OUTPUT})

# The one-node Slurm cluster is tried once per CTest run, by this fixture; the tests that
# need it read its verdict (tests/jobs/slurm_test_cluster.hpp) instead of each trying again
# (15 tries of ~35 s where slurmd cannot start). Under CI=true a cluster that does not start
# fails this test and the Slurm tests, with slurmd's reason.
set(PORODEM_SLURM_PROBE_DIR ${PORODEM_TEST_OUTPUT}/slurm-probe)
add_test(NAME slurm_cluster_probe
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/jobs/slurm_cluster.sh probe ${PORODEM_SLURM_PROBE_DIR})
set_tests_properties(slurm_cluster_probe PROPERTIES FIXTURES_SETUP slurm_cluster TIMEOUT 240)

# `slurm_tests`: gtest filter of the layer's tests that need the cluster (optional).
function(porodem_test_layer name dir lib)
  set(slurm_tests "${ARGN}")
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE ${lib} GTest::gtest_main porodem_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PORODEM_TEST_DATA="${PORODEM_TEST_DATA}"
    PORODEM_TEST_OUTPUT="${PORODEM_TEST_OUTPUT}" PORODEM_BINARY="$<TARGET_FILE:porodem>")
  if(slurm_tests)
    gtest_discover_tests(${name} TEST_FILTER "-${slurm_tests}" DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 600)
    gtest_discover_tests(${name} TEST_FILTER "${slurm_tests}" DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED slurm_cluster
                         ENVIRONMENT "PORODEM_SLURM_PROBE=${PORODEM_SLURM_PROBE_DIR}/verdict")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

porodem_test_layer(porodem_solver_tests solver porodem_solver)
porodem_test_layer(porodem_jobs_tests jobs porodem_jobs "SlurmExecutorTest.*")
porodem_test_layer(porodem_api_tests api porodem_api)
porodem_test_layer(porodem_server_tests server porodem_server "SlurmServeTest.*")
add_subdirectory(web)  # browser tests (tests/web/CMakeLists.txt)

# The OpenAPI document against Redocly CLI's recommended rules (web/ installs @redocly/cli).
add_test(NAME api.openapi_lint
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/api/openapi_lint.sh $<TARGET_FILE:porodem>
                 ${CMAKE_SOURCE_DIR}/web/node_modules/.bin/redocly
                 ${CMAKE_CURRENT_SOURCE_DIR}/api/redocly.yaml ${PORODEM_TEST_OUTPUT}/openapi)
set_tests_properties(api.openapi_lint PROPERTIES TIMEOUT 120)

# docs/MODEL.md's field table is `porodem fields --markdown` (one home: the field table).
add_test(NAME docs.model_field_table
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/model_field_table.sh $<TARGET_FILE:porodem>
                 ${CMAKE_SOURCE_DIR}/docs/MODEL.md)
set_tests_properties(docs.model_field_table PROPERTIES TIMEOUT 60)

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
