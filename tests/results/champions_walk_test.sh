#!/usr/bin/env bash
# Regression guard for the committed champions (results/flat-seed<N>.genome, and
# results/hold-seed<N>.genome from jobs/flat.toml with fitness.hold_s = 10; docs/RESULTS.md):
# each one's recorded fitness reproduces bit for bit under the current model, and each one
# listed in results/WALKING still walks by issue 5's criteria (gait class walk, >= 6 steps per
# foot, torso within 30 degrees of upright, no fall in the 10-s trial, >= 0.94 m/s).
# Usage: champions_walk_test.sh GAITEVO RESULTS_DIR
set -euo pipefail
bin=$1
dir=$2
shopt -s nullglob
files=("$dir"/flat-seed*.genome "$dir"/hold-seed*.genome)
if [ ${#files[@]} -eq 0 ]; then
  echo "no champions in $dir (results/flat-seed<N>.genome)"
  exit 1
fi
passed=0
failed=0
for g in "${files[@]}"; do
  name=$(basename "$g")
  claimed=no
  if [ -f "$dir/WALKING" ] && grep -qx "$name" "$dir/WALKING"; then claimed=yes; fi
  out=$("$bin" eval --genome "$g")
  verdict=$(python3 - "$g" "$out" "$claimed" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))
r = json.loads(sys.argv[2])
claimed = sys.argv[3] == "yes"
gait = r["gait"]
walks = (gait["class"] == "walk" and gait["steps_left"] >= 6 and gait["steps_right"] >= 6
         and gait["max_tilt_deg"] <= 30 and not r["fell"] and r["speed_mps"] >= 0.94)
same = g.get("fitness") == r["fitness"]
ok = same and (walks or not claimed)
print(("ok" if ok else "FAIL"),
      f'fitness {"reproduces" if same else "DIFFERS: recorded %r, now %r" % (g.get("fitness"), r["fitness"])};',
      f'{r["speed_mps"]:.3f} m/s, {gait["class"]}, steps {gait["steps_left"]}/{gait["steps_right"]},',
      f'max tilt {gait["max_tilt_deg"]:.1f} deg, fell {r["fell"]};',
      ("claimed walking: " + ("walks" if walks else "DOES NOT WALK")) if claimed else "not claimed walking")
PY
)
  echo "$name: $verdict"
  case "$verdict" in
    ok*) passed=$((passed + 1)) ;;
    *) failed=$((failed + 1)) ;;
  esac
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
