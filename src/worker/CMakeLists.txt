# Worker ranks: the evaluation loop.
file(GLOB GAITEVO_WORKER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gaitevo_worker STATIC ${GAITEVO_WORKER_SOURCES})
target_include_directories(gaitevo_worker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitevo_worker PUBLIC gaitevo_common MPI::MPI_CXX gaitevo_flags)
# Only the C API of MPI is used; skip the deprecated C++ bindings (and their warnings).
target_compile_definitions(gaitevo_worker PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
