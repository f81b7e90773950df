# The browser front end, bundled at build time (no CDN). Output: ${PORODEM_WEB_DIST}.
set(PORODEM_WEB_DIST ${CMAKE_CURRENT_SOURCE_DIR}/dist CACHE INTERNAL "built web files")
