# The HTML report: page data from trials and run folders, filled into viewer/'s template.
file(GLOB GAITEVO_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gaitevo_report STATIC ${GAITEVO_REPORT_SOURCES})
target_include_directories(gaitevo_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitevo_report PUBLIC gaitevo_common nlohmann_json::nlohmann_json PRIVATE gaitevo_flags)
# Where the template lies relative to the executable (build tree and install alike).
target_compile_definitions(gaitevo_report PRIVATE GAITEVO_DATADIR_REL="${GAITEVO_DATADIR_REL}")
