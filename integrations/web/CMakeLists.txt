# The web viewer (docs/web.md): integrations/web bundled into build/integrations/web/dist
# (index.html, viewer.js, viewer.css), installed as share/primshade/web/. Its npm packages
# (three.js, esbuild, playwright-core; pinned by package-lock.json) are installed by `npm ci`
# into the build folder, never into the source tree; the look it runs is `primshade export
# glsl --es --uniforms` of the built primshade (the generic program: any style maps onto it).
# Without node and npm the viewer is not built and its tests fail (scripts/install-deps.sh
# installs them).
find_program(PRIMSHADE_NODE node)
find_program(PRIMSHADE_NPM npm)
set(_src ${CMAKE_CURRENT_SOURCE_DIR})
set(_npm ${CMAKE_CURRENT_BINARY_DIR}/npm)
set(_look ${CMAKE_CURRENT_BINARY_DIR}/look)
set(_dist ${CMAKE_CURRENT_BINARY_DIR}/dist)
set(PRIMSHADE_WEB_DIST ${_dist} PARENT_SCOPE)
set(PRIMSHADE_WEB_NODE_MODULES ${_npm}/node_modules PARENT_SCOPE)
set(PRIMSHADE_WEB_NODE ${PRIMSHADE_NODE} PARENT_SCOPE)
if(NOT PRIMSHADE_NODE OR NOT PRIMSHADE_NPM)
  message(STATUS "web viewer: node or npm not found, not built (scripts/install-deps.sh installs them)")
  return()
endif()

add_custom_command(OUTPUT ${_npm}/node_modules/.package-lock.json
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_npm}
  COMMAND ${CMAKE_COMMAND} -E copy ${_src}/package.json ${_src}/package-lock.json ${_npm}
  COMMAND ${PRIMSHADE_NPM} ci --prefix ${_npm} --no-audit --no-fund --ignore-scripts --loglevel=error
  DEPENDS ${_src}/package.json ${_src}/package-lock.json
  COMMENT "web viewer: npm ci (three.js, esbuild, playwright-core from package-lock.json)")
add_custom_command(OUTPUT ${_look}/look_es.glsl ${_look}/look_es.json
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_look}
  COMMAND $<TARGET_FILE:primshade> export glsl builtin:default --es --uniforms -q -o ${_look}/look_es.glsl
  DEPENDS primshade
  COMMENT "web viewer: primshade export glsl --es --uniforms")
file(GLOB _js CONFIGURE_DEPENDS ${_src}/src/*.js)
add_custom_command(OUTPUT ${_dist}/index.html ${_dist}/viewer.js ${_dist}/viewer.css
  COMMAND ${PRIMSHADE_NODE} ${_src}/build.mjs ${_dist} ${_look} ${_npm}/node_modules
  DEPENDS ${_npm}/node_modules/.package-lock.json ${_look}/look_es.glsl ${_look}/look_es.json ${_js}
          ${_src}/build.mjs ${_src}/index.html ${_src}/viewer.css ${PROJECT_SOURCE_DIR}/styles/default.json
  COMMENT "web viewer: esbuild bundle")
add_custom_target(web_viewer ALL DEPENDS ${_dist}/index.html ${_dist}/viewer.js ${_dist}/viewer.css)
install(FILES ${_dist}/index.html ${_dist}/viewer.js ${_dist}/viewer.css DESTINATION ${CMAKE_INSTALL_DATADIR}/primshade/web)
