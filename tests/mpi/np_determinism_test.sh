#!/usr/bin/env bash
# The same small run in-process and with mpirun -np 1, 2, 3, 4 gives byte-identical
# stats.csv, champion.genome and best/ (sums, ties and champion go by genome index).
BIN=$1
source "$(dirname "$0")/lib.sh"

note "in-process reference"
"$BIN" evolve --out "$WORK/ref" "${SMALL[@]}" --generations 4 2>"$WORK/ref.err" || { cat "$WORK/ref.err"; fail "reference run"; }
[ "$(rows "$WORK/ref")" -eq 4 ] || fail "reference has $(rows "$WORK/ref") rows"
for np in 1 2 3 4; do
  evolve_np "$np" "$WORK/np$np" "${SMALL[@]}" --generations 4
  same_run "$WORK/ref" "$WORK/np$np"
  # timing.csv records every rank's share.
  last=$(tail -1 "$WORK/np$np/timing.csv")
  [ "$(echo "$last" | cut -d, -f6)" -eq "$np" ] || fail "timing.csv ranks column for -np $np: $last"
done
# With two or more ranks, the workers did evaluate.
tail -1 "$WORK/np2/timing.csv" | cut -d, -f7 | grep -Eq '^[0-9]+;[1-9]' || fail "rank 1 evaluated nothing with -np 2"
# The champion file alone reproduces its fitness (it carries the run's configuration).
champion_reproduces "$WORK/np2/champion.genome"
echo "PASS: identical results for in-process and -np 1..4"
