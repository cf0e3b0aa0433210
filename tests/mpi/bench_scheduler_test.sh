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
echo "PASS: bench --scheduler"
