#!/usr/bin/env bash
# A throw-away single-node Slurm cluster on localhost, for the Slurm tests and for trying
# the job scripts by hand. Debian's slurm-wlm and munge; needs root.
#
#   tests/slurm/cluster.sh start STATE   start munged, slurmctld and slurmd; write STATE
#   tests/slurm/cluster.sh stop STATE    cancel the jobs, stop the daemons by pid, clean up
#   tests/slurm/cluster.sh run CMD...    start, run CMD with SLURM_CONF set, stop (always)
#
# GAITEVO_SLURM_NODES=K (default 1) starts K slurmd daemons on this host, one per node
# name (n1..nK, each with GAITEVO_SLURM_CPUS CPUs, default nproc), so that a job can get a
# K-node allocation (Debian's slurmd runs several per host: `slurmd -N NAME`).
# STATE is a shell file to source: it exports SLURM_CONF and records the temporary folder
# and every pid this script started. Everything lives in that temporary folder (generated
# slurm.conf, a fresh munge key and socket, spool, state and logs); ports are picked free,
# so the cluster never touches /etc/slurm, /etc/munge or a cluster that is already running.
# A watchdog stops the cluster in case nobody calls stop: when the process that ran start
# (ctest, your shell) is gone, or after GAITEVO_SLURM_LIFETIME seconds (default 3600).
# stop copies the daemons' logs to STATE's name without extension plus "-logs";
# GAITEVO_SLURM_KEEP=1 keeps the whole folder.
# Exit codes: 0 ok, 77 cannot run here (not root, slurm-wlm or munge missing), 1 failure.
set -euo pipefail

SELF="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")"
CPUS="${GAITEVO_SLURM_CPUS:-$(nproc)}"          # CPUs the node offers to jobs
NODES="${GAITEVO_SLURM_NODES:-1}"               # slurmd daemons on this host (node names)
LIFETIME="${GAITEVO_SLURM_LIFETIME:-3600}"      # seconds before the watchdog stops all
OWNER="$PPID"                                   # the cluster lives no longer than it

log() { echo "cluster.sh: $*" >&2; }

usage() {
  sed -n '2,/^set -e/p' "$SELF" | sed '$d; s/^# \{0,1\}//' >&2
  exit 1
}

# A TCP port nobody listens on (the kernel picks it; a race with another binder is
# possible but harmless: the daemon then fails to start and start reports it).
free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'
}

# Waits until "$@" succeeds, at most $timeout seconds (global, default 30).
wait_for() {
  local deadline=$((SECONDS + ${timeout:-30}))
  until "$@" >/dev/null 2>&1; do
    [ $SECONDS -lt $deadline ] || return 1
    sleep 0.2
  done
}

pid_alive() { [ -n "${1:-}" ] && kill -0 "$1" 2>/dev/null; }

# Reads a pid file written by a daemon, waiting for it to appear.
read_pid() {
  timeout=10 wait_for test -s "$1" || return 1
  tr -d ' \n' <"$1"
}

# Stops processes by pid, given as name=pid: SIGTERM to all, SIGKILL to those still alive
# after five seconds.
stop_pids() {
  local np name pid left
  for np in "$@"; do
    pid="${np#*=}"
    if pid_alive "$pid"; then kill -TERM "$pid" 2>/dev/null || true; fi
  done
  for _ in $(seq 50); do
    left=0
    for np in "$@"; do pid_alive "${np#*=}" && left=1; done
    [ $left = 1 ] || return 0
    sleep 0.1
  done
  for np in "$@"; do
    name="${np%%=*}" pid="${np#*=}"
    if pid_alive "$pid"; then
      log "$name (pid $pid) ignored SIGTERM; killing it"
      kill -KILL "$pid" 2>/dev/null || true
    fi
  done
}

write_state() {
  cat >"$STATE" <<EOF
# Written by tests/slurm/cluster.sh; source it to use the cluster.
export SLURM_CONF='$DIR/etc/slurm.conf'
GAITEVO_SLURM_DIR='$DIR'
GAITEVO_SLURM_CPUS='$CPUS'
MUNGED_PID='${MUNGED_PID:-}'
SLURMCTLD_PID='${SLURMCTLD_PID:-}'
SLURMD_PID='${SLURMD_PID:-}'
GAITEVO_SLURM_NODE_NAMES='${NODE_NAMES:-}'
WATCHDOG_PID='${WATCHDOG_PID:-}'
EOF
}

show_logs() {
  local f
  for f in "$DIR"/log/*.log; do
    [ -f "$f" ] || continue
    echo "----- tail of $f" >&2
    tail -n 25 "$f" >&2
  done
}

# Step daemons of this cluster that outlived slurmd (slurmstepd working in $DIR), with all
# their descendants (the job scripts, mpirun, the ranks).
stray_pids() {
  local d p stat rest ppid
  local -A children=()
  local queue=()
  for d in /proc/[0-9]*; do
    p="${d#/proc/}"
    stat="$(cat "$d/stat" 2>/dev/null)" || continue
    rest="${stat##*) }"     # the fields after "pid (comm) "
    ppid="${rest#* }" ppid="${ppid%% *}"
    children[$ppid]+=" $p"
    if [ "$(cat "$d/comm" 2>/dev/null)" = slurmstepd ]; then
      case "$(readlink "$d/cwd" 2>/dev/null)" in "$DIR"/*) queue+=("$p") ;; esac
    fi
  done
  while [ ${#queue[@]} -gt 0 ]; do
    p="${queue[0]}"
    queue=("${queue[@]:1}")
    echo "$p"
    # shellcheck disable=SC2206  # a list of pids
    queue+=(${children[$p]:-})
  done
}

cmd_stop() {
  STATE="$1"
  [ -f "$STATE" ] || return 0
  # shellcheck disable=SC1090
  . "$STATE"
  DIR="$GAITEVO_SLURM_DIR"
  # The watchdog first, unless we are the watchdog.
  if [ "${WATCHDOG_PID:-}" != "${GAITEVO_SLURM_WATCHDOG:-none}" ]; then
    if pid_alive "${WATCHDOG_PID:-}"; then kill -TERM -- "-$WATCHDOG_PID" 2>/dev/null || true; fi
  fi
  # Jobs next, so that slurmd's step daemons end their processes themselves.
  if pid_alive "${SLURMCTLD_PID:-}"; then
    local jobs
    jobs="$(squeue -h -o %A 2>/dev/null || true)"
    if [ -n "$jobs" ]; then
      # shellcheck disable=SC2086
      scancel $jobs 2>/dev/null || true
      timeout=15 wait_for test -z "$(squeue -h -t running,completing -o %A 2>/dev/null)" ||
        log "jobs still running after scancel: $(squeue -h -o '%A %T' | tr '\n' ' ')"
    fi
  fi
  local sp slurmds=()
  for sp in ${SLURMD_PID:-}; do slurmds+=("slurmd=$sp"); done
  stop_pids "${slurmds[@]}" "slurmctld=${SLURMCTLD_PID:-}" "munged=${MUNGED_PID:-}"
  local p strays=()
  for p in $(stray_pids); do strays+=("stray=$p"); done
  if [ ${#strays[@]} -gt 0 ]; then
    log "stopping ${#strays[@]} processes left by slurmd: ${strays[*]}"
    stop_pids "${strays[@]}"
  fi
  # The daemons' logs outlive the cluster, next to STATE, for the post-mortem.
  local keep_logs="${STATE%.*}-logs"
  rm -rf "$keep_logs"
  cp -r "$DIR/log" "$keep_logs" 2>/dev/null || true
  if [ "${GAITEVO_SLURM_KEEP:-0}" = 1 ]; then
    log "stopped; kept $DIR"
  else
    rm -rf "$DIR"
    log "stopped"
  fi
  rm -f "$STATE"
}

cmd_start() {
  STATE="$1"
  if [ "$(id -u)" != 0 ]; then
    log "needs root (slurmd runs jobs as their user); skipping"
    exit 77
  fi
  local b
  for b in munged slurmctld slurmd sbatch scontrol squeue python3; do
    if ! command -v "$b" >/dev/null 2>&1; then
      log "$b not found (Debian packages slurm-wlm, munge); skipping"
      exit 77
    fi
  done
  if [ -f "$STATE" ]; then
    log "stopping the cluster left by an earlier start ($STATE)"
    cmd_stop "$STATE"
  fi
  mkdir -p "$(dirname "$STATE")"
  STATE="$(cd "$(dirname "$STATE")" && pwd)/$(basename "$STATE")"

  DIR="$(mktemp -d "${TMPDIR:-/tmp}/gaitevo-slurm.XXXXXX")"
  chmod 0755 "$DIR"
  MUNGED_PID="" SLURMCTLD_PID="" SLURMD_PID="" WATCHDOG_PID=""
  write_state
  # Whatever fails from here on, stop what was started.
  trap 'rc=$?; if [ $rc -ne 0 ]; then log "start failed"; show_logs; cmd_stop "$STATE"; fi' EXIT

  mkdir -p "$DIR"/{etc,log,state,spool,run}
  install -d -o munge -g munge -m 0755 "$DIR/munge"
  dd if=/dev/urandom bs=1 count=1024 status=none >"$DIR/munge/munge.key"
  chown munge:munge "$DIR/munge/munge.key"
  chmod 0400 "$DIR/munge/munge.key"

  local host ctld_port slurmd_port node_lines="" i port ports=""
  host="$(hostname -s)"
  ctld_port="$(free_port)"
  slurmd_port="$(free_port)"
  while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port="$(free_port)"; done
  if [ "$NODES" = 1 ]; then
    NODE_NAMES="$host"
    node_lines="NodeName=$host NodeAddr=127.0.0.1 CPUs=$CPUS State=UNKNOWN"
  else
    # Several slurmd on one host: each node name gets its own port (Port=), spool, pid
    # file and log (%n in the paths below is the node name).
    NODE_NAMES=""
    for i in $(seq "$NODES"); do
      port="$(free_port)"
      while [[ " $ctld_port $slurmd_port $ports " == *" $port "* ]]; do port="$(free_port)"; done
      ports+=" $port"
      NODE_NAMES+="${NODE_NAMES:+ }n$i"
      node_lines+="NodeName=n$i NodeHostname=$host NodeAddr=127.0.0.1 Port=$port CPUs=$CPUS State=UNKNOWN"$'\n'
    done
  fi

  cat >"$DIR/etc/slurm.conf" <<EOF
# Generated by tests/slurm/cluster.sh: a single-node cluster on localhost.
ClusterName=gaitevo-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$DIR/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool/%n
# Per node (%n) and per cluster: srun --mpi=pmix makes its client folder in TmpFS, named by
# uid, job and step only, so two slurmd on one host (or a stale folder of an earlier
# cluster, whose job ids start at 1 again) would collide.
TmpFS=$DIR/tmp/%n
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd-%n.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd-%n.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups in this container: plain process tracking, no task binding.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=2
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
# Short waits, so that cancelled and requeued jobs clear quickly.
KillWait=5
MessageTimeout=10
InactiveLimit=0
MinJobAge=600
SlurmdTimeout=60
SlurmdParameters=config_overrides
${node_lines%$'\n'}
PartitionName=debug Nodes=${NODE_NAMES// /,} Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$DIR/etc/slurm.conf"
  # Inherited by slurmstepd, so that stop can find strays of this cluster.
  export GAITEVO_SLURM_DIR="$DIR"

  runuser -u munge -- munged \
    --socket="$DIR/munge/munge.socket" --key-file="$DIR/munge/munge.key" \
    --pid-file="$DIR/munge/munged.pid" --log-file="$DIR/munge/munged.log" \
    --seed-file="$DIR/munge/munged.seed"
  MUNGED_PID="$(read_pid "$DIR/munge/munged.pid")"
  write_state
  timeout=10 wait_for munge -n -S "$DIR/munge/munge.socket" ||
    { log "munged does not answer"; cat "$DIR/munge/munged.log" >&2; exit 1; }

  slurmctld -f "$SLURM_CONF"
  SLURMCTLD_PID="$(read_pid "$DIR/run/slurmctld.pid")"
  write_state
  timeout=30 wait_for scontrol ping || { log "slurmctld does not answer"; exit 1; }

  local node
  for node in $NODE_NAMES; do
    mkdir -p "$DIR/spool/$node" "$DIR/tmp/$node"
    slurmd -f "$SLURM_CONF" -N "$node"
    SLURMD_PID+="${SLURMD_PID:+ }$(read_pid "$DIR/run/slurmd-$node.pid")"
    write_state
  done
  nodes_idle() { [ "$(sinfo -h -N -o %T | grep -cx idle)" -eq "$NODES" ]; }
  timeout=60 wait_for nodes_idle ||
    { log "not all of $NODE_NAMES became idle: $(sinfo -h -N -o '%N %T %E' | tr '\n' ' ')"; exit 1; }

  # The watchdog: stops the cluster when its owner is gone (ctest killed, say) or after
  # LIFETIME seconds. Its own session, so that stop can end it and its sleep as a group.
  # shellcheck disable=SC2016  # expanded by the watchdog's shell
  setsid bash -c '
    export GAITEVO_SLURM_WATCHDOG=$$
    end=$((SECONDS + $1))
    while kill -0 "$4" 2>/dev/null && [ $SECONDS -lt $end ]; do sleep 2; done
    echo "cluster.sh: watchdog: owner $4 gone or $1 s over; stopping the cluster" >&2
    exec "$2" stop "$3"' watchdog "$LIFETIME" "$SELF" "$STATE" "$OWNER" \
    </dev/null >>"$DIR/log/watchdog.log" 2>&1 &
  WATCHDOG_PID=$!
  write_state

  # A trivial job through the whole chain (submit, schedule, launch, munge credentials).
  local out="$DIR/log/smoke.out" job
  # shellcheck disable=SC2016  # expanded in the job
  job="$(sbatch --parsable -n 1 -o "$out" --wrap 'echo smoke ok on $(hostname -s)')"
  job_done() { [ -z "$(squeue -h -j "$job" -o %A 2>/dev/null)" ]; }
  timeout=60 wait_for job_done || { log "smoke job $job never ended"; exit 1; }
  grep -q "smoke ok" "$out" 2>/dev/null || { log "smoke job $job did not run"; exit 1; }

  trap - EXIT
  log "up: SLURM_CONF=$SLURM_CONF, node(s) $NODE_NAMES with $CPUS CPUs each (state in $STATE)"
}

cmd_run() {
  local state
  state="$(mktemp -u "${TMPDIR:-/tmp}/gaitevo-slurm-state.XXXXXX")"
  OWNER=$$
  cmd_start "$state"
  trap 'cmd_stop "'"$state"'"' EXIT
  # shellcheck disable=SC1090
  . "$state"
  local rc=0
  "$@" || rc=$?
  return $rc
}

case "${1:-}" in
  start) [ $# -eq 2 ] || usage; cmd_start "$2" ;;
  stop) [ $# -eq 2 ] || usage; cmd_stop "$2" ;;
  run) shift; [ $# -ge 1 ] || usage; cmd_run "$@" ;;
  *) usage ;;
esac
