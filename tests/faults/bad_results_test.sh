#!/usr/bin/env bash
# A worker's result carrying a NaN fitness (failpoint result.send.nan) ends the run with exit
# 1 and a message naming the rank; the newest checkpoint stays valid and the resume is
# byte-identical to an undisturbed run. A diverged trial stays data (tests/mpi/refusals).
BIN=$1
source "$(dirname "$0")/../mpi/lib.sh"

GENS=4
"$BIN" evolve --out "$WORK/ref" "${SMALL[@]}" --generations $GENS 2>/dev/null || fail "reference run"

for np in 2 3; do
  note "mpirun -np $np: the 5th result of each worker has a NaN fitness"
  d="$WORK/nan$np"
  expect_rc 1 env GAITEVO_FAILPOINT=result.send.nan:5 "${MPIRUN[@]}" -x GAITEVO_FAILPOINT -np $np "$BIN" evolve --out "$d" "${SMALL[@]}" --generations $GENS 2>"$d.err"
  grep -Eq "rank [1-9] sent a malformed result message \(fitness is nan\); the run stops, its last checkpoint is intact" "$d.err" || { cat "$d.err"; fail "no message naming the rank"; }
  [ "$(rows "$d")" -lt $GENS ] || fail "the run went on after the NaN"
  mpi $np "$BIN" evolve --out "$d" --resume 2>"$d.resume.err" || { cat "$d.resume.err"; fail "resume"; }
  no_invalid_checkpoint "$d.resume.err" "-np $np"
  same_run "$WORK/ref" "$d"
done
echo "PASS: a NaN result ends the run naming the rank; the resume is identical"
