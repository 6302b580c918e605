#!/usr/bin/env bash
# Proves the two cluster recipes of docs/experiments.md on this machine: a small experiment run
# (1) in one process, (2) as 4 shards under GNU parallel, (3) as a 4-task Slurm job array on a
# single-node Slurm started here; the merged shards must equal the single run exactly
# (trials.jsonl, summary.json, table.md, table.csv). Installs Debian's slurm-wlm, munge and
# parallel; starts munged, slurmctld and slurmd and stops them at the end. Needs root (or sudo).
#
#   bash scripts/cluster_test.sh [path/to/cimpc-experiments]
#
# Without an argument it builds cimpc-experiments in build-release/ (as scripts/run.sh does).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

experiments="${1:-}"
if [[ -z "$experiments" ]]; then
  bash scripts/setup.sh
  cmake -S . -B build-release -DCMAKE_BUILD_TYPE=Release -DCIMPC_BUILD_TESTS=OFF \
    -DCIMPC_BUILD_BENCHMARKS=OFF -DCIMPC_BUILD_EXAMPLES=ON >/dev/null
  cmake --build build-release -j "${CIMPC_JOBS:-2}" --target cimpc-experiments
  experiments="$root/build-release/examples/experiments/cimpc-experiments"
fi
experiments="$(cd "$(dirname "$experiments")" && pwd)/$(basename "$experiments")"

sudo_cmd=()
[[ "$(id -u)" -ne 0 ]] && sudo_cmd=(sudo)
need=()
for pkg in slurm-wlm munge parallel; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || need+=("$pkg")
done
if [[ ${#need[@]} -gt 0 ]]; then
  echo "cluster_test: installing ${need[*]}"
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get -y -q update </dev/null >/dev/null
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get -y -q install --no-install-recommends "${need[@]}" </dev/null >/dev/null
fi

work="$(mktemp -d /tmp/cimpc-cluster-XXXXXX)"
chmod 755 "$work"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do "${sudo_cmd[@]}" kill "$pid" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT

# a small experiment: random pushes, two controllers, 4 trials per row (16 trials in all)
args=(--experiment random_push --controllers proposed,hlip --trials 4 --jobs 1 --quiet)

echo "cluster_test: single run"
"$experiments" "${args[@]}" --out "$work/single" >/dev/null

compare() {  # compare DIR: the merged result must equal the single run, file by file
  local dir="$1" label="$2" f
  for f in trials.jsonl summary.json table.md table.csv; do
    if ! cmp -s "$work/single/random_push/$f" "$dir/random_push/$f"; then
      echo "cluster_test: FAIL: $label: $f differs from the single run" >&2
      diff <(head -c 2000 "$work/single/random_push/$f") <(head -c 2000 "$dir/random_push/$f") >&2 || true
      exit 1
    fi
  done
  echo "cluster_test: $label: trials.jsonl, summary.json, table.md, table.csv equal the single run"
}

echo "cluster_test: GNU parallel, 4 shards, 2 at a time"
parallel --will-cite -j 2 "$experiments" "${args[@]}" --shard {}/4 --out "$work/parallel/shard{}" ::: 1 2 3 4
"$experiments" merge --out "$work/parallel/merged" "$work"/parallel/shard{1,2,3,4} >/dev/null
compare "$work/parallel/merged" "GNU parallel"

echo "cluster_test: single-node Slurm"
host="$(hostname -s)"
cpus="$(nproc)"
mem=$(( $(free -m | awk '/^Mem:/ {print $2}') * 9 / 10 ))
state="$work/slurm"
mkdir -p "$state"/{spool,state,log}
# munge: a key and its folders, the daemon as its user
"${sudo_cmd[@]}" mkdir -p /etc/munge /run/munge /var/log/munge /var/lib/munge
if [[ ! -s /etc/munge/munge.key ]]; then
  "${sudo_cmd[@]}" dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
fi
"${sudo_cmd[@]}" chown -R munge:munge /etc/munge /run/munge /var/log/munge /var/lib/munge
"${sudo_cmd[@]}" chmod 0400 /etc/munge/munge.key
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  "${sudo_cmd[@]}" su -s /bin/sh munge -c /usr/sbin/munged
  sleep 1
fi
pgrep -x munged >/dev/null && pids+=("$(pgrep -x munged | head -1)")
munge -n | unmunge | grep -q Success || { echo "cluster_test: FAIL: munge does not work" >&2; exit 1; }

conf="$state/slurm.conf"
cat >"$conf" <<EOF
ClusterName=cimpc
SlurmUser=root
SlurmctldHost=$host
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmdSpoolDir=$state/spool
StateSaveLocation=$state/state
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=cimpc Nodes=$host Default=YES State=UP MaxTime=INFINITE
EOF
export SLURM_CONF="$conf"
"${sudo_cmd[@]}" env SLURM_CONF="$conf" /usr/sbin/slurmctld
"${sudo_cmd[@]}" env SLURM_CONF="$conf" /usr/sbin/slurmd
sleep 2
for f in slurmctld.pid slurmd.pid; do [[ -s "$state/$f" ]] && pids+=("$(cat "$state/$f")"); done
for _ in $(seq 30); do
  sinfo -h -o %T 2>/dev/null | grep -Eq "idle|mixed" && break
  sleep 1
done
sinfo -h -o "%N %T" || { echo "cluster_test: FAIL: slurm did not come up (logs in $state/log)" >&2; exit 1; }

# the recipe of docs/experiments.md: one array task per shard, then merge
cat >"$work/shard.sbatch" <<EOF
#!/usr/bin/env bash
#SBATCH --job-name=cimpc-experiments
#SBATCH --array=1-4
#SBATCH --cpus-per-task=1
#SBATCH --output=$work/slurm/log/shard_%a.out
exec "$experiments" ${args[*]} --shard \${SLURM_ARRAY_TASK_ID}/\${SLURM_ARRAY_TASK_COUNT} --out "$work/slurm/shard\${SLURM_ARRAY_TASK_ID}"
EOF
sbatch --wait "$work/shard.sbatch"
"$experiments" merge --out "$work/slurm/merged" "$work"/slurm/shard{1,2,3,4} >/dev/null
compare "$work/slurm/merged" "Slurm job array"
echo "cluster_test: passed"
