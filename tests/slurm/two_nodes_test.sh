#!/usr/bin/env bash
# jobs/evolve.sbatch across a two-node allocation: a cluster of its own with two slurmd on
# this host (node names n1 and n2, one CPU each; cluster.sh with GAITEVO_SLURM_NODES=2).
# `sbatch -N 2 -n 2` puts rank 0 on one node and the worker on the other; under srun
# --mpi=pmix and under mpirun the run finishes with the files of the plain mpirun baseline.
# Usage: two_nodes_test.sh two_nodes GAITEVO_BIN SOURCE_DIR WORK_DIR STATE_FILE
# (STATE_FILE is unused: this test starts and stops its own cluster.)
# shellcheck source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

if [ "${GAITEVO_TWO_NODES_INNER:-0}" != 1 ]; then
  require_config
  [ -f "$BASELINE/stats.csv" ] || fail "no baseline run ($BASELINE): slurm.baseline must run first"
  export GAITEVO_TWO_NODES_INNER=1 GAITEVO_SLURM_NODES=2 GAITEVO_SLURM_CPUS=1
  rc=0
  bash "$(dirname "${BASH_SOURCE[0]}")/cluster.sh" run bash "${BASH_SOURCE[0]}" "$@" || rc=$?
  exit $rc
fi

# Inside the two-node cluster (cluster.sh run has set SLURM_CONF).
[ "$(sinfo -h -N -o %N | sort -u | wc -l)" -eq 2 ] || fail "the cluster does not have two nodes: $(sinfo -h -N)"
for LAUNCHER in srun mpirun; do
  export GAITEVO_LAUNCHER="$LAUNCHER"
  d="$(case_dir)"
  log="$d/job.log"
  show_log_on_failure "$log"
  JOB="$(sbatch --parsable -N 2 -n 2 -o "$log" -D "$d" "$SRC/jobs/evolve.sbatch" \
    "$CONFIG" "$d/run" "${RUN_FLAGS[@]}")"
  say "submitted job $JOB on two nodes"
  wait_end "$JOB" 150
  [ "$(job_field "$JOB" JobState)" = COMPLETED ] || fail "job $JOB ended $(job_field "$JOB" JobState)"
  [ "$(job_field "$JOB" NodeList)" = "n[1-2]" ] || fail "job $JOB ran on $(job_field "$JOB" NodeList), not n[1-2]"
  check_launcher "$log"
  if [ "$LAUNCHER" = srun ]; then
    grep -q "preflight: 2 ranks in one MPI world" "$log" || fail "no preflight line in the log"
  fi
  same_files "$d/run" "$BASELINE"
  say "two nodes, $LAUNCHER: identical to the baseline"
done
say "ok"
