#!/usr/bin/env bash
# A job array of evolution runs, one per seed, for multi-seed experiments.
#
#   sbatch [--array=1-10] [sbatch options] jobs/seeds.sbatch CONFIG OUTROOT [evolve flags...]
#
# Array task N runs seed N into OUTROOT/seed-N, exactly as
#   sbatch jobs/evolve.sbatch CONFIG OUTROOT/seed-N --seed N [evolve flags...]
# would: each task resumes from its checkpoint, requeues itself before its time limit
# and has its own log (gaitevo-seeds-<array job>_<N>.out). The array indices are the seeds
# (--array=101-110 gives seeds 101 to 110; --array=1-10%4 runs at most 4 at once).
# Environment and exit codes as in jobs/evolve.sbatch. See docs/SLURM.md.
#
# These lines repeat evolve.sbatch's (Slurm reads only the submitted script's).
#SBATCH --job-name=gaitevo-seeds
#SBATCH --array=1-10
#SBATCH --ntasks=2
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --signal=B:USR1@300
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=gaitevo-seeds-%A_%a.out
##SBATCH --partition=compute
##SBATCH --account=myproject
##SBATCH --mem-per-cpu=1G
set -uo pipefail

die() { echo "seeds.sbatch: error: $*"; exit 2; }

[ $# -ge 2 ] || die "usage: sbatch [--array=1-10] jobs/seeds.sbatch CONFIG OUTROOT [evolve flags...]"
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "not an array task (submit with sbatch --array=...)"
submitted_args="$*"
config="$1" outroot="$2"
shift 2
for a in "$@"; do
  case "$a" in --seed | --seed=*) die "--seed is the array index here; choose seeds with --array" ;; esac
done

# The repository: Slurm runs a copy of this script; the job record's Command is the
# submitted path followed by the arguments.
if [ -z "${GAITEVO_ROOT:-}" ]; then
  command="$(scontrol show job "$SLURM_JOB_ID" 2>/dev/null | sed -n 's/^ *Command=//p' | head -n 1)"
  script="${command%" $submitted_args"}"
  if [ ! -f "$script" ] && [ -f "${SLURM_SUBMIT_DIR:-}/jobs/seeds.sbatch" ]; then
    script="$SLURM_SUBMIT_DIR/jobs/seeds.sbatch"
  fi
  [ -f "$script" ] || die "cannot find the repository (set GAITEVO_ROOT)"
  GAITEVO_ROOT="$(cd "$(dirname "$script")/.." && pwd)"
  export GAITEVO_ROOT
fi
seed="$SLURM_ARRAY_TASK_ID"
# exec keeps this process, the one Slurm signals before the time limit.
exec bash "$GAITEVO_ROOT/jobs/evolve.sbatch" "$config" "$outroot/seed-$seed" --seed "$seed" "$@"
