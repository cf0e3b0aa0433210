#!/usr/bin/env bash
# jobs/seeds.sbatch on the local Slurm cluster (cluster.sh): an array of three seeds gives
# three finished runs, one folder per seed, each with its own results and log.
# Usage: seeds_sbatch_test.sh seeds GAITEVO_BIN SOURCE_DIR WORK_DIR STATE_FILE
# shellcheck source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

use_cluster
require_config
SEEDS=(3 4 5)
GENERATIONS=6  # shorter runs than the other tests: only completion matters here
d="$(case_dir)"
# One task per run, so that two runs share the two CPUs at once.
array="$(sbatch --parsable --array="${SEEDS[0]}-${SEEDS[-1]}" -n 1 -D "$d" \
  -o "$d/seeds-%A_%a.out" "$SRC/jobs/seeds.sbatch" "$CONFIG" "$d/runs" \
  --population "$POPULATION" --generations "$GENERATIONS" "${RUN_SETS[@]}")"
say "submitted array job $array (seeds ${SEEDS[*]})"
# shellcheck disable=SC2154
trap 'rc=$?; if [ $rc -ne 0 ]; then for f in "$d"/seeds-*.out; do echo "----- $f" >&2; cat "$f" >&2; done; fi' EXIT

deadline=$((SECONDS + 150))
while [ -n "$(squeue -h -r -j "$array" -o %i 2>/dev/null)" ]; do
  [ $SECONDS -lt $deadline ] || fail "array $array not done after 150 s: $(squeue -h -r -j "$array" -o '%i %T')"
  sleep 0.5
done

# Every task completed, once, and wrote its seed's folder.
states="$(scontrol show job -o "$array" | tr ' ' '\n' | sed -n 's/^JobState=//p' | sort | uniq -c | tr -s ' ')"
[ "$(scontrol show job -o "$array" | grep -c 'JobState=COMPLETED')" -eq ${#SEEDS[@]} ] ||
  fail "array tasks ended: $states"
[ "$(scontrol show job -o "$array" | grep -c 'Restarts=0')" -eq ${#SEEDS[@]} ] || fail "a task restarted"
for s in "${SEEDS[@]}"; do
  run="$d/runs/seed-$s"
  [ "$(rows "$run/stats.csv")" -eq "$GENERATIONS" ] || fail "$run/stats.csv has $(rows "$run/stats.csv") generations"
  [ -s "$run/champion.genome" ] || fail "$run/champion.genome missing"
  grep -q "run finished ($GENERATIONS generations): $run" "$d/seeds-${array}_$s.out" || fail "log of seed $s"
  grep -q -- "--seed $s " "$d/seeds-${array}_$s.out" || fail "task $s did not pass --seed $s"
done
[ "$(find "$d/runs" -mindepth 1 -maxdepth 1 | wc -l)" -eq ${#SEEDS[@]} ] || fail "extra folders in $d/runs"
# Different seeds, different runs.
[ "$(md5sum "$d"/runs/seed-*/stats.csv | cut -d' ' -f1 | sort -u | wc -l)" -eq ${#SEEDS[@]} ] ||
  fail "two seeds gave the same stats.csv"
say "one finished run per seed: ${SEEDS[*]}"
say "ok"
