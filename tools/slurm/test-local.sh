#!/usr/bin/env bash
# End-to-end test of batch rendering on a real single-node Slurm (as root): installs slurm-wlm
# and munge, starts munged, slurmctld and slurmd with a generated slurm.conf, submits a 4-task
# array rendering 16 small jobs, checks every output byte for byte against a local
# single-process render, deletes two outputs, resubmits, checks only those two were rendered
# again, and stops the daemons it started (by their pid files).
#   tools/slurm/test-local.sh TESSERA_BINARY
set -euo pipefail
tessera=$(realpath "${1:?usage: test-local.sh path/to/tessera}")
here=$(dirname "$(realpath "$0")")
need=()
for p in slurm-wlm munge; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'ok installed' || need+=("$p"); done
if ((${#need[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
work=$(mktemp -d /tmp/tessera-slurm.XXXXXX)
host=$(hostname -s)
conf=$work/slurm.conf
mkdir -p "$work"/{state,spool,out,local,log}

cleanup() {
  for pid in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munged.pid"; do
    [[ -f $pid ]] && kill "$(cat "$pid")" 2>/dev/null || true
  done
  sleep 1
}
trap cleanup EXIT

# munge: a key of mode 400 owned by the munge user, and the daemon running as munge.
install -d -o munge -g munge -m 700 /etc/munge /var/lib/munge /var/log/munge
install -d -o munge -g munge -m 755 /run/munge
if [[ ! -s /etc/munge/munge.key ]]; then
  dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
fi
chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
runuser -u munge -- /usr/sbin/munged --pid-file="$work/munged.pid.tmp" --socket=/run/munge/munge.socket.2 || true
sleep 1
cp /run/munge/munged.pid "$work/munged.pid" 2>/dev/null || cp "$work/munged.pid.tmp" "$work/munged.pid" 2>/dev/null || \
  pgrep -x munged | head -1 > "$work/munged.pid"

cat > "$conf" <<CONF
ClusterName=tessera-test
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
NodeName=$host CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$conf
/usr/sbin/slurmctld -f "$conf"
/usr/sbin/slurmd -f "$conf"
for _ in $(seq 60); do sinfo -h -o %T 2>/dev/null | grep -qE 'idle|mix' && break; sleep 1; done
sinfo

# 16 small jobs over the built-in scenes.
manifest=$work/manifest.jsonl
: > "$manifest"
scenes=(demo ssao reflections post)
for i in $(seq 0 15); do
  s=${scenes[$((i % 4))]}
  echo "{\"name\": \"job-$i\", \"scene\": \"$s\", \"size\": \"96x54\", \"output\": \"frames/$i.png\", \"frame\": {\"index\": $i, \"count\": 16}}" >> "$manifest"
done

wait_for() { # wait until the given job ids have left the queue
  for _ in $(seq 600); do
    [[ -z "$(squeue -h -j "$1" 2>/dev/null)" ]] && return 0
    sleep 1
  done
  echo "timed out waiting for $1"; return 1
}

start=$(date +%s.%N)
ids=$(TESSERA=$tessera bash "$here/submit.sh" "$manifest" "$work/out" 4 1)
echo "$ids"
array=${ids#array=}; array=${array%% *}; verify=${ids##*verify=}
wait_for "$array,$verify"
end=$(date +%s.%N)
python3 - "$work/out/index.json" <<'PY'
import json, sys
idx = json.load(open(sys.argv[1]))
assert idx["complete"], idx
assert len(idx["jobs"]) == 16
PY
echo "throughput: 16 jobs in $(echo "$end - $start" | bc) s on 1 node (4 tasks x 1 CPU)"

# Every output byte for byte against a local single-process render of the same job.
"$tessera" batch "$manifest" --out "$work/local" --quiet
for i in $(seq 0 15); do cmp "$work/out/frames/$i.png" "$work/local/frames/$i.png"; done
echo "all 16 outputs byte-identical to local renders"

# Resubmit after deleting two outputs: only those two are rendered again.
rm "$work/out/frames/3.png" "$work/out/frames/10.png"
ids=$(TESSERA=$tessera bash "$here/submit.sh" "$manifest" "$work/out" 4 1)
array=${ids#array=}; array=${array%% *}; verify=${ids##*verify=}
wait_for "$array,$verify"
python3 - "$work/out" <<'PY'
import json, sys, glob
rendered = sorted(j["name"] for f in glob.glob(sys.argv[1] + "/summary-*-of-4.json")
                  for j in json.load(open(f))["jobs"] if j["status"] == "rendered")
assert rendered == ["job-10", "job-3"], rendered
assert json.load(open(sys.argv[1] + "/index.json"))["complete"]
print("resubmission re-rendered exactly", rendered)
PY
cmp "$work/out/frames/3.png" "$work/local/frames/3.png"
cmp "$work/out/frames/10.png" "$work/local/frames/10.png"
echo "slurm test passed"
