#!/usr/bin/env bash
# A worker rank that stops answering (kill -STOP, at a random moment) costs the run at most
# the task deadline plus a task: its tasks go to the other ranks, the run finishes with the
# files of an undisturbed one, and the job ends (exit 76, a warning naming the rank and its
# host) instead of waiting for the stopped rank in MPI_Finalize. Also: every worker stopped
# (rank 0 goes on alone), and a stopped rank that comes back after the deadline (its late
# results are discarded).
BIN=$1
source "$(dirname "$0")/lib.sh"
GENS=15
SLOW+=(--set run.task_timeout_s=3)  # the reference too: the setting is part of run.toml
seed_random_and_run_reference

# run_with_stops NAME NP "RANKS TO STOP" [CONT_AFTER_S]: starts the run, stops the ranks at a
# random moment between generations 1 and 3, and checks the outcome.
run_with_stops() {
  local name=$1 np=$2 victims=$3 cont=${4:-}
  note "$name: -np $np, kill -STOP of rank(s) $victims${cont:+, kill -CONT after $cont s}"
  "${MPIRUN[@]}" -np "$np" "$BIN" evolve --out "$WORK/$name" "${SLOW[@]}" --generations $GENS \
    2>"$WORK/$name.err" &
  local pid=$! pids=""
  BG_PIDS="$pid"
  wait_ranks "$pid" "$np"
  wait_rows "$WORK/$name" $((1 + RANDOM % 3)) "$pid"
  sleep "0.$((RANDOM % 10))"
  local r
  for r in $victims; do
    local v
    v=$(rank_pid "$pid" "$r") || fail "rank $r not found"
    # Killed at exit if the test fails: no stopped rank is left on the machine.
    BG_PIDS="$BG_PIDS $v"
    kill -STOP "$v"
    pids="$pids $v"
  done
  local t0
  t0=$(date +%s)
  if [ -n "$cont" ]; then
    sleep "$cont"
    for v in $pids; do kill -CONT "$v" 2>/dev/null || true; done
  fi
  # Bounded, a little over the 90-s check below, and inside ctest's 300 s for the whole test
  # (a hang prints the ranks' states).
  local limit=$(( 285 - SECONDS ))
  [ "$limit" -le 100 ] || limit=100
  [ "$limit" -ge 5 ] || limit=5
  wait_job "$pid" "$limit" "$name"
  local rc=$JOB_RC s=$(( $(date +%s) - t0 ))
  BG_PIDS="$pids"  # mpirun is reaped
  [ "$rc" -eq 76 ] || { tail -n 30 "$WORK/$name.err"; echo "rows: $(rows "$WORK/$name")" >&2; fail "$name: exit $rc, expected 76 (finished with a hung rank)"; }
  # The rest of the run (at most 14 generations of 12 two-second trials on the ranks left)
  # plus one deadline per stop; far below the 300 s a stalled run would take.
  [ "$s" -lt 90 ] || fail "$name: the run took $s s after the stop"
  # A rank that comes back after rank 0 ended must not fail on its own (reading a message out
  # of rank 0's memory, "Read -1, expected ..."): that second failure once hung mpirun (CI).
  if grep -q "Read -1, expected" "$WORK/$name.err"; then
    tail -n 30 "$WORK/$name.err"; fail "$name: a rank failed on its own after rank 0 ended"
  fi
  for r in $victims; do
    grep -q "rank $r (host [^)]*) has held a task" "$WORK/$name.err" || { cat "$WORK/$name.err"; fail "$name: no warning naming rank $r"; }
  done
  [ "$(rows "$WORK/$name")" -eq $GENS ] || fail "$name: $(rows "$WORK/$name") generations, not $GENS"
  same_run "$WORK/ref" "$WORK/$name"
  no_temp_files "$WORK/$name" "$name"
  # No rank is left behind (a zombie waiting for its new parent to reap it counts as gone).
  for v in $pids; do
    for _ in $(seq 100); do alive "$v" || break; sleep 0.1; done
    ! alive "$v" || fail "$name: stopped rank $v still exists after the job ended (state $(proc_state "$v"))"
  done
  BG_PIDS=""
  echo "   $name: exit 76 after $s s, files identical to the undisturbed run" >&2
}

run_with_stops one 3 "2"
run_with_stops all 3 "1 2"
run_with_stops back 3 "1" 6
# A resume of the finished run is a no-op that succeeds.
expect_rc 0 "$BIN" evolve --out "$WORK/one" --resume --generations $GENS
echo "PASS: hung workers (one, all, one that comes back) cost the deadline, not the run; files identical"
