#!/usr/bin/env bash
# Every step of every durable write of `evolve` (temporary-file write, its fsync, the rename,
# the folder fsync) for every file it writes (checkpoint, stats.csv, champion, hall of fame,
# timing.csv, run.toml, report), killed (SIGKILL right after the step) or failed (EIO; for
# the write also a short write ending in ENOSPC). Each time: the documented exit code, a
# message naming the file, every checkpoint on disk valid, and `--resume` without the fault
# byte-identical to an undisturbed run. A second argument "report" runs the report's cases
# alone (the main tree's share: the sanitizer tree builds no report template); exit 77 (skip)
# when there is no template then.
BIN=$1
ONLY=${2:-}
source "$(dirname "$0")/../mpi/lib.sh"

# The visit that fires, per file: one in generation 2 or 3 for the files of every generation
# (run.toml is written once per session, the report once at the end here).
visit() {
  case $1 in
    run|report) echo 1 ;;
    stats|timing) echo 3 ;;  # header, generation 1, generation 2
    *) echo 2 ;;
  esac
}

HAVE_REPORT=0
[ -f "$(dirname "$BIN")/../share/gaitevo/report_template.html" ] && HAVE_REPORT=1
if [ "$ONLY" = report ]; then
  [ $HAVE_REPORT = 1 ] || { echo "SKIP: no report template beside $BIN" >&2; exit 77; }
  FILES=(report)
else
  FILES=(checkpoint stats champion best timing run)
  [ $HAVE_REPORT = 0 ] || FILES+=(report)
fi

GENS=4
"$BIN" evolve --out "$WORK/ref" "${SMALL[@]}" --generations $GENS 2>/dev/null || fail "reference run"
cases=0
for file in "${FILES[@]}"; do
  for step in write fsync rename dirsync; do
    actions=(kill fail)
    [ "$step" = write ] && actions+=(short)
    for action in "${actions[@]}"; do
      fp="$file.$step.$action:$(visit "$file")"
      d="$WORK/$file-$step-$action"
      rc=0
      # shellcheck disable=SC2030
      GAITEVO_FAILPOINT="$fp" "$BIN" evolve --out "$d" "${SMALL[@]}" --generations $GENS 2>"$d.err" || rc=$?
      grep -q "failpoint $file.$step fires" "$d.err" || { cat "$d.err"; fail "$fp never fired"; }
      if [ "$action" = kill ]; then
        [ $rc -eq 137 ] || { cat "$d.err"; fail "$fp: exit $rc, expected 137 (SIGKILL)"; }
      elif [ "$file" = report ]; then
        # A report that cannot be written is a warning; the run goes on.
        [ $rc -eq 0 ] || { cat "$d.err"; fail "$fp: exit $rc, expected 0"; }
        grep -q "warning: report refresh failed: cannot" "$d.err" || { cat "$d.err"; fail "$fp: no warning"; }
      else
        [ $rc -eq 1 ] || { cat "$d.err"; fail "$fp: exit $rc, expected 1"; }
        grep -q "gaitevo: error: cannot .*'$d/" "$d.err" || { cat "$d.err"; fail "$fp: the message names no file"; }
      fi
      [ "$action" = kill ] || no_temp_files "$d" "$fp"
      # With the run's own options: a run killed before its run.toml exists starts afresh.
      "$BIN" evolve --out "$d" --resume "${SMALL[@]}" --generations $GENS 2>"$d.resume.err" || { cat "$d.resume.err"; fail "$fp: resume"; }
      no_invalid_checkpoint "$d.resume.err" "$fp"
      same_run "$WORK/ref" "$d"
      # The report too is back (rewritten by the resume when the run had finished without it).
      if [ "$file" = report ] && [ ! -s "$d/report.html" ]; then fail "$fp: no report.html after the resume"; fi
      cases=$((cases + 1))
    done
  done
done

if [ "$ONLY" = report ]; then
  echo "PASS: $cases failpoint cases of the report: exit codes, warnings, identical resumes"
  exit 0
fi

note "two faults in one run: checkpoint rename fails in generation 2, the resume is killed after a stats fsync"
d="$WORK/double"
expect_rc 1 env GAITEVO_FAILPOINT=checkpoint.rename.fail:2 "$BIN" evolve --out "$d" "${SMALL[@]}" --generations $GENS 2>/dev/null
expect_rc 137 env GAITEVO_FAILPOINT=stats.fsync.kill:3 "$BIN" evolve --out "$d" --resume 2>/dev/null
"$BIN" evolve --out "$d" --resume 2>/dev/null || fail "second resume"
same_run "$WORK/ref" "$d"

note "under mpirun -np 2: the checkpoint rename killed in generation 3, resumed on 3 ranks"
d="$WORK/np"
expect_rc 137 env GAITEVO_FAILPOINT=checkpoint.rename.kill:3 "${MPIRUN[@]}" -x GAITEVO_FAILPOINT -np 2 "$BIN" evolve --out "$d" "${SMALL[@]}" --generations $GENS 2>/dev/null
mpi 3 "$BIN" evolve --out "$d" --resume 2>"$d.err" || { cat "$d.err"; fail "resume on 3 ranks"; }
grep -q "resuming .* after generation 3" "$d.err" || { cat "$d.err"; fail "the killed rename's checkpoint was not the newest"; }
same_run "$WORK/ref" "$d"
echo "PASS: $cases failpoint cases + 2 combined: exit codes, messages, valid checkpoints, identical resumes"
