# Regression guard for the committed champions (results/flat-seed<N>.genome): each must
# still walk under the current model (issue 5's criteria).
add_test(NAME results.champions_still_walk
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/champions_walk_test.sh $<TARGET_FILE:gaitevo> ${PROJECT_SOURCE_DIR}/results)
set_tests_properties(results.champions_still_walk PROPERTIES TIMEOUT 300)
gaitevo_add_test(champions_test champions_test.cpp)
