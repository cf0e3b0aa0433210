# Faults around every durable write (docs/RELIABILITY.md): failpoints at each step of each
# file's atomic write, and the real faults (full disk, read-only folder, signals during a
# checkpoint write, a second evolve, a hand-damaged stats.csv, a worker's NaN result).
# Exit 77 is a skip (no root for the tmpfs mounts). Labelled sanitize_tree: scripts/test runs them
# in the sanitizer tree only (tests/mpi/CMakeLists.txt).
set(GAITEVO_FAULT_TESTS failpoints real_faults bad_results)
foreach(t IN LISTS GAITEVO_FAULT_TESTS)
  add_test(NAME faults.${t}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.sh $<TARGET_FILE:gaitevo>)
  set_tests_properties(faults.${t} PROPERTIES TIMEOUT 600 RESOURCE_LOCK gaitevo_mpi COST 100
                       SKIP_RETURN_CODE 77 LABELS "faults;sanitize_tree")
endforeach()
# The report's failpoint cases alone, in the main tree (the sanitizer tree has no template).
add_test(NAME faults.failpoints_report
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/failpoints_test.sh $<TARGET_FILE:gaitevo> report)
set_tests_properties(faults.failpoints_report PROPERTIES TIMEOUT 300 RESOURCE_LOCK gaitevo_mpi COST 50
                     SKIP_RETURN_CODE 77 LABELS "faults;release_tree")
