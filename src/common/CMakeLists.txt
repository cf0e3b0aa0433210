# What every rank needs: model, controller, trial, genome, config.
file(GLOB GAITEVO_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gaitevo_common STATIC ${GAITEVO_COMMON_SOURCES})
target_include_directories(gaitevo_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitevo_common
  PUBLIC PkgConfig::ODE Eigen3::Eigen Boost::serialization nlohmann_json::nlohmann_json
         tomlplusplus::tomlplusplus gaitevo_flags)
