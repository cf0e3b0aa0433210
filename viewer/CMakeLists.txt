# The report template: npm ci (pinned by package-lock.json, node_modules inside the build
# folder), then build_template.mjs bundles three.js, uPlot and src/ into ONE html file.
find_program(GAITEVO_NODE NAMES node nodejs)
find_program(GAITEVO_NPM NAMES npm)
if(NOT GAITEVO_NODE OR NOT GAITEVO_NPM)
  message(FATAL_ERROR "GAITEVO_VIEWER needs node and npm (Debian: apt-get install nodejs npm), "
                      "or configure with -DGAITEVO_VIEWER=OFF to build without the HTML report")
endif()

set(GAITEVO_NPM_DIR ${CMAKE_CURRENT_BINARY_DIR}/npm)
set(GAITEVO_NODE_MODULES ${GAITEVO_NPM_DIR}/node_modules CACHE INTERNAL "node_modules of the viewer build")
set(GAITEVO_NPM_STAMP ${GAITEVO_NPM_DIR}/npm-ci.stamp)
file(MAKE_DIRECTORY ${GAITEVO_NPM_DIR})
set(GAITEVO_REPORT_TEMPLATE ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/gaitevo/report_template.html
    CACHE INTERNAL "the built report template")

add_custom_command(
  OUTPUT ${GAITEVO_NPM_STAMP}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${GAITEVO_NPM_DIR}
  COMMAND ${GAITEVO_NPM} ci --no-audit --no-fund --prefer-offline --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${GAITEVO_NPM_STAMP}
  WORKING_DIRECTORY ${GAITEVO_NPM_DIR}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "viewer: npm ci (three.js, uPlot, esbuild, playwright-core)"
  VERBATIM)

file(GLOB_RECURSE GAITEVO_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
add_custom_command(
  OUTPUT ${GAITEVO_REPORT_TEMPLATE}
  COMMAND ${GAITEVO_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build_template.mjs
          --node-modules ${GAITEVO_NODE_MODULES} --out ${GAITEVO_REPORT_TEMPLATE}
  DEPENDS ${GAITEVO_NPM_STAMP} ${CMAKE_CURRENT_SOURCE_DIR}/build_template.mjs ${GAITEVO_VIEWER_SOURCES}
  COMMENT "viewer: building the report template"
  VERBATIM)
add_custom_target(gaitevo_viewer ALL DEPENDS ${GAITEVO_REPORT_TEMPLATE})

install(FILES ${GAITEVO_REPORT_TEMPLATE} DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitevo)
