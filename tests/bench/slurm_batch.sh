#!/bin/bash
# slurm_batch.sh ANIMATE3D MESH_DIR [ASSETS] [TASKS...]: `animate3d batch` on the one-node
# Slurm cluster of tests/cluster/slurm_cluster.sh (started here, stopped at the end), against
# the same batch with `--jobs 2` on this machine.
#
# The inputs are those of tests/bench/batch_throughput.sh: ASSETS (default 200) copies of
# eight of CGAL's meshes from MESH_DIR (build/test-data/meshes), round-robin under distinct
# names.
# For each TASKS (default 1 2 3 4 5 6 7 8) the batch is written with --slurm --tasks TASKS and
# submitted; its time runs from the submission until the summary job has written batch.json.
# Before each cluster run the local one runs again, so load from elsewhere on the machine
# weighs on both alike. Prints a Markdown table: tasks, seconds, assets a minute, the
# `--jobs 2` run of the same round and the ratio to it, and the load average (1 minute) before
# the round, which says how much else the machine was doing.
set -u
animate3d=$(realpath "$1")
meshes=$(realpath "$2")
assets=${3:-200}
shift 3 2>/dev/null || shift $#
tasks_list=("$@")
[ ${#tasks_list[@]} -gt 0 ] || tasks_list=(1 2 3 4 5 6 7 8)
here=$(cd "$(dirname "$0")" && pwd)
cluster="$here/../cluster/slurm_cluster.sh"

work=$(mktemp -d /tmp/a3d-bench.XXXXXX)
cluster_dir="$work/c"
trap '"$cluster" stop "$cluster_dir"; rm -rf "$work"' EXIT
"$cluster" start "$cluster_dir" || exit 1
source "$cluster_dir/env"

# The inputs of tests/bench/batch_throughput.sh, file for file.
mkdir -p "$work/in"
meshes_used=(eight femur hand knot cow dino camel elephant)
for i in $(seq 0 $((assets - 1))); do
  mesh=${meshes_used[$((i % 8))]}
  cp "$meshes/$mesh.off" "$work/in/$(printf '%s-%03d' "$mesh" "$i").off"
done
cd "$work" || exit 1

wait_for_job() {
  while [ -n "$(squeue -h -j "$1" -o %i 2>/dev/null)" ]; do sleep 0.1; done
}
seconds_now() { date +%s.%N; }
per_minute() { awk -v n="$assets" -v s="$1" 'BEGIN { printf "%.0f", n * 60 / s }'; }

echo "| array tasks | seconds | assets a minute | --jobs 2 here, same round | cluster against --jobs 2 | load average before |"
echo "|---:|---:|---:|---:|---:|---:|"
for tasks in "${tasks_list[@]}"; do
  rm -rf local out
  load=$(cut -d' ' -f1 /proc/loadavg)
  start=$(seconds_now)
  "$animate3d" batch in -o local --jobs 2 >/dev/null || echo "local batch failed ($?)" >&2
  local_seconds=$(awk -v a="$start" -v b="$(seconds_now)" 'BEGIN { print b - a }')

  start=$(seconds_now)
  "$animate3d" batch in -o out --slurm --tasks "$tasks" --submit --json >submit.json || {
    echo "submission failed" >&2
    exit 1
  }
  merge=$(python3 -c 'import json; print(json.load(open("submit.json"))["merge_job"])')
  wait_for_job "$merge"
  seconds=$(awk -v a="$start" -v b="$(seconds_now)" 'BEGIN { print b - a }')
  ok=$(python3 -c 'import json; print(json.load(open("out/batch.json"))["counts"]["ok"])')
  [ "$ok" = "$assets" ] || echo "only $ok of $assets assets ok with $tasks tasks" >&2
  printf '| %s | %.1f | %s | %.1f s, %s a minute | %.2fx | %s |\n' "$tasks" "$seconds" \
    "$(per_minute "$seconds")" "$local_seconds" "$(per_minute "$local_seconds")" \
    "$(awk -v l="$local_seconds" -v s="$seconds" 'BEGIN { print l / s }')" "$load"
done
