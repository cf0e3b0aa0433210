# One GoogleTest target per module, registered with gaitevo_add_test.
find_package(GTest REQUIRED)
include(GoogleTest)

# gaitevo_add_test(NAME SOURCES... [LIBS libs...] [COST c])
# COST: ctest starts costlier tests first (a clean tree has no timing data yet), so that a
# long test does not start last and leave one core idle at the end.
function(gaitevo_add_test name)
  cmake_parse_arguments(T "" "COST" "LIBS" ${ARGN})
  if(NOT T_COST)
    set(T_COST 0)
  endif()
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} gaitevo_common GTest::gtest_main gaitevo_flags)
  target_compile_definitions(${name} PRIVATE
    GAITEVO_BIN="$<TARGET_FILE:gaitevo>"
    GAITEVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} gaitevo)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 COST ${T_COST})
endfunction()

# The system python3 (not a venv's) for the tests that run the project's scripts: the export
# checks (they also need numpy) and the fall-cause check.
find_program(GAITEVO_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)

file(GLOB GAITEVO_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS GAITEVO_TEST_DIRS)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
