#!/usr/bin/env bash
# One evolution run as a Slurm job that survives time limits and preemption.
#
#   sbatch [sbatch options] jobs/evolve.sbatch CONFIG OUTDIR [gaitevo evolve flags...]
#
# Runs `srun --mpi=pmix -K gaitevo evolve --config CONFIG --out OUTDIR --resume ...` when the
# cluster's srun has the PMIx plugin and a preflight step shows that it makes one MPI world
# of $SLURM_NTASKS ranks; otherwise `mpirun -np $SLURM_NTASKS gaitevo evolve ...` (the log
# says which and why). Either way gaitevo gets --expect-ranks $SLURM_NTASKS, so a launch
# that starts separate one-rank copies is refused (exit 2) before it touches OUTDIR.
# Every start passes --resume: an OUTDIR with a checkpoint continues from it, an empty or
# new OUTDIR starts fresh, a finished run exits at once (add --generations N to extend it,
# or --max-simulated-s S for a run that ended on its budget, ga.max_simulated_s),
# and an OUTDIR holding a run with another configuration is refused by gaitevo.
# Before the time limit Slurm sends USR1 to this script (--signal below); the script
# forwards it to the launcher (srun or mpirun, which pass it to the ranks), the run writes
# its checkpoint and exits 75, and the script requeues
# the job (same job id, same log) to carry on. See docs/SLURM.md.
#
# Signals, for `scancel --batch --signal=SIG JOB`:
#   USR1  checkpoint, stop and requeue (what the time-limit warning does)
#   USR2  checkpoint and stop without requeueing (resubmit the same command to continue)
# A plain `scancel JOB` ends the job for good; the last per-generation checkpoint stays.
#
# Environment: GAITEVO (executable; default <repo>/build/bin/gaitevo), GAITEVO_ROOT (the
# repository; default: found from this script's submitted path), GAITEVO_LAUNCHER (auto,
# the default: srun if its preflight passes, else mpirun; srun: srun or fail; mpirun),
# GAITEVO_MPIRUN (default mpirun), GAITEVO_MPIRUN_ARGS and GAITEVO_SRUN_ARGS (extra
# arguments, split on spaces), GAITEVO_MAX_RESTARTS (requeue at most this many times;
# default 50).
#
# Exit: 0 run finished; the run's code when it failed (2 config error, 3 bad data,
# 1 other, or the launcher's code when a rank died); 75 stopped at a checkpoint and not requeued; 76 run finished with a worker rank
# hung (its files are complete; not requeued, so the job does not land on the bad node again).
#
# What to change for your cluster: partition, account, tasks, time and memory below (or
# pass them to sbatch, which overrides these lines).
#SBATCH --job-name=gaitevo
#SBATCH --ntasks=2
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --signal=B:USR1@300
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=gaitevo-%j.out
##SBATCH --partition=compute
##SBATCH --account=myproject
##SBATCH --mem-per-cpu=1G
set -uo pipefail

note() { echo "evolve.sbatch: [$(date '+%F %T')] $*"; }
die() { note "error: $1"; exit "${2:-1}"; }

[ $# -ge 2 ] || die "usage: sbatch [sbatch options] jobs/evolve.sbatch CONFIG OUTDIR [evolve flags...]" 2
submitted_args="$*"
config="$1" out="$2"
shift 2
flags=()
for a in "$@"; do
  [ "$a" = --resume ] || flags+=("$a")  # always passed below
done

# The repository: Slurm runs a copy of this script, so its own path says nothing; the
# job record's Command is the submitted path followed by the arguments.
find_root() {
  if [ -n "${GAITEVO_ROOT:-}" ]; then
    echo "$GAITEVO_ROOT"
    return
  fi
  local script="" command
  if [ -n "${SLURM_JOB_ID:-}" ]; then
    command="$(scontrol show job "$SLURM_JOB_ID" 2>/dev/null | sed -n 's/^ *Command=//p' | head -n 1)"
    script="${command%" $submitted_args"}"
    if [ ! -f "$script" ] && [ -f "${SLURM_SUBMIT_DIR:-}/jobs/evolve.sbatch" ]; then
      script="$SLURM_SUBMIT_DIR/jobs/evolve.sbatch"
    fi
  fi
  [ -f "$script" ] || script="${BASH_SOURCE[0]}"
  (cd "$(dirname "$script")/.." 2>/dev/null && pwd)
}
root="$(find_root)"
bin="${GAITEVO:-$root/build/bin/gaitevo}"
[ -x "$bin" ] || die "gaitevo executable not found at $bin (build the repository, or set GAITEVO)"
mpirun="${GAITEVO_MPIRUN:-mpirun}"
read -r -a mpirun_args <<<"${GAITEVO_MPIRUN_ARGS:-}"
ntasks="${SLURM_NTASKS:-1}"
restarts="${SLURM_RESTART_COUNT:-0}"
max_restarts="${GAITEVO_MAX_RESTARTS:-50}"
job="${SLURM_JOB_ID:-none}"
[ -n "${SLURM_ARRAY_JOB_ID:-}" ] && job="$job (array ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID})"
if [ "$(id -u)" = 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi

# Generations recorded so far: a start that adds none must not requeue itself forever.
generations_done() {
  local n=0
  [ -f "$out/stats.csv" ] && n=$(($(wc -l <"$out/stats.csv") - 1))
  echo $((n < 0 ? 0 : n))
}

done_before="$(generations_done)"
if [ "$restarts" -gt 0 ]; then
  note "job $job restart $restarts on $(hostname -s): resuming $out ($done_before generations done)"
else
  note "job $job start on $(hostname -s): $out ($done_before generations done)"
fi

# The signal may come at any moment: during the preflight, the launcher running or not yet.
pid=""
stop_signal=""  # the signal that asked for a stop: USR1 (requeue), USR2 or TERM (no requeue)
# shellcheck disable=SC2317  # called from the traps below
forward() {
  if [ -n "$stop_signal" ]; then
    # A second signal to the launcher would make the run exit without its checkpoint.
    if [ "$stop_signal" = USR1 ] && [ "$1" != USR1 ]; then
      stop_signal="$1"
      note "got SIG$1: the job will not be requeued"
    fi
    return 0
  fi
  stop_signal="$1"
  note "got SIG$1: asking the run to checkpoint and stop"
  [ -n "$pid" ] && kill -USR1 "$pid" 2>/dev/null
  return 0
}
trap 'forward USR1' USR1
trap 'forward USR2' USR2
trap 'forward TERM' TERM

# The launcher. srun --mpi=pmix: Slurm starts, signals and accounts every rank itself, and
# -K ends the step when a rank exits badly (a hung rank left behind by exit 76, a dead
# one). Without the plugin srun would start N one-rank copies; the preflight step (and
# --expect-ranks) catches that.
launcher="${GAITEVO_LAUNCHER:-auto}"
read -r -a srun_args <<<"${GAITEVO_SRUN_ARGS:-}"
srun_cmd=(srun --mpi=pmix -K -n "$ntasks" "${srun_args[@]}")
srun_usable() {
  local why="" out
  if [ -z "${SLURM_JOB_ID:-}" ]; then
    why="not in a Slurm job"
  elif ! command -v srun >/dev/null 2>&1; then
    why="no srun"
  elif ! srun --mpi=list 2>&1 | grep -qw pmix; then
    why="srun has no pmix plugin (srun --mpi=list)"
  elif ! out="$(timeout 120 "${srun_cmd[@]}" "$bin" preflight --ranks "$ntasks" 2>&1)"; then
    why="preflight failed: $(echo "$out" | grep -m 1 -E 'gaitevo|error' || echo "$out" | head -n 1)"
  else
    note "srun --mpi=pmix: $(echo "$out" | grep -m 1 'gaitevo preflight:')"
    return 0
  fi
  note "srun --mpi=pmix not used: $why"
  return 1
}
case "$launcher" in
  auto) if srun_usable; then launcher=srun; else launcher=mpirun; fi ;;
  srun) srun_usable || die "GAITEVO_LAUNCHER=srun, but srun --mpi=pmix cannot launch the run; not requeued" 1 ;;
  mpirun) ;;
  *) die "GAITEVO_LAUNCHER=$launcher: use auto, srun or mpirun" 2 ;;
esac
if [ "$launcher" = srun ]; then
  cmd=("${srun_cmd[@]}")
else
  cmd=("$mpirun" -np "$ntasks" "${mpirun_args[@]}")
fi
# Rank 0 (on this node, task 0 of the step) writes its own exit code here: srun's is the
# highest over all ranks (143 when -K terminates a hung rank after rank 0's exit 76).
status_file="$(mktemp "${TMPDIR:-/tmp}/gaitevo-status.XXXXXX")"
cmd+=("$bin" evolve --config "$config" --out "$out" --resume --expect-ranks "$ntasks"
  --status-file "$status_file" "${flags[@]}")
note "running: ${cmd[*]}"

"${cmd[@]}" &
pid=$!
[ -n "$stop_signal" ] && kill -USR1 "$pid" 2>/dev/null
# wait returns early whenever a trap runs; wait again until the launcher itself has ended.
while :; do
  wait "$pid"
  rc=$?
  kill -0 "$pid" 2>/dev/null || break
done
launcher_rc=$rc
rank0_rc="$(tr -dc '0-9' <"$status_file" 2>/dev/null)"
rm -f "$status_file"
if [ -n "$rank0_rc" ] && [ "$rank0_rc" != "$rc" ]; then
  note "$launcher exit $launcher_rc (the highest over the ranks); rank 0 exit $rank0_rc"
  rc=$rank0_rc
fi
done_after="$(generations_done)"

if [ "$rc" -eq 0 ]; then
  note "run finished ($done_after generations): $out"
  exit 0
fi
case "$rc" in
  2 | 3) die "the run failed (exit $rc: $([ "$rc" = 2 ] && echo configuration error || echo bad data)); not requeued" "$rc" ;;
  76) die "the run finished ($done_after generations: $out), but a worker rank stopped answering and was left behind (the log names its rank and host); not requeued" 76 ;;
esac
# 75 is the run's own checkpoint-and-stop (after our USR1, or a signal from elsewhere);
# after a USR1 any other ending is one too, since the last per-generation checkpoint stays
# valid whatever killed the ranks. USR2 and SIGTERM mean: stop, do not requeue.
if [ "$stop_signal" = TERM ]; then
  die "stopped by SIGTERM (scancel, preemption or the time limit; run exit $rc); not requeued (submit the same command again to continue from the last checkpoint)" "$rc"
fi
if [ "$rc" -ne 75 ] && [ "$stop_signal" != USR1 ]; then
  die "the run failed (exit $rc); not requeued" "$rc"
fi
note "the run stopped at a checkpoint (exit $rc, $done_after generations done)"
if [ "$stop_signal" = USR2 ]; then
  die "stopped on SIGUSR2; not requeued (submit the same command again to continue)" 75
fi
if [ -z "${SLURM_JOB_ID:-}" ]; then
  die "not in a Slurm job; run the same command again to continue" 75
fi
if [ "$done_after" -le "$done_before" ]; then
  die "no generation completed in this allocation; not requeued (is --time long enough for the --signal lead time plus a generation?)" 75
fi
if [ "$restarts" -ge "$max_restarts" ]; then
  die "already restarted $restarts times (GAITEVO_MAX_RESTARTS); not requeued" 75
fi
note "requeueing job $SLURM_JOB_ID (restart $((restarts + 1)))"
trap '' TERM  # the requeue ends this script
scontrol requeue "$SLURM_JOB_ID" || die "scontrol requeue failed; submit the same command again to continue" 75
exit 0
