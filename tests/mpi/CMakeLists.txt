# Shell-driven tests of `gaitevo evolve` with real mpirun (OpenMPI, --oversubscribe).
# They share the cores, so they run one at a time (RESOURCE_LOCK).
set(GAITEVO_MPI_TESTS
  np_determinism
  resume_signal
  resume_kill9
  checkpoint_fallback
  refusals
  worker_death
  bench_scheduler
  randomised
  hung_worker)
foreach(t IN LISTS GAITEVO_MPI_TESTS)
  add_test(NAME mpi.${t}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.sh $<TARGET_FILE:gaitevo>)
  # COST: started first, so that the serial chain under the lock does not start last (a clean
  # tree has no ctest cost data yet).
  set_tests_properties(mpi.${t} PROPERTIES TIMEOUT 300 RESOURCE_LOCK gaitevo_mpi COST 100
                       LABELS "mpi")
endforeach()
