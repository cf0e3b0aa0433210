# Shell-driven tests of `gaitevo evolve` with real mpirun (OpenMPI, --oversubscribe).
# They share the cores, so they run one at a time (RESOURCE_LOCK).
#
# scripts/test runs two trees and gives each test to the one where it finds the most
# (docs/RELIABILITY.md, "Which tree runs what"); a plain ctest in either tree runs them all.
# release_tree: properties of the shipped (GCC, -O2) binary: byte-identical files for any rank
# count and after any signal or kill -9, and the scheduler benchmark.
# sanitize_tree: the failure paths (a dead or hung worker, refusals, corrupt checkpoints),
# where AddressSanitizer has found a use-after-free before.
set(GAITEVO_MPI_RELEASE_TESTS np_determinism resume_signal resume_kill9 bench_scheduler randomised)
set(GAITEVO_MPI_SANITIZE_TESTS checkpoint_fallback refusals worker_death hung_worker)
foreach(t IN LISTS GAITEVO_MPI_RELEASE_TESTS GAITEVO_MPI_SANITIZE_TESTS)
  if(t IN_LIST GAITEVO_MPI_RELEASE_TESTS)
    set(tree release_tree)
  else()
    set(tree sanitize_tree)
  endif()
  add_test(NAME mpi.${t}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.sh $<TARGET_FILE:gaitevo>)
  # COST: started first, so that the serial chain under the lock does not start last (a clean
  # tree has no ctest cost data yet).
  set_tests_properties(mpi.${t} PROPERTIES TIMEOUT 300 RESOURCE_LOCK gaitevo_mpi COST 100
                       LABELS "mpi;${tree}")
endforeach()
