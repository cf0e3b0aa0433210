#!/usr/bin/env bash
# A worker killed mid-run ends the job promptly with a message naming the rank (no hang);
# --resume then finishes the run with the files of an uninterrupted one.
BIN=$1
source "$(dirname "$0")/lib.sh"
GENS=6
"$BIN" evolve --out "$WORK/ref" "${SLOW[@]}" --generations $GENS 2>/dev/null || fail "reference run"

"${MPIRUN[@]}" -np 3 "$BIN" evolve --out "$WORK/a" "${SLOW[@]}" --generations $GENS 2>"$WORK/a.err" &
pid=$!; BG_PIDS="$pid"
wait_ranks "$pid" 3
wait_rows "$WORK/a" 2 "$pid"
victim=$(rank_pid "$pid" 2) || fail "rank 2 not found"
t0=$(date +%s%N)
kill -9 "$victim"
rc=0; wait "$pid" || rc=$?
ms=$(( ($(date +%s%N) - t0) / 1000000 ))
[ $rc -ne 0 ] || fail "mpirun exited 0 after a worker died"
[ $ms -lt 15000 ] || fail "the job took $ms ms to end"
grep -Eq "rank 2 .*(exited on signal 9|Killed)" "$WORK/a.err" || { cat "$WORK/a.err"; fail "no message naming rank 2"; }
note "job ended $ms ms after the kill (exit $rc); resuming"
sleep 0.5
mpi 2 "$BIN" evolve --out "$WORK/a" --resume 2>"$WORK/a2.err" || { cat "$WORK/a2.err"; fail "resume"; }
same_run "$WORK/ref" "$WORK/a"
echo "PASS: a dying worker ends the job, resume completes it"
