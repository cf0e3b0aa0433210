#!/usr/bin/env bash
# A corrupt or truncated newest checkpoint is reported and the one before it is used; the
# finished files still equal an uninterrupted run. With only invalid checkpoints, --resume
# refuses with exit 3 and changes nothing.
BIN=$1
source "$(dirname "$0")/lib.sh"

"$BIN" evolve --out "$WORK/ref" "${SMALL[@]}" --generations 6 2>/dev/null || fail "reference run"

corrupt() {  # flips one byte in the middle of a file
  local f=$1 size
  size=$(stat -c %s "$f")
  printf '\xff' | dd of="$f" bs=1 seek=$((size / 2)) conv=notrunc status=none
}

note "finished 4-generation run, newest checkpoint corrupted, extended to 6 with -np 2"
mpi 2 "$BIN" evolve --out "$WORK/a" "${SMALL[@]}" --generations 4 2>/dev/null || fail "first part"
corrupt "$WORK/a/checkpoints/gen-000004.ckpt"
mpi 2 "$BIN" evolve --out "$WORK/a" --resume --generations 6 2>"$WORK/a.err" || { cat "$WORK/a.err"; fail "resume"; }
grep -q "skipping invalid checkpoint.*gen-000004.ckpt.*checksum" "$WORK/a.err" || { cat "$WORK/a.err"; fail "corrupt checkpoint not reported"; }
grep -q "resuming .* after generation 3" "$WORK/a.err" || { cat "$WORK/a.err"; fail "did not fall back to generation 3"; }
same_run "$WORK/ref" "$WORK/a"

note "truncated newest checkpoint"
"$BIN" evolve --out "$WORK/b" "${SMALL[@]}" --generations 5 2>/dev/null || fail "first part"
f="$WORK/b/checkpoints/gen-000005.ckpt"
truncate -s $(( $(stat -c %s "$f") - 100 )) "$f"
"$BIN" evolve --out "$WORK/b" --resume --generations 6 2>"$WORK/b.err" || { cat "$WORK/b.err"; fail "resume"; }
grep -q "gen-000005.ckpt.*truncated" "$WORK/b.err" || { cat "$WORK/b.err"; fail "truncation not reported"; }
same_run "$WORK/ref" "$WORK/b"

note "only invalid checkpoints: exit 3, nothing changed"
"$BIN" evolve --out "$WORK/c" "${SMALL[@]}" --generations 3 2>/dev/null || fail "first part"
for f in "$WORK"/c/checkpoints/*.ckpt; do corrupt "$f"; done
echo "not a checkpoint" >"$WORK/c/checkpoints/gen-000001.ckpt"
before=$(snapshot "$WORK/c")
expect_rc 3 "$BIN" evolve --out "$WORK/c" --resume --generations 6 2>"$WORK/c.err"
grep -q "no valid checkpoint" "$WORK/c.err" || { cat "$WORK/c.err"; fail "no explanation"; }
[ "$before" = "$(snapshot "$WORK/c")" ] || fail "the refused resume changed files"
expect_rc 3 mpi 2 "$BIN" evolve --out "$WORK/c" --resume --generations 6 2>"$WORK/c2.err"
[ "$before" = "$(snapshot "$WORK/c")" ] || fail "the refused resume (mpirun) changed files"
echo "PASS: corrupt newest checkpoint falls back; all-invalid refuses"
