#!/usr/bin/env bash
# Every committed champion still walks: gait class walk, >= 6 steps per foot, torso within
# 30 degrees, no fall in its 10-s trial, at least 0.94 m/s; and its recorded fitness
# reproduces exactly. Usage: champions_walk_test.sh GAITEVO RESULTS_DIR
set -euo pipefail
bin=$1
dir=$2
shopt -s nullglob
files=("$dir"/flat-seed*.genome)
if [ ${#files[@]} -eq 0 ]; then
  echo "no champions in $dir (results/flat-seed<N>.genome)"; exit 1
fi
fail=0
walking=0
for g in "${files[@]}"; do
  out=$("$bin" eval --genome "$g")
  verdict=$(/usr/bin/env python3 - "$g" "$out" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))
r = json.loads(sys.argv[2])
gait = r["gait"]
ok = (gait["class"] == "walk" and gait["steps_left"] >= 6 and gait["steps_right"] >= 6
      and gait["max_tilt_deg"] <= 30 and not r["fell"] and r["speed_mps"] >= 0.94)
same = g.get("fitness") == r["fitness"]
print(("walks" if ok else "does-not-walk") + " " + ("reproduces" if same else "fitness-differs"),
      f'{r["speed_mps"]:.3f} m/s {gait["class"]} steps {gait["steps_left"]}/{gait["steps_right"]} '
      f'tilt {gait["max_tilt_deg"]:.1f} fell {r["fell"]}')
PY
)
  echo "$(basename "$g"): $verdict"
  case "$verdict" in
    "walks reproduces"*) walking=$((walking + 1)) ;;
    *) fail=$((fail + 1)) ;;
  esac
done
echo "$walking passed, $fail failed"
[ "$fail" -eq 0 ]
