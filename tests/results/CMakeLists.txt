# Regression guard for the committed champions (results/*.genome): fingerprints, fitness bit
# for bit, the walking criterion for those listed in results/WALKING, and the robustness battery
# of those with a FILE.robustness.json.
gaitevo_add_test(champions_test champions_test.cpp LIBS gaitevo_master COST 100)

# scripts/fall_cause.py names why a course champion falls: on held-out course 1000008,
# results/course-seed6.genome's left thigh touches a 1.07-m box at 4.58 s with the torso upright
# (docs/RESULTS.md, "Courses"); a genome file is refused as not a trajectory.
if(GAITEVO_SYSTEM_PYTHON)
  set(F ${CMAKE_CURRENT_BINARY_DIR}/fall_cause)
  add_test(NAME results.fall_cause.obstacle
           COMMAND sh -c "mkdir -p ${F} && $<TARGET_FILE:gaitevo> eval --genome ${PROJECT_SOURCE_DIR}/results/course-seed6.genome --set world.course_seed=1000008 --set randomize.trials=0 --duration 60 --trajectory ${F}/t.json > /dev/null && ${GAITEVO_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/fall_cause.py ${F}/t.json")
  set_tests_properties(results.fall_cause.obstacle PROPERTIES PASS_REGULAR_EXPRESSION
                       "fall at 4\\.58 s: torso tilt 2\\.[0-9] deg, height 1\\.01 of its start; nearest obstacle to a limb or the head: -?0\\.0[01] m \\(l_thigh, a box 1\\.07 m tall\\)")
  add_test(NAME results.fall_cause.refuses_other_files
           COMMAND ${GAITEVO_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/fall_cause.py ${PROJECT_SOURCE_DIR}/results/flat-seed1.genome)
  set_tests_properties(results.fall_cause.refuses_other_files PROPERTIES
                       PASS_REGULAR_EXPRESSION "not a gaitevo trajectory")
else()
  message(STATUS "python3 not found: the fall_cause.py tests are skipped")
endif()
