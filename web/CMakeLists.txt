# The browser front end, bundled at build time (no CDN). Output: ${PORODEM_WEB_DIST}.
# `npm ci` runs only when node_modules is missing or package-lock.json changed; the bundle
# (build.mjs, esbuild) is rebuilt when a source changes. Part of ALL, so `cmake --build`
# builds it.
set(PORODEM_WEB_DIST ${CMAKE_CURRENT_SOURCE_DIR}/dist CACHE INTERNAL "built web files")

find_program(PORODEM_NPM npm)
find_program(PORODEM_NODE NAMES node nodejs)
if(NOT PORODEM_NPM OR NOT PORODEM_NODE)
  message(FATAL_ERROR
    "web: Node.js and npm are needed to build the browser front end, and were not found "
    "(node: ${PORODEM_NODE}, npm: ${PORODEM_NPM}). On Debian 12: apt-get install nodejs npm "
    "(cmake/setup.sh does this).")
endif()

set(web_dir ${CMAKE_CURRENT_SOURCE_DIR})
# npm writes node_modules/.package-lock.json on every install: missing when node_modules
# is, older than package-lock.json when the lock changed.
set(web_installed ${web_dir}/node_modules/.package-lock.json)
add_custom_command(
  OUTPUT ${web_installed}
  COMMAND ${PORODEM_NPM} ci --no-audit --no-fund
  COMMAND ${CMAKE_COMMAND} -E touch ${web_installed}
  DEPENDS ${web_dir}/package.json ${web_dir}/package-lock.json
  WORKING_DIRECTORY ${web_dir}
  COMMENT "web: npm ci"
  VERBATIM)

file(GLOB_RECURSE web_sources CONFIGURE_DEPENDS ${web_dir}/src/*.js ${web_dir}/src/*.css)
set(web_outputs ${PORODEM_WEB_DIST}/index.html ${PORODEM_WEB_DIST}/assets/app.js
                ${PORODEM_WEB_DIST}/assets/app.css ${PORODEM_WEB_DIST}/api-docs.html
                ${PORODEM_WEB_DIST}/assets/redoc.standalone.js)
add_custom_command(
  OUTPUT ${web_outputs}
  COMMAND ${PORODEM_NODE} ${web_dir}/build.mjs ${PORODEM_WEB_DIST}
  DEPENDS ${web_sources} ${web_dir}/build.mjs ${web_dir}/index.html
          ${web_dir}/api-docs.html ${web_installed}
  WORKING_DIRECTORY ${web_dir}
  COMMENT "web: bundling the front end into ${PORODEM_WEB_DIST}"
  VERBATIM)
add_custom_target(porodem_web ALL DEPENDS ${web_outputs})
