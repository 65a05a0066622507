#!/usr/bin/env bash
# A real single-node SLURM cluster on this machine (slurmctld + slurmd on localhost, munge auth),
# for running and testing the DAG through workflow/profiles/slurm/. Debian 12 packages slurm-wlm and
# munge (SLURM 22.05).
#
#   workflow/slurm/local-cluster.sh start    install if missing (root), configure, start, wait for idle
#   workflow/slurm/local-cluster.sh status   exit 0 if the node answers and is usable, 3 otherwise
#   workflow/slurm/local-cluster.sh stop     stop exactly the daemons `start` started (pid files)
#
# `start` is idempotent: a cluster that already answers is reused and nothing is restarted. The
# daemons this script started are recorded in $NOFALL_SLURM_STATE (pid files plus one "started-by-us"
# marker per daemon), and `stop` signals only those pids, never daemons found by name: a munged or
# slurmd of the machine's own keeps running.
#
# slurm.conf goes to /etc/slurm/slurm.conf, not to a private path with SLURM_CONF: srun inside a
# batch job (how the Snakemake plugin starts every rule) reads the default path, since a job step does
# not inherit a custom SLURM_CONF. The script writes that file only if it is absent or was written by
# this script (first line); a site's own slurm.conf is never overwritten.
set -euo pipefail

STATE=${NOFALL_SLURM_STATE:-/run/nofall-slurm}     # pid files, markers, logs, spool of this cluster
CONF_DIR=/etc/slurm
CONF=$CONF_DIR/slurm.conf
MARKER="# written by nofall workflow/slurm/local-cluster.sh"
PARTITION=${NOFALL_SLURM_PARTITION:-nofall}
WAIT_S=${NOFALL_SLURM_WAIT:-120}                   # [s] how long start waits for the node to be idle
PACKAGES="slurm-wlm munge"

log() { echo "local-cluster: $*" >&2; }
die() { log "error: $*"; exit 1; }

pid_alive() {  # pid_alive FILE NAME: FILE holds the pid of a live, non-zombie process called NAME
  local pid
  [ -s "$1" ] || return 1
  pid=$(cat "$1")
  [[ $pid =~ ^[0-9]+$ ]] || return 1
  [ -d "/proc/$pid" ] || return 1
  # a stale pid file (machine restarted, daemon crashed) may name a recycled pid: check what it runs
  [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$2" ] || return 1
  ! grep -q '^State:[[:space:]]*Z' "/proc/$pid/status" 2>/dev/null
}

missing_packages() {
  local p out=""
  for p in $PACKAGES; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || out="$out $p"
  done
  echo "$out"
}

install_packages() {
  local missing
  missing=$(missing_packages)
  [ -z "$missing" ] && return 0
  if [ "$(id -u)" != 0 ] || ! command -v apt-get >/dev/null; then
    log "missing Debian packages:$missing"
    log "install them with: sudo apt-get update && sudo apt-get install -y$missing"
    exit 1
  fi
  log "installing Debian packages:$missing"
  # Another apt-get may hold the dpkg lock (parallel set-ups): wait for it instead of failing.
  apt-get -o DPkg::Lock::Timeout=600 update -qq
  DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600 install -y -qq \
    --no-install-recommends $missing >/dev/null
  # The packages' own services are not ours to run (and there is no init system here): if the
  # post-install scripts started any, they are left alone; this script uses its own pid files.
}

node_line() {  # NodeName=... CPUs=... RealMemory=... as slurmd detects this host
  local line
  line=$(slurmd -C 2>/dev/null | grep '^NodeName=' | head -n1) || true
  [ -n "$line" ] || die "slurmd -C did not report this host's hardware"
  echo "$line NodeAddr=127.0.0.1 State=UNKNOWN"
}

write_conf() {
  if [ -e "$CONF" ] && [ "$(head -n1 "$CONF")" != "$MARKER" ]; then
    die "$CONF exists and was not written by this script; refusing to overwrite a site configuration"
  fi
  local node host
  node=$(node_line)
  host=$(echo "$node" | sed -n 's/^NodeName=\([^ ]*\).*/\1/p')
  mkdir -p "$CONF_DIR" "$STATE/spool/ctld" "$STATE/spool/d"
  cat >"$CONF.tmp" <<EOF
$MARKER
# A single-node test cluster: this host's CPUs and memory (slurmd -C), one partition, no accounting.
ClusterName=nofall
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$STATE/spool/ctld
SlurmdSpoolDir=$STATE/spool/d
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
# No cgroups (containers often lack them): plain process tracking, no task affinity.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
# A finished job stays visible to squeue/scontrol for 10 min (the plugin polls job states).
MinJobAge=600
KillWait=10
$node
PartitionName=$PARTITION Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$CONF.tmp" "$CONF"
}

start_munge() {
  if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    return 0  # some munged (ours or the machine's) already answers: use it
  fi
  [ -s /etc/munge/munge.key ] || {
    log "creating /etc/munge/munge.key"
    mungekey --create --keyfile /etc/munge/munge.key 2>/dev/null \
      || dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null
    chown munge:munge /etc/munge/munge.key; chmod 400 /etc/munge/munge.key
  }
  # munged runs as user munge and writes its own pid file, so it gets a directory it may write
  mkdir -p /run/munge /var/lib/munge /var/log/munge "$STATE/munge"
  chown munge:munge /run/munge /var/lib/munge /var/log/munge "$STATE/munge"
  runuser -u munge -- munged --pid-file="$STATE/munge/munged.pid"
  for _ in $(seq 50); do
    if pid_alive "$STATE/munge/munged.pid" munged; then touch "$STATE/munged.ours"; break; fi
    sleep 0.1
  done
  munge -n | unmunge >/dev/null || die "munged does not answer"
}

start_daemon() {  # start_daemon slurmctld|slurmd
  local name=$1
  if pid_alive "$STATE/$name.pid" "$name"; then return 0; fi
  # -c: a fresh controller starts with no jobs; a run killed before it could stop the cluster (a
  # SIGKILLed test, a session that ended) must not leave its queued jobs to be resumed by the next one.
  if [ "$name" = slurmctld ]; then slurmctld -c -i; else slurmd; fi
  for _ in $(seq 100); do
    pid_alive "$STATE/$name.pid" "$name" && { touch "$STATE/$name.ours"; return 0; }
    sleep 0.1
  done
  die "$name did not start; its log: $STATE/$name.log"
}

node_state() { sinfo -h -N -o '%t' 2>/dev/null | head -n1; }

usable() {  # the controller answers and the node can take jobs
  case "$(node_state)" in idle*|mix*|alloc*|comp*) return 0 ;; *) return 1 ;; esac
}

cmd_status() {
  if usable; then
    echo "running: node $(sinfo -h -N -o '%N %t %c CPUs %m MB') partition $(sinfo -h -o '%P' | head -n1)"
    return 0
  fi
  echo "not running"
  return 3
}

cmd_start() {
  if command -v sinfo >/dev/null && usable; then
    log "reusing the running cluster"; cmd_status; return 0
  fi
  install_packages
  [ "$(id -u)" = 0 ] || die "starting the daemons needs root (run: sudo $0 start)"
  mkdir -p "$STATE"
  # whatever fails from here on, stop the daemons this call started (never leave half a cluster)
  trap 'log "start failed: stopping the daemons it started"; cmd_stop' EXIT
  write_conf
  start_munge
  start_daemon slurmctld
  start_daemon slurmd
  local deadline=$((SECONDS + WAIT_S)) state
  while [ $SECONDS -lt $deadline ]; do
    state=$(node_state)
    case "$state" in
      idle*) trap - EXIT; cmd_status; return 0 ;;
      down*|drain*|unk*|"") scontrol update nodename=ALL state=resume >/dev/null 2>&1 || true ;;
    esac
    sleep 1
  done
  die "the node did not become idle within $WAIT_S s (state: ${state:-none}); logs in $STATE"
}

stop_one() {  # stop_one NAME PIDFILE: SIGTERM the pid in PIDFILE if this script started NAME
  local name=$1 pidfile=$2 pid
  [ -e "$STATE/$name.ours" ] || return 0
  if pid_alive "$pidfile" "$name"; then
    pid=$(cat "$pidfile")
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 100); do [ -d "/proc/$pid" ] || break; sleep 0.1; done
    if [ -d "/proc/$pid" ]; then log "$name ($pid) ignored SIGTERM: SIGKILL"; kill -KILL "$pid" 2>/dev/null || true; fi
    log "stopped $name ($pid)"
  fi
  rm -f "$STATE/$name.ours" "$pidfile"
}

cmd_stop() {
  # jobs still running would keep their slurmstepd alive after slurmd: cancel them first
  if [ -e "$STATE/slurmctld.ours" ] && pid_alive "$STATE/slurmctld.pid" slurmctld; then
    scancel --partition="$PARTITION" --full >/dev/null 2>&1 || true
    for _ in $(seq 60); do
      [ -z "$(squeue -h -t RUNNING,COMPLETING,PENDING -o %i 2>/dev/null)" ] && break
      sleep 0.5
    done
  fi
  stop_one slurmd "$STATE/slurmd.pid"
  stop_one slurmctld "$STATE/slurmctld.pid"
  stop_one munged "$STATE/munge/munged.pid"
}

case "${1:-}" in
  start) cmd_start ;;
  stop) cmd_stop ;;
  status) cmd_status ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
