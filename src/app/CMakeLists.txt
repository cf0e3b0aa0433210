# The gaitevo executable: one subcommand per cmd_*.cpp.
file(GLOB GAITEVO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gaitevo ${GAITEVO_APP_SOURCES})
target_include_directories(gaitevo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitevo PRIVATE gaitevo_report gaitevo_master gaitevo_worker gaitevo_common CLI11::CLI11
                      gaitevo_flags)
# Every file here instantiates the same header-only CLI11 and nlohmann-json code; compiled as
# two unity batches (one per core) it is generated twice instead of twelve times
# (docs/RELIABILITY.md, "Build time"). No numerical code lives here.
if(GAITEVO_UNITY_BUILD)
  set_target_properties(gaitevo PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 7)
endif()
install(TARGETS gaitevo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
