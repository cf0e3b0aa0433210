# The gaitevo executable: one subcommand per cmd_*.cpp.
file(GLOB GAITEVO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gaitevo ${GAITEVO_APP_SOURCES})
target_include_directories(gaitevo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitevo PRIVATE gaitevo_report gaitevo_master gaitevo_worker gaitevo_common CLI11::CLI11
                      gaitevo_flags)
install(TARGETS gaitevo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
