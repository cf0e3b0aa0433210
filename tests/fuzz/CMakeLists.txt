# Fuzz targets of every loader (docs/RELIABILITY.md, "Fuzzing"). In every build tree each
# target is also built with replay_main.cpp as NAME_fuzz_replay, and ctest replays its seed and
# regression corpus (corpus/NAME). With -DGAITEVO_FUZZ=ON (clang) NAME_fuzz is the libFuzzer
# executable, and ctest runs each for GAITEVO_FUZZ_SECONDS; bench/fuzz runs them long.
set(GAITEVO_FUZZ_TARGETS checkpoint genome config set stats_csv battery_cache)
set(GAITEVO_FUZZ_SECONDS 8 CACHE STRING "seconds each fuzz target runs under ctest")

add_custom_target(fuzz_targets)
foreach(t IN LISTS GAITEVO_FUZZ_TARGETS)
  # The harness is compiled once (an object library) for both executables.
  add_library(${t}_fuzz_harness OBJECT ${t}_fuzz.cpp)
  target_link_libraries(${t}_fuzz_harness PRIVATE gaitevo_master gaitevo_report gaitevo_common gaitevo_flags)
  add_executable(${t}_fuzz_replay $<TARGET_OBJECTS:${t}_fuzz_harness> replay_main.cpp)
  target_link_libraries(${t}_fuzz_replay PRIVATE gaitevo_master gaitevo_report gaitevo_common gaitevo_flags)
  add_test(NAME fuzz.${t}.corpus COMMAND ${t}_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz.${t}.corpus PROPERTIES LABELS "fuzz;unit" TIMEOUT 120)
  add_dependencies(fuzz_targets ${t}_fuzz_replay)
  if(GAITEVO_FUZZ)
    add_executable(${t}_fuzz $<TARGET_OBJECTS:${t}_fuzz_harness>)
    target_link_libraries(${t}_fuzz PRIVATE gaitevo_master gaitevo_report gaitevo_common gaitevo_flags)
    target_link_options(${t}_fuzz PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz.${t}.run
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:${t}_fuzz>
                     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${GAITEVO_FUZZ_SECONDS})
    set_tests_properties(fuzz.${t}.run PROPERTIES LABELS "fuzz" TIMEOUT 600)
    add_dependencies(fuzz_targets ${t}_fuzz)
  endif()
endforeach()
