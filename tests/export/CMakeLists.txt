# URDF through urdfdom (liburdfdom-dev), when installed.
find_package(urdfdom QUIET)
if(urdfdom_FOUND)
  gaitevo_add_test(urdf_test urdf_test.cpp LIBS urdfdom::urdfdom_model)
elseif(GAITEVO_MUJOCO STREQUAL "ON")
  message(FATAL_ERROR "GAITEVO_MUJOCO=ON (the engine-transfer checks) but no urdfdom: apt-get install liburdfdom-dev")
else()
  message(STATUS "URDF test: off (no urdfdom; Debian: apt-get install liburdfdom-dev)")
endif()

# The controller outside gaitevo (issue 15): `gaitevo export --controller` with a recorded
# trace, replayed by the numpy reference (scripts/controller_reference.py) to 1e-12 through the
# network, the mapping, the balance and steering reflexes and the servo law; mirrored with the output low-pass
# on and without it, and with the reflex in the heading frame and the range mapping.
execute_process(COMMAND ${GAITEVO_SYSTEM_PYTHON} -c "import numpy" RESULT_VARIABLE GAITEVO_NUMPY_RC
                OUTPUT_QUIET ERROR_QUIET)
if(NOT GAITEVO_SYSTEM_PYTHON OR NOT GAITEVO_NUMPY_RC EQUAL 0)
  if(GAITEVO_MUJOCO STREQUAL "ON")
    message(FATAL_ERROR "GAITEVO_MUJOCO=ON (the engine-transfer checks) but no /usr/bin/python3 with numpy: apt-get install python3-numpy")
  endif()
  message(STATUS "export tests: off (no /usr/bin/python3 with numpy; Debian: apt-get install python3-numpy)")
  return()
endif()
set(E ${CMAKE_CURRENT_BINARY_DIR})
foreach(case IN ITEMS plain lowpass heading)
  set(extra "")
  if(case STREQUAL "lowpass")
    set(extra --set controller.output_tau=0.05)
  elseif(case STREQUAL "heading")
    set(extra --set controller.heading_frame=true --set controller.output_mapping=range)
  endif()
  add_test(NAME export.controller.${case}.write
           COMMAND $<TARGET_FILE:gaitevo> export --controller ${E}/${case}.json --trace-s 4
                   --genome ${PROJECT_SOURCE_DIR}/results/robust-seed1.genome ${extra})
  add_test(NAME export.controller.${case}.numpy
           COMMAND ${GAITEVO_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/controller_reference.py ${E}/${case}.json
                   --tolerance 1e-12)
  set_tests_properties(export.controller.${case}.numpy PROPERTIES DEPENDS export.controller.${case}.write)
endforeach()
# The steering reflex (a course champion with the goal and ray inputs) on a course with one
# tall box, so that the waypoint and the rays both turn it: export_steering_case(NAME COURSE
# TAMPER_KEY FACTOR SETS...) writes the file, replays it to 1e-12, and checks that the
# reference notices the steering block's TAMPER_KEY multiplied by FACTOR (exit 1): the rule is
# exercised, not skipped.
function(export_steering_case name course key factor)
  set(f ${E}/${name}.json)
  add_test(NAME export.controller.${name}.write
           COMMAND $<TARGET_FILE:gaitevo> export --controller ${f} --trace-s 4
                   --genome ${PROJECT_SOURCE_DIR}/results/course-heading-seed2.genome
                   --set controller.avoid_gain=1 --set controller.range_height_m=0.3 ${ARGN}
                   "--set=world.course=\"${course}\"")
  add_test(NAME export.controller.${name}.numpy
           COMMAND ${GAITEVO_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/controller_reference.py ${f}
                   --tolerance 1e-12)
  add_test(NAME export.controller.${name}.tampered
           COMMAND sh -c "${GAITEVO_SYSTEM_PYTHON} -c \"import json; c = json.load(open('${f}')); c['steering']['${key}'] *= ${factor}; json.dump(c, open('${E}/${name}-tampered.json', 'w'))\" || exit 2; ${GAITEVO_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/controller_reference.py ${E}/${name}-tampered.json; test $? -eq 1")
  set_tests_properties(export.controller.${name}.numpy export.controller.${name}.tampered
                       PROPERTIES DEPENDS export.controller.${name}.write)
endfunction()
# The box ahead on the right.
set(right_box "course-1; start 0 0 0; waypoints 8 1; obstacles 2.5 -1.0 0 0.4 1.0 1.0")
export_steering_case(steering "${right_box}" avoid_gain 1.1)
# With the turn's rate limit (controller.steer_rate_deg_s).
export_steering_case(steering_rate "${right_box}" steer_rate_deg_s 1.5 --set controller.steer_rate_deg_s=20)
# With the yield to the side where the rays saw the box (controller.steer_yield_s): the box
# on the left of a waypoint to the left.
export_steering_case(steering_yield "course-1; start 0 0 0; waypoints 8 2; obstacles 2.5 1.0 0 0.4 1.0 1.0"
                     steer_yield_s 4 --set controller.steer_yield_s=0.5)
# A file without a trace is refused by the reference (exit 2), not passed.
add_test(NAME export.controller.notrace
         COMMAND ${CMAKE_COMMAND} -E env sh -c
                 "$<TARGET_FILE:gaitevo> export --controller ${E}/notrace.json --genome ${PROJECT_SOURCE_DIR}/results/flat-seed1.genome || exit 1; ${GAITEVO_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/controller_reference.py ${E}/notrace.json; test $? -eq 2")
# The reference is a check that can fail: the plain file with its hip-rate scale 25x off (the
# inputs recomputed from the trace's state then differ) is refused with exit 1.
add_test(NAME export.controller.tampered
         COMMAND ${CMAKE_COMMAND} -E env sh -c
                 "${GAITEVO_SYSTEM_PYTHON} -c \"import json; c = json.load(open('${E}/plain.json')); [d.update(scale=25 * d['scale']) for d in c['inputs'] if d['kind'] == 'hip_rate']; json.dump(c, open('${E}/tampered.json', 'w'))\" || exit 2; ${GAITEVO_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/controller_reference.py ${E}/tampered.json; test $? -eq 1")
set_tests_properties(export.controller.tampered PROPERTIES DEPENDS export.controller.plain.write)
