#!/usr/bin/env bash
# Graceful stop: SIGUSR1 to mpirun (forwarded to every rank), SIGTERM/SIGINT/SIGUSR1 to an
# in-process run. Exit 75, the workers do not die of the signal, the resumed run gives the
# files of an uninterrupted one. A second signal exits at once and resume still works.
BIN=$1
source "$(dirname "$0")/lib.sh"
GENS=7
seed_random_and_run_reference

# 1 - mpirun -np 3, SIGUSR1 to mpirun after a random generation.
k=$((1 + RANDOM % 4))
note "mpirun -np 3: SIGUSR1 after generation $k"
"${MPIRUN[@]}" -np 3 "$BIN" evolve --out "$WORK/a" "${SLOW[@]}" --generations $GENS 2>"$WORK/a.err" &
pid=$!; BG_PIDS="$pid"
wait_rows "$WORK/a" "$k" "$pid"
t0=$(date +%s%N)
kill -USR1 "$pid"
rc=0; wait "$pid" || rc=$?
ms=$(( ($(date +%s%N) - t0) / 1000000 ))
[ $rc -eq 75 ] || { cat "$WORK/a.err"; fail "mpirun exit $rc after SIGUSR1, expected 75"; }
[ $ms -lt 10000 ] || fail "graceful stop took $ms ms"
grep -q "stopped by SIGUSR1" "$WORK/a.err" || fail "no stop message"
if grep -q "exited on signal" "$WORK/a.err"; then cat "$WORK/a.err"; fail "a rank died of the signal"; fi
n=$(rows "$WORK/a")
[ "$n" -ge "$k" ] && [ "$n" -lt $GENS ] || fail "stopped with $n generations"
ls "$WORK/a/checkpoints/gen-$(printf %06d "$n").ckpt" >/dev/null || fail "no checkpoint of generation $n"
note "stopped after generation $n in $ms ms; resuming with -np 2 (run's own configuration)"
mpi 2 "$BIN" evolve --out "$WORK/a" --resume 2>"$WORK/a2.err" || { cat "$WORK/a2.err"; fail "resume"; }
same_run "$WORK/ref" "$WORK/a"

# 2 - in-process, SIGTERM, then SIGINT, then SIGUSR1; resumed in-process / with mpirun.
for sig in TERM INT USR1; do
  k=$((1 + RANDOM % 4))
  note "in-process: SIG$sig after generation $k"
  rm -rf "$WORK/b"
  "$BIN" evolve --out "$WORK/b" "${SLOW[@]}" --generations $GENS 2>"$WORK/b.err" &
  pid=$!; BG_PIDS="$pid"
  wait_rows "$WORK/b" "$k" "$pid"
  kill -"$sig" "$pid"
  rc=0; wait "$pid" || rc=$?
  [ $rc -eq 75 ] || { cat "$WORK/b.err"; fail "exit $rc after SIG$sig, expected 75"; }
  grep -q "stopped by SIG$sig" "$WORK/b.err" || fail "no stop message for SIG$sig"
  "$BIN" evolve --out "$WORK/b" --resume "${SLOW[@]}" --generations $GENS 2>"$WORK/b2.err" ||
    { cat "$WORK/b2.err"; fail "resume after SIG$sig"; }
  same_run "$WORK/ref" "$WORK/b"
done

# 3 - a second signal exits at once (128 + signal); the last checkpoint still resumes.
note "in-process: two signals"
rm -rf "$WORK/c"
"$BIN" evolve --out "$WORK/c" "${SLOW[@]}" --generations $GENS 2>"$WORK/c.err" &
pid=$!; BG_PIDS="$pid"
wait_rows "$WORK/c" 2 "$pid"
kill -TERM "$pid"; kill -TERM "$pid"
rc=0; wait "$pid" || rc=$?
[ $rc -eq 75 ] || [ $rc -eq $((128 + 15)) ] || fail "exit $rc after two SIGTERMs"
"$BIN" evolve --out "$WORK/c" --resume 2>"$WORK/c2.err" || { cat "$WORK/c2.err"; fail "resume after two signals"; }
same_run "$WORK/ref" "$WORK/c"
echo "PASS: graceful stops resume to identical files"
