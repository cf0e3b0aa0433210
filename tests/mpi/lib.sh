# Helpers for the shell-driven evolve tests. Usage: source lib.sh; BIN=path/to/gaitevo.
# Every test works in its own temporary folder, removed at exit.
set -euo pipefail

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
# Quiet, deterministic-enough small runs (population 10, 2 s trials).
SMALL=(--population 10 --set trial.duration=2)
# Slower generations (no fall termination) for tests that interrupt a run mid-way.
SLOW=(--population 12 --set trial.duration=2 --set trial.stop_on_fall=false)

WORK="$(mktemp -d "${TMPDIR:-/tmp}/gaitevo-test.XXXXXX")"
cleanup() {
  local rc=$?
  # Only what is still ours (mpirun or gaitevo): a pid reaped earlier may have been reused.
  local p
  for p in ${BG_PIDS:-}; do
    grep -qa -e gaitevo -e mpirun "/proc/$p/cmdline" 2>/dev/null && kill -9 "$p" 2>/dev/null || true
  done
  if [ $rc -ne 0 ]; then
    echo "--- test failed (rc $rc); work folder kept: $WORK" >&2
  else
    rm -rf "$WORK"
  fi
}
trap cleanup EXIT
BG_PIDS=""

fail() { echo "FAIL: $*" >&2; exit 1; }
note() { echo "== $*" >&2; }

# mpirun with the options every test needs. In the background use "${MPIRUN[@]}" -np N ...
# directly, so that $! is mpirun's pid (a backgrounded function would be a subshell).
MPIRUN=(mpirun --oversubscribe)
mpi() { local np=$1; shift; "${MPIRUN[@]}" -np "$np" "$@"; }

# Runs a command, expects exit code $1: expect_rc CODE cmd...
expect_rc() {
  local want=$1; shift
  local rc=0
  "$@" || rc=$?
  [ "$rc" -eq "$want" ] || fail "expected exit $want, got $rc from: $*"
}

# Same stats.csv, champion.genome and hall of fame: same_run DIR_A DIR_B
same_run() {
  cmp "$1/stats.csv" "$2/stats.csv" || fail "stats.csv differs between $1 and $2"
  cmp "$1/champion.genome" "$2/champion.genome" || fail "champion.genome differs between $1 and $2"
  diff -r "$1/best" "$2/best" >/dev/null || fail "best/ differs between $1 and $2"
  cmp "$1/run.toml" "$2/run.toml" || fail "run.toml differs between $1 and $2"
  if [ -f "$1/curriculum.csv" ] || [ -f "$2/curriculum.csv" ]; then
    cmp "$1/curriculum.csv" "$2/curriculum.csv" || fail "curriculum.csv differs between $1 and $2"
  fi
}

# A run on NP ranks that must succeed, its stderr shown on failure: evolve_np NP DIR args...
evolve_np() {
  local np=$1 dir=$2; shift 2
  note "mpirun -np $np"
  mpi "$np" "$BIN" evolve --out "$dir" "$@" 2>"$dir.err" || { cat "$dir.err"; fail "mpirun -np $np"; }
}

# The champion file alone reproduces its recorded fitness: champion_reproduces GENOME
champion_reproduces() {
  "$BIN" eval --genome "$1" >"$WORK/eval.json" 2>/dev/null || fail "eval of the champion $1"
  python3 - "$1" "$WORK/eval.json" <<'PY' || fail "eval of $1 does not reproduce its fitness"
import json, sys
g = json.load(open(sys.argv[1]))
e = json.loads(open(sys.argv[2]).read().splitlines()[-1])
assert g["fitness"] == e["fitness"], (g["fitness"], e["fitness"])
PY
}

# A resume's stderr shows no invalid checkpoint on disk: no_invalid_checkpoint ERRFILE WHAT
no_invalid_checkpoint() {
  if grep -q "skipping invalid checkpoint" "$1"; then cat "$1"; fail "$2: a checkpoint on disk was invalid"; fi
}

# No temporary file of an atomic write is left in DIR: no_temp_files DIR WHAT
no_temp_files() { [ -z "$(find "$1" -name '.*.tmp.*')" ] || fail "$2 left a temporary file"; }

# A listing with checksums of every file in a folder (to check that nothing changed).
snapshot() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }

# Number of generation rows in DIR/stats.csv (0 when missing).
rows() { if [ -f "$1/stats.csv" ]; then echo $(( $(wc -l <"$1/stats.csv") - 1 )); else echo 0; fi; }

# Waits until DIR/stats.csv has at least N rows, or the process PID ended; fails after 120 s.
wait_rows() {
  local dir=$1 n=$2 pid=$3 t=0
  while [ "$(rows "$dir")" -lt "$n" ]; do
    kill -0 "$pid" 2>/dev/null || fail "process $pid ended before generation $n"
    sleep 0.05
    t=$((t + 1))
    [ $t -lt 2400 ] || fail "timeout waiting for generation $n in $dir"
  done
}

# The MPI rank of process PID (empty when it has none): rank_of PID
rank_of() { tr '\0' '\n' <"/proc/$1/environ" 2>/dev/null | sed -n 's/^OMPI_COMM_WORLD_RANK=//p'; }

# The state letter of process PID (R, S, T, Z, ...; empty when it is gone): proc_state PID
proc_state() { awk '{print $3}' "/proc/$1/stat" 2>/dev/null || true; }

# The pid of rank R among the children of mpirun MPIRUN_PID.
rank_pid() {
  local mp=$1 r=$2 c
  for c in $(pgrep -P "$mp"); do
    if [ "$(rank_of "$c")" = "$r" ]; then
      echo "$c"
      return 0
    fi
  done
  return 1
}

# Waits for the background job PID (mpirun) to end, at most LIMIT_S seconds, and stores its
# exit code in JOB_RC: wait_job PID LIMIT_S WHAT. A job still running at the limit is a hang:
# the state, kernel wait channel and rank of each of its processes are printed before it is
# killed, so that a rare hang says which process waited for what.
wait_job() {
  local pid=$1 limit=$2 what=$3
  (
    # (the sleep is killed with the watchdog: left behind, it would hold ctest's output pipe)
    local nap=""
    trap '[ -z "$nap" ] || kill "$nap" 2>/dev/null; exit 0' TERM
    sleep "$limit" &
    nap=$!
    wait "$nap"
    kill -0 "$pid" 2>/dev/null || exit 0
    echo "--- $what: mpirun $pid still running after $limit s; its processes:" >&2
    local p
    for p in "$pid" $(pgrep -P "$pid") $(pgrep -P "$pid" | xargs -r -n1 pgrep -P); do
      [ -r "/proc/$p/stat" ] || continue
      echo "  pid $p state $(proc_state "$p") wchan $(cat "/proc/$p/wchan" 2>/dev/null)" \
           "rank $(rank_of "$p")" \
           "threads $(ls "/proc/$p/task" 2>/dev/null | wc -l): $(tr '\0' ' ' <"/proc/$p/cmdline" | cut -c1-100)" >&2
    done
    kill -9 $(pgrep -P "$pid") "$pid" 2>/dev/null || true
  ) &
  local watchdog=$!
  JOB_RC=0
  wait "$pid" || JOB_RC=$?
  kill "$watchdog" 2>/dev/null || true
  wait "$watchdog" 2>/dev/null || true
}

# Whether process PID exists and is not a zombie: alive PID
alive() { local st; st=$(proc_state "$1"); [ -n "$st" ] && [ "$st" != Z ]; }

# Waits (up to 30 s) until mpirun MPIRUN_PID has N rank children.
wait_ranks() {
  local mp=$1 n=$2 t=0
  while [ "$(pgrep -P "$mp" | wc -l)" -lt "$n" ]; do
    sleep 0.05
    t=$((t + 1))
    [ $t -lt 600 ] || fail "mpirun $mp did not start $n ranks"
  done
}

# The resume tests' start: seed bash's RANDOM (from GAITEVO_TEST_SEED, else at random, and
# say which), then the uninterrupted reference run of $GENS generations in $WORK/ref.
seed_random_and_run_reference() {
  local seed=${GAITEVO_TEST_SEED:-$RANDOM}
  RANDOM=$seed
  note "random seed of this test: $seed (GAITEVO_TEST_SEED=$seed to repeat)"
  "$BIN" evolve --out "$WORK/ref" "${SLOW[@]}" --generations "$GENS" 2>"$WORK/ref.err" || fail "reference run"
}
