# Browser tests (web.browser): real headless Chromium (Debian's chromium package) driven by playwright-core
# from web/node_modules, against the built server (`porodem serve`). Screenshots and timings
# go to ${PORODEM_TEST_OUTPUT}/web. Node.js is required at configure time (web/); a missing
# Chromium fails the test with a message, it never passes silently.
add_test(NAME web.browser
         COMMAND ${PORODEM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser.test.mjs
                 $<TARGET_FILE:porodem> ${PORODEM_TEST_OUTPUT}/web)
# Two workers and a browser fill the 2-core machine: run it alone.
set_tests_properties(web.browser PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE)

# Unit tests of the front end's pure modules (adapt, format, params, summary): node's own
# test runner, no browser, well under a second.
file(GLOB web_unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.test.mjs)
add_test(NAME web.unit COMMAND ${PORODEM_NODE} --test ${web_unit_tests})
set_tests_properties(web.unit PROPERTIES TIMEOUT 60)

# Every response the front end reads, from the real service and from mock_server.mjs,
# against the schemas of `porodem openapi` (contract.test.mjs).
add_test(NAME web.contract COMMAND ${PORODEM_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/contract.test.mjs)
set_tests_properties(web.contract PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE
  ENVIRONMENT "PORODEM_BINARY=$<TARGET_FILE:porodem>")
