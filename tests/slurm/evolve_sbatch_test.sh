#!/usr/bin/env bash
# jobs/evolve.sbatch on the local Slurm cluster (cluster.sh). One case per ctest test:
#   baseline         the small run with plain mpirun, the reference for the others
#   matches_mpirun   the run submitted with sbatch completes with identical results
#   requeue_resume   signalled mid-run, it checkpoints, requeues, resumes, same results
#   bad_config       a run that fails ends FAILED with its message, never requeued
#   worker_death     kill -9 of a worker rank: FAILED at once, rank named, not requeued;
#                    the same command again finishes with identical results
#   hung_worker      kill -STOP of the worker rank: the run finishes on rank 0 alone, the
#                    job ends FAILED with exit 76 (not requeued), files identical
# GAITEVO_LAUNCHER (srun, mpirun or auto) picks the job script's launcher; ctest runs the
# job cases under srun --mpi=pmix and under mpirun.
# Usage: evolve_sbatch_test.sh CASE GAITEVO_BIN SOURCE_DIR WORK_DIR STATE_FILE
# shellcheck source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
SBATCH_SCRIPT="$SRC/jobs/evolve.sbatch"

# Submits the small run into $d/run (extra evolve flags after the log), sets JOB.
submit_run() {
  local log="$1"
  shift
  JOB="$(sbatch --parsable -n "$NTASKS" -o "$log" -D "$d" "$SBATCH_SCRIPT" \
    "$CONFIG" "$d/run" "${RUN_FLAGS[@]}" "$@")"
  say "submitted job $JOB"
}

case_baseline() {
  require_config
  local d
  d="$(case_dir)"
  say "mpirun -np $NTASKS: ${RUN_FLAGS[*]}"
  mpirun -np "$NTASKS" --oversubscribe "$BIN" evolve --config "$CONFIG" --out "$d/run" \
    "${RUN_FLAGS[@]}" 2>"$d/run.log" || { cat "$d/run.log" >&2; fail "baseline run failed"; }
  [ "$(rows "$d/run/stats.csv")" -eq "$GENERATIONS" ] || fail "baseline has $(rows "$d/run/stats.csv") generations"
  say "baseline done: $d/run"
}

case_matches_mpirun() {
  use_cluster
  require_config
  local d job log
  d="$(case_dir)"
  log="$d/job.log"
  show_log_on_failure "$log"
  submit_run "$log"
  job="$JOB"
  wait_end "$job" 120
  [ "$(job_field "$job" JobState)" = COMPLETED ] || fail "job $job ended $(job_field "$job" JobState)"
  [ "$(job_field "$job" ExitCode)" = 0:0 ] || fail "job $job exit code $(job_field "$job" ExitCode)"
  [ "$(job_field "$job" Restarts)" = 0 ] || fail "job $job restarted"
  grep -q "run finished ($GENERATIONS generations)" "$log" || fail "log does not say the run finished"
  check_launcher "$log"
  same_files "$d/run" "$BASELINE"
}

case_requeue_resume() {
  use_cluster
  require_config
  local d job log n_signal n_stopped restarts
  d="$(case_dir)"
  log="$d/job.log"
  show_log_on_failure "$log"
  submit_run "$log"
  job="$JOB"

  # 1 - Let it get a few generations in, then send what Slurm sends before the time limit.
  wait_rows "$d/run" 2 "$job"
  n_signal="$(rows "$d/run/stats.csv")"
  [ "$n_signal" -lt "$GENERATIONS" ] || fail "the run finished before the signal"
  scancel --batch --signal=USR1 "$job"
  say "USR1 sent after $n_signal generations"

  # 2 - The run checkpoints and exits 75; the job requeues itself and waits (BeginTime).
  wait_state "$job" 'PENDING' 60
  restarts="$(job_field "$job" Restarts)"
  [ "$restarts" -ge 1 ] || fail "job $job pending but Restarts=$restarts"
  grep -q "got SIGUSR1" "$log" || fail "the trap did not see USR1"
  n_stopped="$(sed -n 's/.*stopped at a checkpoint (exit 75, \([0-9]*\) generations done).*/\1/p' "$log" | head -n 1)"
  [ -n "$n_stopped" ] || fail "the run did not stop at a checkpoint with exit 75"
  [ "$n_stopped" -lt "$GENERATIONS" ] || fail "the run was finished when it stopped ($n_stopped generations)"
  [ "$(rows "$d/run/stats.csv")" -lt "$GENERATIONS" ] || fail "stats.csv complete before the restart"
  say "stopped after $n_stopped of $GENERATIONS generations; requeued (Restarts=$restarts)"

  # 3 - Shorten the requeue delay (users wait it out) once Slurm holds the job for it, and
  # let it finish. Not to zero: slurmd refuses a start within a second or so of the requeue
  # ("Job credential revoked") and the job ends FAILED; measured here 2 in 6 with now.
  local deadline=$((SECONDS + 30))
  until [ "$(job_field "$job" JobState)" = PENDING ] && [ "$(job_field "$job" Reason)" = BeginTime ]; do
    [ $SECONDS -lt $deadline ] || fail "job $job not held for its begin time: $(job_field "$job" JobState) $(job_field "$job" Reason)"
    sleep 0.3
  done
  scontrol update JobId="$job" StartTime=now+3
  wait_end "$job" 120
  [ "$(job_field "$job" JobState)" = COMPLETED ] || fail "job $job ended $(job_field "$job" JobState)"
  restarts="$(job_field "$job" Restarts)"
  [ "$restarts" -ge 1 ] || fail "Restarts=$restarts after the requeue"

  # 4 - The log has the first start and each restart, in order, and the finish.
  [ "$(grep -c "job $job start on" "$log")" -eq 1 ] || fail "log should show one first start"
  local r
  for r in $(seq "$restarts"); do
    grep -q "job $job restart $r on .*: resuming" "$log" || fail "log does not show restart $r"
    grep -q "requeueing job $job (restart $r)" "$log" || fail "log does not show requeue $r"
  done
  [ "$(grep -c "job $job restart [0-9]* on" "$log")" -eq "$restarts" ] || fail "restarts in log != Restarts=$restarts"
  grep -q "run finished ($GENERATIONS generations)" "$log" || fail "log does not say the run finished"
  say "log shows the start, $restarts restart(s) and the finish"
  check_launcher "$log"
  same_files "$d/run" "$BASELINE"
}

case_worker_death() {
  use_cluster
  require_config
  local d log victim rc n_killed
  d="$(case_dir)"
  log="$d/job.log"
  show_log_on_failure "$log"
  submit_run "$log"
  wait_rows "$d/run" 2 "$JOB"
  victim="$(rank_pid_of_run "$d/run" 1)"
  n_killed="$(rows "$d/run/stats.csv")"
  [ "$n_killed" -lt "$GENERATIONS" ] || fail "the run finished before the kill"
  kill -9 "$victim"
  say "kill -9 of rank 1 (pid $victim) after $n_killed generations"
  wait_end "$JOB" 60
  [ "$(job_field "$JOB" JobState)" = FAILED ] || fail "job $JOB ended $(job_field "$JOB" JobState), wanted FAILED"
  rc="$(job_field "$JOB" ExitCode)"
  [ "$rc" != 0:0 ] || fail "exit code 0:0 after a rank died"
  grep -Eq "(rank|task) 1[: ].*(signal 9|Killed)" "$log" || fail "the log does not name the dead rank 1"
  grep -q "not requeued" "$log" || fail "the log does not say the job is not requeued"
  sleep 4
  [ "$(job_field "$JOB" Restarts)" = 0 ] || fail "job $JOB was requeued after a rank died"
  [ "$(rows "$d/run/stats.csv")" -lt "$GENERATIONS" ] || fail "stats.csv complete after the kill"
  say "FAILED ($rc), rank 1 named, not requeued; submitting the same command again"
  local log2="$d/job2.log"
  show_log_on_failure "$log2"
  submit_run "$log2"
  wait_end "$JOB" 120
  [ "$(job_field "$JOB" JobState)" = COMPLETED ] || fail "job $JOB ended $(job_field "$JOB" JobState)"
  grep -q "start on .*: $d/run ([1-9][0-9]* generations done)" "$log2" || fail "the second job did not resume"
  grep -q "run finished ($GENERATIONS generations)" "$log2" || fail "the second job does not say the run finished"
  check_launcher "$log2"
  same_files "$d/run" "$BASELINE"
}

case_hung_worker() {
  use_cluster
  require_config
  local d log victim t0 s
  d="$(case_dir)"
  log="$d/job.log"
  show_log_on_failure "$log"
  # The task deadline is part of run.toml, so the reference is run here with the same one.
  local deadline_set=(--set run.task_timeout_s=2)
  "$BIN" evolve --config "$CONFIG" --out "$d/ref" "${RUN_FLAGS[@]}" "${deadline_set[@]}" 2>"$d/ref.log" ||
    { cat "$d/ref.log" >&2; fail "reference run failed"; }
  submit_run "$log" "${deadline_set[@]}"
  wait_rows "$d/run" 2 "$JOB"
  victim="$(rank_pid_of_run "$d/run" 1)"
  kill -STOP "$victim"
  t0=$SECONDS
  say "kill -STOP of rank 1 (pid $victim) after $(rows "$d/run/stats.csv") generations"
  wait_end "$JOB" 120
  s=$((SECONDS - t0))
  [ "$(job_field "$JOB" JobState)" = FAILED ] || fail "job $JOB ended $(job_field "$JOB" JobState), wanted FAILED (76)"
  [ "$(job_field "$JOB" ExitCode)" = 76:0 ] || fail "exit code $(job_field "$JOB" ExitCode), wanted 76:0"
  grep -q "rank 1 (host [^)]*) has held a task" "$log" || fail "no warning naming rank 1 and its host"
  grep -q "a worker rank stopped answering and was left behind" "$log" || fail "the job script did not explain 76"
  sleep 4
  [ "$(job_field "$JOB" Restarts)" = 0 ] || fail "job $JOB was requeued after exit 76"
  for _ in $(seq 50); do kill -0 "$victim" 2>/dev/null || break; sleep 0.2; done
  ! kill -0 "$victim" 2>/dev/null || { kill -9 "$victim"; fail "the stopped rank outlived the job"; }
  check_launcher "$log"
  same_files "$d/run" "$d/ref"
  say "the run finished $s s after the stop on rank 0 alone; exit 76, not requeued, the stopped rank gone"
}

case_bad_config() {
  use_cluster
  [ -x "$BIN" ] || fail "$BIN is not built"
  local d job log msg
  d="$(case_dir)"
  log="$d/job.log"
  show_log_on_failure "$log"
  printf '[ga]\ncrossover_rate = 1.5\n' >"$d/bad.toml"
  # The message the run gives for it outside Slurm.
  set +e
  "$BIN" evolve --config "$d/bad.toml" --out "$d/direct" "${RUN_FLAGS[@]}" 2>"$d/direct.err"
  local rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "gaitevo evolve exit $rc on a bad config (wanted 2)"
  msg="$(grep -m 1 'configuration error' "$d/direct.err")" || fail "no configuration error message"
  say "the run says: $msg"

  job="$(sbatch --parsable -n "$NTASKS" -o "$log" -D "$d" "$SBATCH_SCRIPT" \
    "$d/bad.toml" "$d/run" "${RUN_FLAGS[@]}")"
  JOB="$job"
  say "submitted job $job"
  wait_end "$job" 60
  [ "$(job_field "$job" JobState)" = FAILED ] || fail "job $job ended $(job_field "$job" JobState), wanted FAILED"
  [ "$(job_field "$job" ExitCode)" = 2:0 ] || fail "exit code $(job_field "$job" ExitCode), wanted 2:0"
  grep -qF "$msg" "$log" || fail "the log lacks the run's message"
  grep -q "not requeued" "$log" || fail "the log does not say the job is not requeued"
  # Give a requeue loop the time to show itself: a few scheduler passes.
  sleep 6
  [ "$(job_field "$job" JobState)" = FAILED ] || fail "job $job is $(job_field "$job" JobState) after failing"
  [ "$(job_field "$job" Restarts)" = 0 ] || fail "job $job restarted $(job_field "$job" Restarts) times"
  [ "$(grep -c "evolve.sbatch: .* job $job \(start\|restart\)" "$log")" -eq 1 ] || fail "the job started more than once"
  check_launcher "$log"
  say "FAILED with exit 2 and the run's message, not requeued"
}

case "$CASE" in
  baseline | matches_mpirun | requeue_resume | bad_config | worker_death | hung_worker) "case_$CASE" ;;
  *) fail "unknown case $CASE" ;;
esac
say "ok"
