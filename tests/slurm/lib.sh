# shellcheck shell=bash disable=SC2034  # variables for the sourcing test
# Shared by the Slurm tests (sourced): arguments, the small run, and job helpers.
#   <test>.sh CASE GAITEVO_BIN SOURCE_DIR WORK_DIR STATE_FILE
# STATE_FILE is written by cluster.sh start (the ctest fixture slurm.cluster_start).
set -euo pipefail

[ $# -eq 5 ] || { echo "usage: $0 CASE GAITEVO_BIN SOURCE_DIR WORK_DIR STATE_FILE" >&2; exit 1; }
CASE="$1" BIN="$2" SRC="$3" WORK="$4" STATE="$5"
export GAITEVO="$BIN"
# The job script's launcher (auto, srun or mpirun; ctest runs the cases under each).
LAUNCHER="${GAITEVO_LAUNCHER:-auto}"
export GAITEVO_LAUNCHER="$LAUNCHER"
if [ "$(id -u)" = 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi

# The small run every test uses: the paper's configuration with a small population and
# trials that never stop early, so that a generation takes a predictable fraction of a
# second and a signal can land mid-run.
CONFIG="$SRC/jobs/paper.toml"
POPULATION=12
GENERATIONS=16
RUN_SETS=(--set trial.duration=5 --set trial.stop_on_fall=false)
RUN_FLAGS=(--population "$POPULATION" --generations "$GENERATIONS" "${RUN_SETS[@]}")
NTASKS=2

say() { echo "[$CASE $LAUNCHER $(date +%T)] $*" >&2; }
fail() {
  echo "FAIL [$CASE $LAUNCHER]: $*" >&2
  exit 1
}

# Loads the cluster started by the fixture; skips (77) when there is none.
use_cluster() {
  if [ ! -f "$STATE" ]; then
    echo "no local Slurm cluster ($STATE missing: slurm.cluster_start skipped or failed)" >&2
    exit 77
  fi
  # shellcheck disable=SC1090
  . "$STATE"
}

require_config() {
  [ -f "$CONFIG" ] || fail "$CONFIG is missing"
  [ -x "$BIN" ] || fail "$BIN is not built"
}

# A fresh folder for this case (and launcher) under WORK.
case_dir() {
  local d="$WORK/$CASE"
  [ "$CASE" = baseline ] || d+="-$LAUNCHER"
  rm -rf "$d"
  mkdir -p "$d"
  echo "$d"
}

# One field of a job record (Restarts, JobState, ExitCode...); empty if unknown.
job_field() {
  scontrol show job -o "$1" 2>/dev/null | head -n 1 | tr ' ' '\n' | sed -n "s/^$2=//p"
}

# Data rows in a stats.csv (0 when it does not exist yet).
rows() {
  local n=0
  [ -f "$1" ] && n=$(($(wc -l <"$1") - 1))
  echo $((n < 0 ? 0 : n))
}

# Waits until the job's state matches the regex; fails after the timeout (seconds).
wait_state() {
  local job="$1" want="$2" timeout="$3" deadline=$((SECONDS + $3)) state=""
  while :; do
    state="$(job_field "$job" JobState)"
    [[ "$state" =~ ^($want)$ ]] && return 0
    [ $SECONDS -lt $deadline ] || fail "job $job still $state after ${timeout}s (wanted $want)"
    sleep 0.3
  done
}

# Waits until the job has ended, whichever way (fails after the timeout, seconds).
wait_end() { wait_state "$1" 'COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY' "$2"; }

# On failure (exit neither 0 nor 77): the job's log and what slurmctld and slurmd said
# about the job ($JOB, set by the test after submitting).
JOB=""
on_failure_show() {
  local rc=$? log="$1"
  [ $rc -eq 0 ] || [ $rc -eq 77 ] || {
    echo "----- $log" >&2
    cat "$log" >&2 2>/dev/null || true
    if [ -n "$JOB" ] && [ -n "${GAITEVO_SLURM_DIR:-}" ]; then
      echo "----- scontrol show job $JOB" >&2
      scontrol show job "$JOB" >&2 2>/dev/null || true
      local f
      for f in "$GAITEVO_SLURM_DIR"/log/slurm*.log; do
        echo "----- $(basename "$f") on job $JOB" >&2
        grep -E "(JobId=|job |job_id=|StepId=)$JOB([^0-9]|$)" "$f" >&2 || true
      done
    fi
  }
  return $rc
}
show_log_on_failure() {
  # shellcheck disable=SC2064
  trap "on_failure_show '$1'" EXIT
}

# The job used the launcher the case asked for (auto: either); the log says which.
check_launcher() {
  local log="$1"
  case "$LAUNCHER" in
    srun) grep -q "running: srun --mpi=pmix -K " "$log" || fail "the job did not launch with srun --mpi=pmix" ;;
    mpirun) grep -q "running: mpirun " "$log" || fail "the job did not launch with mpirun" ;;
  esac
  grep -q -- "--expect-ranks $NTASKS" "$log" || fail "the job did not pass --expect-ranks $NTASKS"
}

# The pid of MPI rank R of the run writing to OUTDIR, under srun or mpirun (the launchers
# put the rank in the environment: PMIX_RANK, OMPI_COMM_WORLD_RANK); fails after 30 s.
rank_pid_of_run() {
  local out="$1" r="$2" p deadline=$((SECONDS + 30))
  while [ $SECONDS -lt $deadline ]; do
    for p in $(pgrep -x gaitevo); do
      tr '\0' ' ' <"/proc/$p/cmdline" 2>/dev/null | grep -q -- "--out $out " || continue
      if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qxE "(OMPI_COMM_WORLD_RANK|PMIX_RANK)=$r"; then
        echo "$p"
        return 0
      fi
    done
    sleep 0.2
  done
  fail "rank $r of the run in $out not found"
}

# Waits until OUTDIR's stats.csv has N rows (fails after 90 s).
wait_rows() {
  local out="$1" n="$2" job="$3" deadline=$((SECONDS + 90))
  until [ "$(rows "$out/stats.csv")" -ge "$n" ]; do
    [ $SECONDS -lt $deadline ] || fail "no $n generations after 90 s (state $(job_field "$job" JobState))"
    sleep 0.1
  done
}

same_files() {
  local a="$1" b="$2" f
  for f in stats.csv champion.genome; do
    [ -f "$a/$f" ] || fail "$a/$f missing"
    [ -f "$b/$f" ] || fail "$b/$f missing"
    cmp "$a/$f" "$b/$f" >&2 || fail "$a/$f differs from $b/$f"
  done
  say "stats.csv and champion.genome identical to $b"
}

# The uninterrupted reference run, with plain mpirun (fixture slurm.baseline).
BASELINE="$WORK/baseline/run"
