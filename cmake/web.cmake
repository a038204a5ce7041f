# The console's bundle web/dist/console.js (docs/console.md), rebuilt by `make` whenever web/src or web/build.mjs
# changed, so that the page the bridge serves is the page of this checkout: `npm ci` in web/ builds it once, and
# without this target a checkout updated after that served the old page (and the browser tests tested it).
# Only where npm's packages are there (web/node_modules: `npm ci`, scripts/test.sh does it); otherwise the
# configure step says the page is missing (cmake/install.cmake) and the browser tests skip themselves.
find_program(AY_NODE node)
if(AY_NODE AND EXISTS ${PROJECT_SOURCE_DIR}/web/node_modules/esbuild)
  file(GLOB AY_WEB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/src/*.js)
  add_custom_command(
    OUTPUT ${PROJECT_SOURCE_DIR}/web/dist/console.js
    COMMAND ${AY_NODE} build.mjs
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web
    DEPENDS ${AY_WEB_SOURCES} ${PROJECT_SOURCE_DIR}/web/build.mjs
    COMMENT "active_yoke: bundling the console page (web/dist/console.js)"
    VERBATIM)
  add_custom_target(console_bundle ALL DEPENDS ${PROJECT_SOURCE_DIR}/web/dist/console.js)
endif()
