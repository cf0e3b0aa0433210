#!/usr/bin/env bash
# Each refusal of `gaitevo evolve`, with its exit code, an explanation, and no file changed.
BIN=$1
source "$(dirname "$0")/lib.sh"

"$BIN" evolve --out "$WORK/run" "${SMALL[@]}" --generations 3 2>/dev/null || fail "setup run"
before=$(snapshot "$WORK/run")
unchanged() { [ "$before" = "$(snapshot "$WORK/run")" ] || fail "$1 changed files"; }

note "a folder holding a run, without --resume: exit 2"
expect_rc 2 "$BIN" evolve --out "$WORK/run" "${SMALL[@]}" --generations 3 2>"$WORK/e"
grep -q "already holds a run" "$WORK/e" || fail "no explanation: $(cat "$WORK/e")"
unchanged "a second evolve"
expect_rc 2 mpi 2 "$BIN" evolve --out "$WORK/run" "${SMALL[@]}" --generations 3 2>"$WORK/e"
grep -q "already holds a run" "$WORK/e" || fail "no explanation under mpirun"
unchanged "a second evolve under mpirun"

note "resume with a different configuration: exit 2, naming the key and both values"
expect_rc 2 "$BIN" evolve --out "$WORK/run" --resume "${SMALL[@]}" --generations 3 --seed 7 2>"$WORK/e"
grep -q "ga.seed: the run has 1, the request has 7" "$WORK/e" || fail "no explanation: $(cat "$WORK/e")"
expect_rc 2 "$BIN" evolve --out "$WORK/run" --resume --population 10 --set trial.duration=3 --generations 3 2>"$WORK/e"
grep -q "trial.duration" "$WORK/e" || fail "no explanation: $(cat "$WORK/e")"
unchanged "a resume with another configuration"

note "resume of a finished run: exit 0, nothing done"
expect_rc 0 "$BIN" evolve --out "$WORK/run" --resume 2>"$WORK/e"
grep -q "finished run" "$WORK/e" || fail "no message: $(cat "$WORK/e")"
expect_rc 0 mpi 2 "$BIN" evolve --out "$WORK/run" --resume "${SMALL[@]}" --generations 3 2>"$WORK/e"
expect_rc 0 "$BIN" evolve --out "$WORK/run" --resume --generations 2 2>"$WORK/e"
# the run's own settings given again, without --generations: still nothing to do (the
# config's default limit of 200 must not extend the run)
expect_rc 0 "$BIN" evolve --out "$WORK/run" --resume "${SMALL[@]}" 2>"$WORK/e"
grep -q "finished run" "$WORK/e" || fail "config flags without --generations extended the run: $(cat "$WORK/e")"
unchanged "a resume of a finished run"

note "a smaller generation limit on an unfinished run: exit 2"
mkdir -p "$WORK/part"
"$BIN" evolve --out "$WORK/part" "${SMALL[@]}" --set run.checkpoint_keep=10 --generations 6 2>/dev/null || fail "setup"
rm "$WORK"/part/checkpoints/gen-00000[456].ckpt
b2=$(snapshot "$WORK/part")
expect_rc 2 "$BIN" evolve --out "$WORK/part" --resume --generations 4 2>"$WORK/e"
grep -q "smaller generation limit" "$WORK/e" || fail "no explanation: $(cat "$WORK/e")"
[ "$b2" = "$(snapshot "$WORK/part")" ] || fail "a refused lower limit changed files"

note "an unwritable --out: exit 2 before any work"
touch "$WORK/afile"
expect_rc 2 "$BIN" evolve --out "$WORK/afile/sub" "${SMALL[@]}" --generations 3 2>"$WORK/e"
grep -q "cannot create output folder" "$WORK/e" || fail "no explanation: $(cat "$WORK/e")"
expect_rc 2 "$BIN" evolve --out /proc/gaitevo-test "${SMALL[@]}" --generations 3 2>"$WORK/e"
expect_rc 2 mpi 2 "$BIN" evolve --out "$WORK/afile/sub" "${SMALL[@]}" --generations 3 2>"$WORK/e"
grep -q "cannot create output folder" "$WORK/e" || fail "no explanation under mpirun: $(cat "$WORK/e")"

note "a folder another evolve is running in: exit 2, naming its pid"
"$BIN" evolve --out "$WORK/busy" "${SLOW[@]}" --generations 200 2>/dev/null &
pid=$!; BG_PIDS="$pid"
while [ ! -f "$WORK/busy/run.toml" ]; do kill -0 "$pid" || fail "ended early"; sleep 0.02; done
expect_rc 2 "$BIN" evolve --out "$WORK/busy" --resume 2>"$WORK/e"
grep -q "in use by another running gaitevo evolve (pid $pid)" "$WORK/e" || fail "no explanation: $(cat "$WORK/e")"
kill -TERM "$pid"; wait "$pid" || true

note "a bad configuration value: exit 2"
expect_rc 2 "$BIN" evolve --out "$WORK/bad" --set ga.crossover_rate=1.5 2>"$WORK/e"
[ ! -e "$WORK/bad" ] || fail "a bad configuration created the folder"
note "a world of another size than --expect-ranks: exit 2 on every rank, nothing written"
expect_rc 2 "$BIN" evolve --out "$WORK/ranks1" "${SMALL[@]}" --expect-ranks 2 2>"$WORK/e"
grep -q "the MPI world has 1 rank(s), expected 2: the launcher started separate one-rank copies" "$WORK/e" ||
  fail "no explanation: $(cat "$WORK/e")"
[ ! -e "$WORK/ranks1" ] || fail "a refused launch created the folder"
expect_rc 2 mpi 3 "$BIN" evolve --out "$WORK/ranks3" "${SMALL[@]}" --expect-ranks 2 2>"$WORK/e"
grep -q "the MPI world has 3 rank(s), expected 2" "$WORK/e" || fail "no explanation under mpirun: $(cat "$WORK/e")"
[ ! -e "$WORK/ranks3" ] || fail "a refused launch created the folder"
expect_rc 0 mpi 2 "$BIN" evolve --out "$WORK/ranks2" "${SMALL[@]}" --generations 1 --expect-ranks 2 \
  --status-file "$WORK/status" 2>/dev/null
[ "$(cat "$WORK/status")" = 0 ] || fail "--status-file holds '$(cat "$WORK/status")', not 0"
expect_rc 2 "$BIN" evolve --out "$WORK/bad2" --set ga.crossover_rate=1.5 --status-file "$WORK/status" 2>/dev/null
[ "$(cat "$WORK/status")" = 2 ] || fail "--status-file holds '$(cat "$WORK/status")' after a refusal, not 2"
note "gaitevo preflight: exit 0 for the right world size, 2 (with the sizes) otherwise"
mpi 2 "$BIN" preflight --ranks 2 >"$WORK/o" 2>&1 || fail "preflight -np 2 --ranks 2: $(cat "$WORK/o")"
grep -q "gaitevo preflight: 2 ranks in one MPI world on " "$WORK/o" || fail "preflight said: $(cat "$WORK/o")"
expect_rc 2 mpi 2 "$BIN" preflight --ranks 3 2>"$WORK/e" >/dev/null
grep -q "the MPI world has 2 rank(s), expected 3" "$WORK/e" || fail "no explanation: $(cat "$WORK/e")"
echo "PASS: refusals"
