# Browser tests: real headless Chromium (Debian's chromium package) driven by playwright-core
# from web/node_modules, against the built server (`porodem serve`). Screenshots and timings
# go to ${PORODEM_TEST_OUTPUT}/web. Node.js is required at configure time (web/); a missing
# Chromium fails the test with a message, it never passes silently.
add_test(NAME web.browser
         COMMAND ${PORODEM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser.test.mjs
                 $<TARGET_FILE:porodem> ${PORODEM_TEST_OUTPUT}/web)
# Two workers and a browser fill the 2-core machine: run it alone.
set_tests_properties(web.browser PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE)
