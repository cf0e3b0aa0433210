#!/usr/bin/env bash
# The faults a user meets (docs/RELIABILITY.md): a full disk (a small tmpfs as the run
# folder), a read-only run folder (before the start and in the middle of a run), SIGUSR1
# while a checkpoint is being written, a second `evolve` on a running folder, and a stats.csv
# deleted or truncated by hand. Each: the documented exit code and message, the newest
# checkpoint valid, and `--resume` (the fault removed) byte-identical to an undisturbed run.
# The tmpfs mounts and the run as user nobody need root: exit 77 (skipped) without.
BIN=$1
source "$(dirname "$0")/../mpi/lib.sh"

GENS=6
"$BIN" evolve --out "$WORK/ref" "${SMALL[@]}" --generations $GENS 2>/dev/null || fail "reference run"
"$BIN" evolve --out "$WORK/slowref" "${SLOW[@]}" --generations 4 2>/dev/null || fail "slow reference run"

MOUNTS=""
# At exit: stop background runs, unmount, then lib.sh's cleanup with the script's exit code
# (it keeps the work folder of a failed run).
on_exit() {
  local rc=$?
  for p in ${BG_PIDS:-}; do kill -9 "$p" 2>/dev/null || true; done
  BG_PIDS=""
  for m in $MOUNTS; do umount "$m" 2>/dev/null || true; done
  (exit $rc)
  cleanup
}
trap on_exit EXIT
# The cases that need root (tmpfs mounts, a run as user nobody) are skipped without it;
# when all of them are, the test exits 77 (skipped) after the others.
ROOT_OK=1
[ "$(id -u)" = 0 ] && mkdir -p "$WORK/probe" && mount -t tmpfs -o size=64k tmpfs "$WORK/probe" 2>/dev/null && umount "$WORK/probe" || ROOT_OK=0
[ $ROOT_OK = 1 ] || note "SKIP: the tmpfs and user-nobody cases (need root and mount rights)"
# A tmpfs of SIZE at WORK/NAME: tmpfs_at NAME SIZE
tmpfs_at() {
  mkdir -p "$WORK/$1"
  mount -t tmpfs -o "size=$2" tmpfs "$WORK/$1" || fail "cannot mount a tmpfs at $WORK/$1"
  MOUNTS="$MOUNTS $WORK/$1"
}

if [ $ROOT_OK = 1 ]; then
note "full disk: a 400 KiB tmpfs fills in generation 2 or 3"
tmpfs_at full 400k
d="$WORK/full/run"
expect_rc 1 "$BIN" evolve --out "$d" "${SMALL[@]}" --generations $GENS 2>"$WORK/full.err"
grep -q "gaitevo: error: cannot .*No space left on device" "$WORK/full.err" || { cat "$WORK/full.err"; fail "no ENOSPC message"; }
[ "$(rows "$d")" -ge 1 ] && [ "$(rows "$d")" -lt $GENS ] || fail "the disk did not fill in the middle of the run ($(rows "$d") rows)"
no_temp_files "$d" "the full disk"
mount -o remount,size=8m "$WORK/full"
"$BIN" evolve --out "$d" --resume 2>"$WORK/full.resume.err" || { cat "$WORK/full.resume.err"; fail "resume after freeing space"; }
no_invalid_checkpoint "$WORK/full.resume.err" "full disk"
same_run "$WORK/ref" "$d"

note "read-only run folder before a resume: exit 2, nothing changed"
tmpfs_at ro 8m
d="$WORK/ro/run"
"$BIN" evolve --out "$d" "${SMALL[@]}" --generations 3 2>/dev/null || fail "first part"
before=$(snapshot "$d")
mount -o remount,ro "$WORK/ro"
expect_rc 2 "$BIN" evolve --out "$d" --resume --generations $GENS 2>"$WORK/ro.err"
grep -q "not writable" "$WORK/ro.err" || { cat "$WORK/ro.err"; fail "no 'not writable' message"; }
mount -o remount,rw "$WORK/ro"
[ "$before" = "$(snapshot "$d")" ] || fail "the refused resume changed files"
"$BIN" evolve --out "$d" --resume --generations $GENS 2>/dev/null || fail "resume"
same_run "$WORK/ref" "$d"

note "the run folder turns read-only in the middle of a run (chmod, the run as user nobody): exit 1, then an identical resume"
# (A remount read-only is refused by the kernel while the run holds its lock file open.)
d="$WORK/rolate"
mkdir -p "$d"
chmod 755 "$WORK"
chown 65534:65534 "$d"
AS_NOBODY=(setpriv --reuid=65534 --regid=65534 --clear-groups)
# A copy of the binary that nobody may run (the build tree may sit in a private folder).
mkdir -p "$WORK/bin" && cp "$BIN" "$WORK/bin/gaitevo" && chmod 755 "$WORK/bin" "$WORK/bin/gaitevo"
"${AS_NOBODY[@]}" "$WORK/bin/gaitevo" evolve --out "$d" "${SLOW[@]}" --generations 4 2>"$WORK/rolate.err" &
pid=$!
BG_PIDS="$pid"
wait_rows "$d" 1 "$pid"
chmod a-w "$d" "$d/checkpoints" "$d/best"
rc=0
wait "$pid" || rc=$?
BG_PIDS=""
chmod u+w "$d" "$d/checkpoints" "$d/best"
[ $rc -eq 1 ] || { cat "$WORK/rolate.err"; fail "exit $rc, expected 1"; }
grep -q "gaitevo: error: cannot .*Permission denied" "$WORK/rolate.err" || { cat "$WORK/rolate.err"; fail "no EACCES message"; }
"${AS_NOBODY[@]}" "$WORK/bin/gaitevo" evolve --out "$d" --resume 2>"$WORK/rolate.resume.err" || { cat "$WORK/rolate.resume.err"; fail "resume"; }
no_invalid_checkpoint "$WORK/rolate.resume.err" "read-only mid-run"
same_run "$WORK/slowref" "$d"
fi

note "SIGUSR1 while the checkpoint of generation 2 is being written: exit 75 after it"
d="$WORK/usr1"
GAITEVO_FAILPOINT=checkpoint.write.pause:2 "$BIN" evolve --out "$d" "${SMALL[@]}" --generations $GENS 2>"$WORK/usr1.err" &
pid=$!
BG_PIDS="$pid"
t=0
until grep -q "failpoint checkpoint.write fires" "$WORK/usr1.err"; do
  sleep 0.05; t=$((t + 1)); [ $t -lt 1200 ] || fail "the checkpoint write never paused"
done
kill -USR1 "$pid"
rc=0
wait "$pid" || rc=$?
BG_PIDS=""
[ $rc -eq 75 ] || { cat "$WORK/usr1.err"; fail "exit $rc, expected 75"; }
grep -q "stopped by SIGUSR1 after generation 2" "$WORK/usr1.err" || { cat "$WORK/usr1.err"; fail "not stopped after generation 2"; }
"$BIN" evolve --out "$d" --resume 2>"$WORK/usr1.resume.err" || fail "resume"
grep -q "resuming .* after generation 2" "$WORK/usr1.resume.err" || { cat "$WORK/usr1.resume.err"; fail "the interrupted write's checkpoint is not the newest"; }
same_run "$WORK/ref" "$d"

note "a second evolve on a running folder: exit 2, the first run undisturbed"
d="$WORK/second"
"$BIN" evolve --out "$d" "${SLOW[@]}" --generations 4 2>"$WORK/second.err" &
pid=$!
BG_PIDS="$pid"
wait_rows "$d" 1 "$pid"
expect_rc 2 "$BIN" evolve --out "$d" --resume 2>"$WORK/second2.err"
grep -q "in use by another running gaitevo evolve (pid $pid)" "$WORK/second2.err" || { cat "$WORK/second2.err"; fail "the lock holder is not named"; }
expect_rc 2 "$BIN" evolve --out "$d" "${SLOW[@]}" --generations 4 2>"$WORK/second3.err"
grep -q "already holds a run" "$WORK/second3.err" || { cat "$WORK/second3.err"; fail "no 'already holds a run' message"; }
wait "$pid" || { cat "$WORK/second.err"; fail "the first run failed"; }
BG_PIDS=""
same_run "$WORK/slowref" "$d"

note "stats.csv deleted, then truncated, by hand: rewritten from the checkpoint on resume"
d="$WORK/stats"
"$BIN" evolve --out "$d" "${SMALL[@]}" --generations 3 2>/dev/null || fail "first part"
rm "$d/stats.csv"
"$BIN" evolve --out "$d" --resume --generations 4 2>/dev/null || fail "resume without stats.csv"
truncate -s 100 "$d/stats.csv"
"$BIN" evolve --out "$d" --resume --generations 5 2>/dev/null || fail "resume with a truncated stats.csv"
printf 'garbage\n' >>"$d/stats.csv"
"$BIN" evolve --out "$d" --resume --generations $GENS 2>/dev/null || fail "resume with a damaged stats.csv"
same_run "$WORK/ref" "$d"
[ $ROOT_OK = 1 ] || { echo "PASS (partly): SIGUSR1, second evolve, damaged stats.csv; root cases skipped"; exit 77; }
echo "PASS: full disk, read-only folder (before and during), SIGUSR1 in a checkpoint write, second evolve, damaged stats.csv"
