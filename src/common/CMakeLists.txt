# What every rank needs: model, controller, trial, genome, config.
file(GLOB GAITEVO_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The MuJoCo world is compiled only with MuJoCo (world_select.cpp says which engines exist).
list(REMOVE_ITEM GAITEVO_COMMON_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/world_mujoco.cpp)
if(GAITEVO_HAVE_MUJOCO)
  list(APPEND GAITEVO_COMMON_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/world_mujoco.cpp)
endif()
add_library(gaitevo_common STATIC ${GAITEVO_COMMON_SOURCES})
target_include_directories(gaitevo_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitevo_common
  PUBLIC PkgConfig::ODE Eigen3::Eigen Boost::serialization nlohmann_json::nlohmann_json
         tomlplusplus::tomlplusplus gaitevo_flags)
if(GAITEVO_HAVE_MUJOCO)
  target_link_libraries(gaitevo_common PUBLIC mujoco::mujoco)
  target_compile_definitions(gaitevo_common PUBLIC GAITEVO_HAVE_MUJOCO=1)
endif()
