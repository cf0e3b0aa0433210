#!/usr/bin/env bash
# Randomised evaluation (randomize.*) keeps the determinism contract: the same stats.csv,
# champion and hall of fame in-process and with mpirun -np 2 and 3, after a resume, and the
# champion file alone reproduces its (validation) fitness. The robustness battery gives the
# same JSON on the workers as in-process.
BIN=$1
source "$(dirname "$0")/lib.sh"

RAND=(--population 10 --set trial.duration=2 --set randomize.trials=2 --set randomize.start_generation=2
      --set randomize.duration_min=2 --set randomize.duration_max=3 --set randomize.push_impulse=20
      --set randomize.friction_min=0.7 --set randomize.friction_max=1.3 --set randomize.slope_deg=4
      --set randomize.motor_noise=0.05 --set randomize.sensor_noise=0.02 --set randomize.torso_mass=0.1
      --set randomize.validation_trials=3 --set randomize.validate_top=2)

note "in-process reference"
"$BIN" evolve --out "$WORK/ref" "${RAND[@]}" --generations 4 2>"$WORK/ref.err" || { cat "$WORK/ref.err"; fail "reference run"; }
for np in 2 3; do
  evolve_np "$np" "$WORK/np$np" "${RAND[@]}" --generations 4
  same_run "$WORK/ref" "$WORK/np$np"
done
# Every genome ran 2 trials in generations 2..4, elites included, plus 2 x 3 validation trials.
python3 - "$WORK/ref/stats.csv" <<'PY' || fail "evaluation counts"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [int(r["evaluations"]) for r in rows] == [10 + 6, 20 + 6, 20 + 6, 20 + 6], [r["evaluations"] for r in rows]
PY
note "resume after generation 2"
"$BIN" evolve --out "$WORK/res" "${RAND[@]}" --generations 2 2>/dev/null || fail "first half"
"$BIN" evolve --out "$WORK/res" --resume --generations 4 2>/dev/null || fail "resume"
same_run "$WORK/ref" "$WORK/res"

champion_reproduces "$WORK/np2/champion.genome"

note "robustness battery: in-process and on 2 ranks"
cp "$WORK/np2/champion.genome" "$WORK/c.genome"
"$BIN" robustness --genome "$WORK/c.genome" --json --no-cache --set battery.push_impulse=10 >"$WORK/b1.json" 2>/dev/null || fail "robustness in-process"
mpi 2 "$BIN" robustness --genome "$WORK/c.genome" --json --no-cache --set battery.push_impulse=10 >"$WORK/b2.json" 2>/dev/null || fail "robustness -np 2"
cmp "$WORK/b1.json" "$WORK/b2.json" || fail "the battery differs on 2 ranks"
python3 - "$WORK/b1.json" <<'PY' || fail "battery JSON"
import json, sys
b = json.loads(open(sys.argv[1]).read())
assert b["conditions"] == len(b["entries"]) == 59, b["conditions"]
assert 0 <= b["passed"] <= b["conditions"] and abs(b["pass_rate"] - b["passed"] / b["conditions"]) < 1e-12
assert b["push_impulse"] == 10
PY
# The cache: a second run reads it; another configuration does not.
"$BIN" robustness --genome "$WORK/c.genome" --json --set battery.push_impulse=10 >/dev/null 2>&1 || fail "robustness (fills the cache)"
[ -f "$WORK/c.robustness.json" ] || fail "no cache beside the genome"
"$BIN" robustness --genome "$WORK/c.genome" --json --set battery.push_impulse=10 2>"$WORK/cache.err" >"$WORK/b3.json" || fail "robustness from the cache"
grep -q "from the cache" "$WORK/cache.err" || fail "the second run did not use the cache"
cmp <(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); d.pop("key"); print(json.dumps(d))' "$WORK/b1.json") \
    <(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); d.pop("key"); print(json.dumps(d))' "$WORK/b3.json") || fail "cached battery differs"
"$BIN" robustness --genome "$WORK/c.genome" --json --set battery.push_impulse=11 2>"$WORK/cache2.err" >/dev/null || fail "robustness with another push"
! grep -q "from the cache" "$WORK/cache2.err" || fail "a stale cache was used"
echo "PASS: randomised runs identical in-process, on 2 and 3 ranks and after a resume; battery identical on the workers"
