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

# The same run in-process (WORK/NAMEref, its stderr in NAMEref.err), on 3 ranks and stopped
# after generation HALF then resumed: same_everywhere NAME GENERATIONS HALF ARGS...
same_everywhere() {
  local name=$1 gens=$2 half=$3; shift 3
  "$BIN" evolve --out "$WORK/${name}ref" "$@" --generations "$gens" 2>"$WORK/${name}ref.err" ||
    { cat "$WORK/${name}ref.err"; fail "$name: reference run"; }
  evolve_np 3 "$WORK/${name}np3" "$@" --generations "$gens"
  same_run "$WORK/${name}ref" "$WORK/${name}np3"
  "$BIN" evolve --out "$WORK/${name}res" "$@" --generations "$half" 2>/dev/null || fail "$name: first half"
  "$BIN" evolve --out "$WORK/${name}res" --resume --generations "$gens" 2>/dev/null || fail "$name: resume"
  same_run "$WORK/${name}ref" "$WORK/${name}res"
}

note "adaptive curriculum and survival gate: in-process, -np 3, resume"
ADAPT=("${RAND[@]}" --set randomize.schedule=adaptive --set randomize.ramp_generations=3
       --set randomize.advance_survival=0.5 --set randomize.retreat_survival=0.1
       --set randomize.champion_survival=0.5 --set ga.selection=rank)
same_everywhere a 5 3 "${ADAPT[@]}"
grep -q "level [0-9]/3 (elite survived" "$WORK/aref.err" || fail "the progress line names no curriculum level"
python3 - "$WORK/aref/curriculum.csv" <<'PY' || fail "curriculum.csv"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [int(r["generation"]) for r in rows] == [2, 3, 4, 5], rows
assert int(rows[0]["randomize_level"]) == 1, rows
for a, b in zip(rows, rows[1:]):  # one step at a time, by the elite's survival
    la, lb, s = int(a["randomize_level"]), int(b["randomize_level"]), float(a["elite_survival"])
    assert 0 <= lb <= 3 and lb == (min(la + 1, 3) if s >= 0.5 else max(la - 1, 0) if s < 0.1 else la), (a, b)
PY
champion_reproduces "$WORK/anp3/champion.genome"

note "restarts (ga.restart_after): in-process, -np 3, resume right at the restart"
# No trial is fast enough to count as survived (advance_speed), so the level never reaches 3
# and the run restarts after generation 4 (its 3rd randomised one); generation 5 is plain.
RESTART=("${ADAPT[@]}" --set randomize.advance_speed=10 --set ga.restart_after=3 --set ga.restart_level=3)
same_everywhere r 7 4 "${RESTART[@]}"
grep -q "generation 5 starts again from random genes" "$WORK/rref.err" || { cat "$WORK/rref.err"; fail "no restart line"; }
python3 - "$WORK/rref/curriculum.csv" <<'PY' || fail "curriculum.csv with restarts"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [(int(r["generation"]), int(r["attempt_start"])) for r in rows] == [(2, 1), (3, 1), (4, 1), (6, 5), (7, 5)], rows
assert [int(r["randomize_level"]) for r in rows] == [1, 0, 0, 1, 0], rows
PY
champion_reproduces "$WORK/rnp3/champion.genome"
# Its keys travel in the genome file; a plain trial of it (as the battery runs) has no curriculum.
"$BIN" eval --genome "$WORK/rnp3/champion.genome" --set randomize.trials=0 >/dev/null 2>"$WORK/rplain.err" ||
  { cat "$WORK/rplain.err"; fail "a plain eval of a restarted run's champion"; }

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
# The cache holds the battery under the genome's own configuration: a second run reads it; a
# run under another configuration neither reads nor replaces it.
"$BIN" robustness --genome "$WORK/c.genome" --json >"$WORK/own.json" 2>/dev/null || fail "robustness (fills the cache)"
[ -f "$WORK/c.robustness.json" ] || fail "no cache beside the genome"
cp "$WORK/c.robustness.json" "$WORK/cache.before"
"$BIN" robustness --genome "$WORK/c.genome" --json 2>"$WORK/cache.err" >"$WORK/b3.json" || fail "robustness from the cache"
grep -q "from the cache" "$WORK/cache.err" || fail "the second run did not use the cache"
cmp "$WORK/own.json" "$WORK/b3.json" || fail "cached battery differs"
"$BIN" robustness --genome "$WORK/c.genome" --json --set battery.push_impulse=10 2>"$WORK/cache2.err" >"$WORK/b4.json" || fail "robustness with another push"
! grep -q "from the cache" "$WORK/cache2.err" || fail "a cache of another configuration was used"
grep -q "not cached" "$WORK/cache2.err" || fail "stderr does not say the other configuration's battery is not cached"
cmp "$WORK/b1.json" "$WORK/b4.json" || fail "the uncached battery differs from --no-cache's"
cmp "$WORK/cache.before" "$WORK/c.robustness.json" || fail "a battery under --set replaced the genome's own cache"

note "run.battery: the champion's battery at the end of the run, on the workers"
"$BIN" evolve --out "$WORK/bat1" "${RAND[@]}" --generations 2 --set trial.dt=0.01 --set run.battery=true 2>"$WORK/bat1.err" \
  || { cat "$WORK/bat1.err"; fail "run.battery in-process"; }
evolve_np 2 "$WORK/bat2" "${RAND[@]}" --generations 2 --set trial.dt=0.01 --set run.battery=true
for d in bat1 bat2; do [ -f "$WORK/$d/champion.robustness.json" ] || fail "$d: no champion.robustness.json"; done
cmp "$WORK/bat1/champion.robustness.json" "$WORK/bat2/champion.robustness.json" || fail "the run's battery differs on 2 ranks"
"$BIN" robustness --genome "$WORK/bat1/champion.genome" --json 2>"$WORK/bat1r.err" >/dev/null || fail "robustness of the run's champion"
grep -q "from the cache" "$WORK/bat1r.err" || fail "the run's battery is not the one gaitevo robustness gives its champion"
grep -q '"robustness":' "$WORK/bat1/report.html" || fail "the final report does not show the battery"

note "a stop (SIGUSR1 to mpirun) during the run's battery: exit 75, a report, the resume runs only the battery"
# (no fall ends a condition, so the battery lasts long enough to be stopped in)
SLOWBAT=(--population 6 --generations 1 --set trial.duration=1 --set trial.stop_on_fall=false --set trial.dt=0.01
         --set run.battery=true)
"${MPIRUN[@]}" -np 2 "$BIN" evolve --out "$WORK/sb" "${SLOWBAT[@]}" 2>"$WORK/sb.err" &
pid=$!; BG_PIDS="$pid"
t=0
until grep -q "robustness battery (run.battery)" "$WORK/sb.err"; do
  kill -0 "$pid" 2>/dev/null || { cat "$WORK/sb.err"; fail "the run ended before its battery"; }
  sleep 0.05; t=$((t + 1)); [ $t -lt 2400 ] || fail "timeout waiting for the battery"
done
kill -USR1 "$pid"
rc=0; wait "$pid" || rc=$?
[ $rc -eq 75 ] || { cat "$WORK/sb.err"; fail "exit $rc after a stop during the battery, expected 75"; }
grep -q "during the champion's battery" "$WORK/sb.err" || fail "no message naming the battery"
[ ! -f "$WORK/sb/champion.robustness.json" ] || fail "a battery cut short was cached"
[ -f "$WORK/sb/report.html" ] || fail "no report after a stop during the battery"
[ "$(rows "$WORK/sb")" = 1 ] || fail "the stopped run lacks its generation"
mpi 2 "$BIN" evolve --out "$WORK/sb" --resume 2>"$WORK/sb2.err" || { cat "$WORK/sb2.err"; fail "resume of the battery"; }
[ "$(rows "$WORK/sb")" = 1 ] || fail "the resume ran a generation again"
"$BIN" robustness --genome "$WORK/sb/champion.genome" --json 2>"$WORK/sb3.err" >/dev/null || fail "robustness of the resumed run"
grep -q "from the cache" "$WORK/sb3.err" || fail "the resumed run's battery is not its champion's"
echo "PASS: randomised runs (the ramp, the adaptive curriculum, restarts) identical in-process, on 2 and 3 ranks and after a resume; battery identical on the workers, cached under the genome's own configuration only; run.battery at the end, resumable after a stop in it"
