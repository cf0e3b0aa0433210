#!/usr/bin/env bash
# kill -9 of every rank (and of mpirun) at a random generation, twice in one run; each
# resume continues from the newest checkpoint and the finished files equal those of an
# uninterrupted run. Also a kill before the first checkpoint: --resume starts afresh.
BIN=$1
source "$(dirname "$0")/lib.sh"
GENS=8
seed_random_and_run_reference

kill_all() {  # mpirun and each of its ranks, at once
  local mp=$1
  local kids
  kids=$(pgrep -P "$mp" || true)
  kill -9 "$mp" $kids 2>/dev/null || true
  wait "$mp" 2>/dev/null || true
  for c in $kids; do while kill -0 "$c" 2>/dev/null; do sleep 0.05; done; done
}

first=1
for round in 1 2; do
  k=$((first + RANDOM % 3))
  [ $k -lt $GENS ] || k=$((GENS - 1))
  [ $first -lt $GENS ] || break
  note "round $round: mpirun -np 3, kill -9 of every rank after generation $k"
  "${MPIRUN[@]}" -np 3 "$BIN" evolve --out "$WORK/a" --resume "${SLOW[@]}" --generations $GENS 2>>"$WORK/a.err" &
  pid=$!; BG_PIDS="$pid"
  wait_ranks "$pid" 3
  wait_rows "$WORK/a" "$k" "$pid"
  kill_all "$pid"
  first=$(( $(rows "$WORK/a") + 1 ))
  note "killed with $(rows "$WORK/a") rows in stats.csv"
done
note "final resume with -np 2"
mpi 2 "$BIN" evolve --out "$WORK/a" --resume "${SLOW[@]}" --generations $GENS 2>"$WORK/a2.err" ||
  { cat "$WORK/a2.err"; fail "resume"; }
same_run "$WORK/ref" "$WORK/a"

note "kill -9 before the first checkpoint, then --resume"
"${MPIRUN[@]}" -np 2 "$BIN" evolve --out "$WORK/b" "${SLOW[@]}" --generations $GENS 2>"$WORK/b.err" &
pid=$!; BG_PIDS="$pid"
wait_ranks "$pid" 2
while [ ! -f "$WORK/b/run.toml" ]; do kill -0 "$pid" || fail "ended early"; sleep 0.01; done
kill_all "$pid"
[ -z "$(ls "$WORK/b/checkpoints" 2>/dev/null)" ] || note "(a checkpoint got written before the kill; still fine)"
"$BIN" evolve --out "$WORK/b" --resume 2>"$WORK/b2.err" || { cat "$WORK/b2.err"; fail "resume without checkpoint"; }
same_run "$WORK/ref" "$WORK/b"
echo "PASS: kill -9 at random generations resumes to identical files"
