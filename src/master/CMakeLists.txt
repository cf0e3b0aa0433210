# Rank 0: the GA, the scheduler, checkpoints.
file(GLOB GAITEVO_MASTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gaitevo_master STATIC ${GAITEVO_MASTER_SOURCES})
target_include_directories(gaitevo_master PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gaitevo_master PUBLIC gaitevo_worker gaitevo_common MPI::MPI_CXX Threads::Threads gaitevo_flags)
