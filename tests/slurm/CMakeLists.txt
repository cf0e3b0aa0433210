# The Slurm job scripts (jobs/*.sbatch) on a real single-node cluster started on localhost
# by cluster.sh. The fixture slurm_cluster starts it before the first test and stops it
# after the last, whether the tests pass or not (and its watchdog stops it if ctest dies).
# Without root, slurm-wlm or munge the tests are skipped. Serialised by one resource lock, and
# with the MPI tests by theirs (gaitevo_mpi), so a unit test may run beside them but no other
# multi-rank run; the two-node test (two slurmd) takes both of ctest's slots.
set(slurm_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(slurm_state ${CMAKE_CURRENT_BINARY_DIR}/cluster.env)
set(slurm_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(slurm_args $<TARGET_FILE:gaitevo> ${PROJECT_SOURCE_DIR} ${slurm_work} ${slurm_state})

add_test(NAME slurm.cluster_start COMMAND bash ${slurm_dir}/cluster.sh start ${slurm_state})
add_test(NAME slurm.cluster_stop COMMAND bash ${slurm_dir}/cluster.sh stop ${slurm_state})
set_tests_properties(slurm.cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster TIMEOUT 120)
set_tests_properties(slurm.cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster TIMEOUT 60)

add_test(NAME slurm.baseline COMMAND bash ${slurm_dir}/evolve_sbatch_test.sh baseline ${slurm_args})
set_tests_properties(slurm.baseline PROPERTIES FIXTURES_SETUP slurm_baseline TIMEOUT 120)

# Each job case under both launchers of jobs/evolve.sbatch: srun --mpi=pmix and mpirun.
set(slurm_tests slurm.seeds_sbatch)
set(slurm_baseline_tests)
foreach(launcher srun mpirun)
  foreach(case matches_mpirun requeue_resume bad_config worker_death hung_worker)
    set(name slurm.evolve_sbatch.${launcher}.${case})
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E env GAITEVO_LAUNCHER=${launcher}
      bash ${slurm_dir}/evolve_sbatch_test.sh ${case} ${slurm_args})
    list(APPEND slurm_tests ${name})
    if(case STREQUAL matches_mpirun OR case STREQUAL requeue_resume OR case STREQUAL worker_death)
      list(APPEND slurm_baseline_tests ${name})
    endif()
  endforeach()
endforeach()
add_test(NAME slurm.seeds_sbatch COMMAND bash ${slurm_dir}/seeds_sbatch_test.sh seeds ${slurm_args})
# Two slurmd on this host (its own cluster, started and stopped by the test): a two-node job.
add_test(NAME slurm.two_nodes COMMAND bash ${slurm_dir}/two_nodes_test.sh two_nodes ${slurm_args})
set_tests_properties(slurm.two_nodes PROPERTIES FIXTURES_REQUIRED slurm_baseline TIMEOUT 400
  RESOURCE_LOCK "slurm;gaitevo_mpi" SKIP_RETURN_CODE 77 LABELS slurm PROCESSORS 2)

set_tests_properties(${slurm_tests} PROPERTIES FIXTURES_REQUIRED slurm_cluster TIMEOUT 240)
set_tests_properties(${slurm_baseline_tests} PROPERTIES FIXTURES_REQUIRED "slurm_cluster;slurm_baseline")
set_tests_properties(slurm.cluster_start slurm.cluster_stop slurm.baseline ${slurm_tests}
  PROPERTIES RESOURCE_LOCK "slurm;gaitevo_mpi" SKIP_RETURN_CODE 77 LABELS slurm)
