# The MuJoCo engine (issue 15): only in a build with MuJoCo.
if(GAITEVO_HAVE_MUJOCO)
  gaitevo_add_test(mujoco_test mujoco_test.cpp)
  target_include_directories(mujoco_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
endif()
