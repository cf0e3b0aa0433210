#!/usr/bin/env bash
# Runs one libFuzzer target for SECONDS of CPU time on a scratch copy of its corpus:
#   run_fuzz.sh TARGET CORPUS_DIR SECONDS [OUT_DIR]
# A finding is a sanitizer report, an uncaught exception (abort), more than 2 GB of memory or
# more than 1 s for one input; libFuzzer then writes the input to OUT_DIR (default: a scratch
# folder, kept) and this script exits non-zero saying where it is. New inputs that add
# coverage stay in OUT_DIR/corpus (bench/fuzz keeps them in bench-fuzz/NAME/corpus; copy
# the ones worth keeping into tests/fuzz/corpus/NAME by hand). An OUT_DIR/corpus left by an
# earlier run is fuzzed on from where it stopped.
#
# libFuzzer's -max_total_time is wall time: on a shared machine the target runs again for the
# CPU seconds it has not had yet, until fewer than 30 remain. Its 1-s timeout is wall time too:
# an input that timed out is run again alone, and one that then takes under 1 s was a stall of
# the machine, not of the input (kept in OUT_DIR/stalls/, counted, and fuzzing goes on).
# Prints libFuzzer's final stats of each round, then NAME: executions / cpu_s / rounds / stalls.
set -euo pipefail
target=$1 corpus=$2 seconds=$3
out=${4:-$(mktemp -d "${TMPDIR:-/tmp}/gaitevo-fuzz.XXXXXX")}
name=$(basename "$target")
mkdir -p "$out/corpus"
rm -f "$out/$name".round*.log
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# Sets `used` to the CPU seconds (user + system) of every child so far. `times` must not run
# in a pipeline or a command substitution (a subshell has no children), hence the file.
children_cpu() {
  times >"$out/.times"
  used=$(awk 'NR == 2 { split($1, u, /[ms]/); split($2, s, /[ms]/); printf "%.0f", u[1] * 60 + u[2] + s[1] * 60 + s[2] }' "$out/.times")
}

# Whether every artifact of the last round is a timeout that does not repeat; moves them away.
only_stalls() {
  local f any=0
  for f in "$out"/crash-* "$out"/leak-* "$out"/oom-*; do [ -e "$f" ] && return 1; done
  for f in "$out"/timeout-*; do
    [ -e "$f" ] || continue
    any=1
    "$target" -timeout=1 -rss_limit_mb=2048 -malloc_limit_mb=2048 "$f" >/dev/null 2>&1 || return 1
    mkdir -p "$out/stalls"
    mv "$f" "$out/stalls/"
  done
  [ $any -eq 1 ]
}

executions=0 rounds=0 stalls=0 rc=0 used=0
remaining=$seconds
while [ "$remaining" -gt 30 ] || [ $rounds -eq 0 ]; do
  rounds=$((rounds + 1))
  log="$out/$name.log"
  [ $rounds -eq 1 ] || log="$out/$name.round$rounds.log"
  rc=0
  "$target" -max_total_time="$remaining" -timeout=1 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$out/" "$out/corpus" "$corpus" 2>"$log" || rc=$?
  children_cpu
  grep -E "^stat::|^#[0-9]+.*DONE" "$log" | sed "s/^/$name: /" || true
  n=$(awk '/^stat::number_of_executed_units:/ { print $2 }' "$log")
  executions=$((executions + ${n:-0}))
  if [ $rc -ne 0 ]; then
    if only_stalls; then
      stalls=$((stalls + 1))
      echo "$name: a timeout that does not repeat (a stall of the machine): kept in $out/stalls, fuzzing goes on"
      rc=0
    else
      break
    fi
  fi
  remaining=$((seconds - used))
done
echo "$name: executions: $executions"
echo "$name: cpu_s: $used"
echo "$name: rounds: $rounds"
echo "$name: stalls: $stalls"
if [ $rc -ne 0 ]; then
  tail -n 60 "$log" >&2
  echo "$name: FINDING (exit $rc): the input is in $out (crash-*, leak-*, timeout-*, oom-*);" \
       "fix it and add the input to $corpus as a regression case" >&2
  exit 1
fi
[ -n "${4:-}" ] || rm -rf "$out"
