#!/usr/bin/env bash
# Runs one libFuzzer target for SECONDS on a scratch copy of its corpus:
#   run_fuzz.sh TARGET CORPUS_DIR SECONDS [OUT_DIR]
# A finding is a sanitizer report, an uncaught exception (abort), more than 2 GB of memory or
# more than 1 s for one input; libFuzzer then writes the input to OUT_DIR (default: a scratch
# folder, kept) and this script exits non-zero saying where it is. New inputs that add
# coverage stay in OUT_DIR/corpus (bench/fuzz keeps them in bench-fuzz/NAME/corpus; copy
# the ones worth keeping into tests/fuzz/corpus/NAME by hand). An OUT_DIR/corpus left by an
# earlier run is fuzzed on from where it stopped.
set -euo pipefail
target=$1 corpus=$2 seconds=$3
out=${4:-$(mktemp -d "${TMPDIR:-/tmp}/gaitevo-fuzz.XXXXXX")}
name=$(basename "$target")
mkdir -p "$out/corpus"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
rc=0
"$target" -max_total_time="$seconds" -timeout=1 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$out/" "$out/corpus" "$corpus" 2>"$out/$name.log" || rc=$?
grep -E "^stat::|^#[0-9]+.*DONE" "$out/$name.log" | sed "s/^/$name: /" || true
# CPU seconds (user + system) of the fuzzer: on a shared machine this, not the wall time, is
# what the run cost. bash's `times` prints the children's totals on its second line.
times | awk -v n="$name" 'NR == 2 { split($1, u, /[ms]/); split($2, s, /[ms]/);
  printf "%s: cpu_s: %.0f\n", n, u[1] * 60 + u[2] + s[1] * 60 + s[2] }'
if [ $rc -ne 0 ]; then
  tail -n 60 "$out/$name.log" >&2
  echo "$name: FINDING (exit $rc): the input is in $out (crash-*, leak-*, timeout-*, oom-*);" \
       "fix it and add the input to $corpus as a regression case" >&2
  exit 1
fi
[ -n "${4:-}" ] || rm -rf "$out"
