cmake_minimum_required(VERSION 3.20)
project(gaitevo VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GAITEVO_TESTS "Build the test suite" ON)
option(GAITEVO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GAITEVO_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; implies GAITEVO_SANITIZE)" OFF)
option(GAITEVO_WERROR "Treat warnings as errors" OFF)
option(GAITEVO_VIEWER "Build the HTML report template (needs node/npm)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

include(cmake/flags.cmake)

find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Boost 1.74 REQUIRED COMPONENTS serialization)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

include(GNUInstallDirs)
# Where the installed binary finds its data (report template, jobs), relative to bin/.
file(RELATIVE_PATH GAITEVO_DATADIR_REL "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CMAKE_INSTALL_DATADIR}/gaitevo")

add_subdirectory(src/common)
add_subdirectory(src/worker)
add_subdirectory(src/master)
add_subdirectory(src/report)
add_subdirectory(src/app)
if(GAITEVO_VIEWER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/CMakeLists.txt)
  find_program(GAITEVO_NPM_PROBE NAMES npm)
  if(GAITEVO_NPM_PROBE)
    add_subdirectory(viewer)
  else()
    message(WARNING "gaitevo: npm not found, building without the HTML report template "
                    "(apt-get install nodejs npm, or -DGAITEVO_VIEWER=OFF to silence this)")
  endif()
endif()

if(GAITEVO_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(DIRECTORY jobs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitevo/jobs USE_SOURCE_PERMISSIONS)
