# The HTML report: the library (GoogleTest) and the page in a real browser (headless
# chromium driven by playwright-core from the viewer's npm install).
gaitevo_add_test(report_test report_test.cpp LIBS gaitevo_report)
if(TARGET gaitevo_viewer)
  add_dependencies(report_test gaitevo_viewer)
endif()

find_program(GAITEVO_CHROMIUM NAMES chromium chromium-browser PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT TARGET gaitevo_viewer)
  message(STATUS "report browser tests: off (GAITEVO_VIEWER is OFF)")
  return()
endif()
if(NOT GAITEVO_CHROMIUM)
  message(STATUS "report browser tests: off (no chromium; Debian: apt-get install chromium)")
  return()
endif()

set(R ${CMAKE_CURRENT_BINARY_DIR})
set(RUN ${R}/browser-run)
set(SHOTS ${R}/screenshots)
set(BROWSER_TEST ${GAITEVO_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
    --node-modules ${GAITEVO_NODE_MODULES} --chromium ${GAITEVO_CHROMIUM} --out-dir ${SHOTS})

# 1 - A real run folder from a small evolution (the GA refreshes report.html through the hook).
add_test(NAME report.setup.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${RUN} ${R}/long.html ${SHOTS})
add_test(NAME report.setup.evolve
         COMMAND $<TARGET_FILE:gaitevo> evolve --out ${RUN} --generations 8 --population 16 --seed 3
                 --set run.report_every=4)
add_test(NAME report.setup.report COMMAND $<TARGET_FILE:gaitevo> report ${RUN} --out ${RUN}/cli_report.html)
# A 10 s trial that does not stop at the fall: the size budget (< 5 MB) and eval --replay.
add_test(NAME report.setup.long
         COMMAND $<TARGET_FILE:gaitevo> eval --random-genome 11 --set trial.stop_on_fall=false
                 --replay ${R}/long.html)
set_tests_properties(report.setup.clean PROPERTIES FIXTURES_SETUP report_clean)
set_tests_properties(report.setup.evolve PROPERTIES FIXTURES_SETUP report_run FIXTURES_REQUIRED report_clean)
set_tests_properties(report.setup.report PROPERTIES FIXTURES_SETUP report_cli FIXTURES_REQUIRED report_run)
set_tests_properties(report.setup.long PROPERTIES FIXTURES_SETUP report_long FIXTURES_REQUIRED report_clean)

# 2 - What the run left and what the browser sees.
add_test(NAME report.evolve_wrote_report COMMAND ${CMAKE_COMMAND} -E md5sum ${RUN}/report.html)
set_tests_properties(report.evolve_wrote_report PROPERTIES FIXTURES_REQUIRED report_run)
add_test(NAME report.browser.run COMMAND ${BROWSER_TEST} --report ${RUN}/cli_report.html --generations 8)
add_test(NAME report.browser.long COMMAND ${BROWSER_TEST} --report ${R}/long.html)
add_test(NAME report.browser.partial
         COMMAND ${BROWSER_TEST} --report ${R}/long.html --strip trajectory,trace --expect-problem trajectory)
# The replay draws the trajectory's world: a sloped plane, a box, a sphere, a marker and a
# course set into the long trial's page; and a page without a world shows the ground z = 0.
add_test(NAME report.browser.world
         COMMAND ${BROWSER_TEST} --report ${R}/long.html --world ${CMAKE_CURRENT_SOURCE_DIR}/world_slope_box.json)
add_test(NAME report.browser.no_world COMMAND ${BROWSER_TEST} --report ${R}/long.html --strip trajectory.world)
set_tests_properties(report.browser.run PROPERTIES FIXTURES_REQUIRED report_cli TIMEOUT 300 RESOURCE_LOCK chromium)
set_tests_properties(report.browser.long report.browser.partial report.browser.world report.browser.no_world
                     PROPERTIES FIXTURES_REQUIRED report_long TIMEOUT 300 RESOURCE_LOCK chromium)
