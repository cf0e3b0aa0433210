#!/usr/bin/env bash
# `bench --scheduler` prints one line of JSON with ranks, evaluations and evals_per_s.
BIN=$1
source "$(dirname "$0")/lib.sh"
out=$(mpi 2 "$BIN" bench --scheduler --generations 2 --set ga.population=8 --set trial.duration=1 2>"$WORK/e") ||
  { cat "$WORK/e"; fail "bench"; }
echo "$out"
[ "$(echo "$out" | wc -l)" -eq 1 ] || fail "more than one line"
echo "$out" | grep -q '"ranks":2' || fail "ranks"
echo "$out" | grep -q '"evaluations":15' || fail "evaluations (8 + 7 non-elites: one elite of 8)"
echo "$out" | grep -Eq '"evals_per_s":[0-9.e+]+' || fail "evals_per_s"
echo "$out" | grep -Eq '"cpu_s_per_rank":\[[0-9.e+-]+,[0-9.e+-]+\]' || fail "cpu_s_per_rank"
echo "$out" | grep -Eq '"worker_wait_s":\[[0-9.e+-]+\]' || fail "worker_wait_s"
out1=$("$BIN" bench --scheduler --generations 1 --set ga.population=4 --set trial.duration=1 2>/dev/null) || fail "in-process bench"
echo "$out1" | grep -q '"ranks":1' || fail "in-process ranks"
# Synthetic tasks (ranks sleep): 16 ranks on these cores; utilisation and task rate are
# measured, and the run is the same GA whatever the rank count (best_fitness is bit-equal).
note "synthetic tasks, -np 16 and -np 3, and the master's ceiling with --no-local"
s16=$(mpi 16 "$BIN" bench --scheduler --generations 3 --synthetic-ms 2 --set randomize.trials=2 2>"$WORK/e16") ||
  { cat "$WORK/e16"; fail "synthetic bench on 16 ranks"; }
s3=$(mpi 3 "$BIN" bench --scheduler --generations 3 --synthetic-ms 2 --set randomize.trials=2 2>"$WORK/e3") ||
  { cat "$WORK/e3"; fail "synthetic bench on 3 ranks"; }
s0=$(mpi 4 "$BIN" bench --scheduler --generations 2 --synthetic-ms 0 --no-local 2>"$WORK/e0") ||
  { cat "$WORK/e0"; fail "synthetic ceiling"; }
python3 - "$s16" "$s3" "$s0" <<'PY' || fail "synthetic bench JSON"
import json, sys
a, b, c = (json.loads(x) for x in sys.argv[1:4])
assert a["ranks"] == 16 and a["synthetic_ms"] == 2 and a["synthetic_spread"] == 1, a
for j in (a, b):
    assert 0 < j["utilisation"] <= 1.0 + 1e-9, j["utilisation"]
    assert j["tasks_per_s"] > 0 and j["dispatch_overhead_us"] > 0 and j["master_cpu_s"] > 0, j
assert a["best_fitness"] == b["best_fitness"], (a["best_fitness"], b["best_fitness"])
assert a["evaluations"] == b["evaluations"] == 100 * 2 * 3 + 3 * 8 * 3, a["evaluations"]
assert c["local_trials"] is False and c["per_rank"][0] == 0 and c["tasks_per_s"] > 0, c
PY
echo "PASS: bench --scheduler (real and synthetic tasks)"
