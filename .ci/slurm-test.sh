#!/usr/bin/env bash
# A real single-node Slurm on this machine: submit a stress batch as a job array of 3 shards
# plus the dependent merge job (`hybridnav stress --slurm 3`), wait, and check that the merged
# summary equals the unsharded run of the same maps bit for bit (timing fields aside).
# Installs Debian's slurmctld, slurmd, slurm-client and munge when missing; stops only the
# daemons it started, by their process ids, also when the check fails.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="$PWD/target/release/hybridnav"
[ -x "$BIN" ] || cargo build --release --locked

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq slurmctld slurmd slurm-client munge >/dev/null
fi

WORK=$(mktemp -d /tmp/hybridnav-slurm.XXXXXX)
chmod 755 "$WORK"
PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT

# munge: the package made the key; nothing runs at install. munged daemonizes as the munge
# user; its pid comes from its pid file.
if ! munge -n >/dev/null 2>&1; then
  mkdir -p /run/munge && chown munge:munge /run/munge && chmod 755 /run/munge
  mkdir -p "$WORK/munge" && chown munge:munge "$WORK/munge"
  su -s /bin/sh munge -c "munged --socket=/run/munge/munge.socket.2 --pid-file=$WORK/munge/munged.pid --seed-file=$WORK/munge/seed --log-file=$WORK/munge/munged.log"
  for _ in $(seq 50); do [ -s "$WORK/munge/munged.pid" ] && break; sleep 0.1; done
  PIDS+=("$(cat "$WORK/munge/munged.pid")")
  munge -n >/dev/null || { echo "slurm-test: munged did not start"; cat "$WORK/munge/munged.log"; exit 1; }
fi

HOST=$(hostname -s)
NODE=$(slurmd -C | head -1 | sed "s/^NodeName=[^ ]*/NodeName=$HOST/")
mkdir -p "$WORK/state" "$WORK/spool" "$WORK/log"
cat > "$WORK/slurm.conf" <<CONF
ClusterName=hybridnav
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MailProg=/bin/true
ReturnToService=2
MpiDefault=none
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
$NODE NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=batch Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$WORK/slurm.conf"
slurmctld -D -f "$SLURM_CONF" &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" &
PIDS+=($!)
for _ in $(seq 100); do
  if scontrol ping >/dev/null 2>&1 && sinfo -h -o %t 2>/dev/null | grep -qx idle; then break; fi
  sleep 0.3
done
sinfo -h -o "%N %t" | grep -q idle || { echo "slurm-test: the node never became idle"; tail -n 20 "$WORK"/log/*; exit 1; }

# A results directory a shell would misread: a space, and a command substitution that must
# never run. Two controllers, so that the merge must keep their comparison.
ARGS=(--maps 24 --seed 7 --density dense --obstacles 25 --controllers hybrid,fuzzy)
RESULTS="$WORK/my results \$(touch $WORK/pwned)"
"$BIN" stress "${ARGS[@]}" --slurm 3 --results "$RESULTS" > "$WORK/submit.sh"
WAIT=1 bash "$WORK/submit.sh"
[ ! -e "$WORK/pwned" ] || { echo "slurm-test: the script ran the \$(…) in --results"; exit 1; }
[ ! -e "$WORK/my" ] || { echo "slurm-test: the script wrote to a truncated path"; exit 1; }
"$BIN" stress "${ARGS[@]}" --json > "$WORK/single.json" || [ $? -le 1 ]
python3 - "$RESULTS/merged.json" "$WORK/single.json" <<'PY'
import json, sys
def deterministic(path):
    r = json.load(open(path))
    # The wall-clock figures (what StressReport::deterministic_view zeroes).
    for key in ("episodes_per_s", "wall_time_s", "controller_step_ns", "planning", "world_batch", "ran_alone"):
        r.pop(key, None)
    for summary in [s for _, s in (r.get("controllers") or {}).get("summaries", [])]:
        summary.pop("controller_step_ns", None)
        summary.pop("planning", None)
    episodes = r["episodes"] + [e for _, es in r.get("other_episodes", []) for e in es]
    for e in episodes:
        for key in ("controller_step_ns", "wall_ms", "planning_ms"):
            e.pop(key, None)
    return r
merged, single = (deterministic(p) for p in sys.argv[1:3])
if "controllers" not in merged:
    sys.exit("slurm-test: the merge dropped the controllers' comparison")
if merged != single:
    sys.exit("slurm-test: the merged summary differs from the single-machine run")
print(f"slurm-test: 3-task job array + merge = single run ({merged['reached']}/{merged['maps']} reached, 2 controllers)")
PY
ls "$RESULTS"/shard-{0,1,2}.json >/dev/null

