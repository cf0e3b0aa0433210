#!/usr/bin/env bash
# A worker rank that stops answering (kill -STOP, at a random moment) costs the run at most
# the task deadline plus a task: its tasks go to the other ranks, the run finishes with the
# files of an undisturbed one, and the job ends (exit 76, a warning naming the rank and its
# host) instead of waiting for the stopped rank in MPI_Finalize. Also: every worker stopped
# (rank 0 goes on alone), a stopped rank that comes back after the deadline (its late
# results are discarded), and a run with a hung rank that is stopped (SIGUSR1: 75) or fails
# (1): the job ends with rank 0's code.
BIN=$1
source "$(dirname "$0")/lib.sh"
GENS=15
SLOW+=(--set run.task_timeout_s=3)  # the reference too: the setting is part of run.toml
seed_random_and_run_reference

# start_and_stop NAME NP "RANKS TO STOP" GENERATIONS [mpirun options]: starts the run, stops the
# ranks at a random moment between generations 1 and 3; sets PID (mpirun) and STOPPED (the
# ranks' pids).
start_and_stop() {
  local name=$1 np=$2 victims=$3 gens=$4; shift 4
  "${MPIRUN[@]}" "$@" -np "$np" "$BIN" evolve --out "$WORK/$name" "${SLOW[@]}" --generations "$gens" \
    2>"$WORK/$name.err" &
  PID=$!
  STOPPED=""
  BG_PIDS="$PID"
  wait_ranks "$PID" "$np"
  wait_rows "$WORK/$name" $((1 + RANDOM % 3)) "$PID"
  sleep "0.$((RANDOM % 10))"
  local r v
  for r in $victims; do
    v=$(rank_pid "$PID" "$r") || fail "rank $r not found"
    # Killed at exit if the test fails: no stopped rank is left on the machine.
    BG_PIDS="$BG_PIDS $v"
    kill -STOP "$v"
    STOPPED="$STOPPED $v"
  done
}

# The stopped ranks are gone once the job ended (a zombie waiting for its new parent to reap
# it counts as gone): stopped_ranks_gone NAME
stopped_ranks_gone() {
  local v
  for v in $STOPPED; do
    for _ in $(seq 100); do alive "$v" || break; sleep 0.1; done
    ! alive "$v" || fail "$1: stopped rank $v still exists after the job ended (state $(proc_state "$v"))"
  done
  BG_PIDS=""
}

# Bounded, a little over the 90-s checks below, and inside ctest's 300 s for the whole test
# (a hang prints the ranks' states): wait_limit
wait_limit() {
  local limit=$(( 285 - SECONDS ))
  [ "$limit" -le 100 ] || limit=100
  [ "$limit" -ge 5 ] || limit=5
  echo "$limit"
}

# run_with_stops NAME NP "RANKS TO STOP" [CONT_AFTER_S]: starts the run, stops the ranks at a
# random moment between generations 1 and 3, and checks the outcome.
run_with_stops() {
  local name=$1 np=$2 victims=$3 cont=${4:-}
  note "$name: -np $np, kill -STOP of rank(s) $victims${cont:+, kill -CONT after $cont s}"
  start_and_stop "$name" "$np" "$victims" $GENS
  local pid=$PID pids=$STOPPED
  local t0
  t0=$(date +%s)
  if [ -n "$cont" ]; then
    sleep "$cont"
    for v in $pids; do kill -CONT "$v" 2>/dev/null || true; done
  fi
  wait_job "$pid" "$(wait_limit)" "$name"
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
  stopped_ranks_gone "$name"
  echo "   $name: exit 76 after $s s, files identical to the undisturbed run" >&2
}

# The other ends of a run with a hung rank: every rank leaves with rank 0's code, not 76.
# hung_then NAME usr1|fail: rank 2 stopped, then a graceful stop (SIGUSR1 to mpirun, once the
# rank is declared hung: exit 75) or a failed checkpoint rename at generation 30 (exit 1, the
# last good checkpoint kept); a resume finishes the run with the undisturbed run's files. These
# runs are $LONG generations long, so that both come well after the rank is declared hung
# (within a generation or two of the stop: its task holds that generation up to the deadline).
LONG=40
hung_then() {
  local name=$1 how=$2 want opts=()
  note "$name: -np 3, kill -STOP of rank 2, then ${how}"
  if [ "$how" = fail ]; then
    want=1
    opts=(-x GAITEVO_FAILPOINT=checkpoint.rename.fail:30)
  else
    want=75
  fi
  [ -d "$WORK/ref$LONG" ] || "$BIN" evolve --out "$WORK/ref$LONG" "${SLOW[@]}" --generations $LONG \
    2>"$WORK/ref$LONG.err" || fail "reference run of $LONG generations"
  start_and_stop "$name" 3 2 $LONG "${opts[@]}"
  if [ "$how" = usr1 ]; then
    local t=0
    until grep -q "rank 2 (host [^)]*) has held a task" "$WORK/$name.err"; do
      kill -0 "$PID" 2>/dev/null || break
      sleep 0.05
      t=$((t + 1))
      [ $t -lt 1200 ] || fail "$name: no warning about rank 2 within 60 s"
    done
    kill -USR1 "$PID" 2>/dev/null || true
  fi
  wait_job "$PID" "$(wait_limit)" "$name"
  [ "$JOB_RC" -eq "$want" ] || { tail -n 30 "$WORK/$name.err"; fail "$name: exit $JOB_RC, expected $want (rank 0's code with a hung rank)"; }
  stopped_ranks_gone "$name"
  [ "$(rows "$WORK/$name")" -lt $LONG ] || fail "$name: the run was not cut short"
  "$BIN" evolve --out "$WORK/$name" --resume 2>"$WORK/$name.resume.err" || { cat "$WORK/$name.resume.err"; fail "$name: resume"; }
  no_invalid_checkpoint "$WORK/$name.resume.err" "$name"
  same_run "$WORK/ref$LONG" "$WORK/$name"
  echo "   $name: exit $want, resumed to the undisturbed run's files" >&2
}

run_with_stops one 3 "2"
run_with_stops all 3 "1 2"
run_with_stops back 3 "1" 6
hung_then usr1 usr1
hung_then fail fail
# A resume of the finished run is a no-op that succeeds.
expect_rc 0 "$BIN" evolve --out "$WORK/one" --resume --generations $GENS
echo "PASS: hung workers (one, all, one that comes back) cost the deadline, not the run; files identical; stopped or failed with a hung rank: 75 and 1"
