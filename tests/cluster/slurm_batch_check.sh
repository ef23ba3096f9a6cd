#!/bin/bash
# `animate3d batch --slurm --submit` on a real Slurm cluster (run it under slurm_cluster.sh,
# which exports SLURM_CONF):
#   1. 40 assets as 4 array tasks: the summary job's batch.json lists all 40, all ok, and equals
#      a `--jobs 2` run on this machine over the same inputs;
#   2. the same batch again, with task 0 cancelled (scancel) once it has done some of its share:
#      the summary marks the rest of that share failed; task 0 submitted again skips what it had
#      done (those reports untouched) and the new summary equals the `--jobs 2` run.
#
#   slurm_batch_check.sh ANIMATE3D SAME_BATCH MESH_DIR WORK_DIR
# SAME_BATCH compares two batch.json files (same_batch.cpp); MESH_DIR holds CGAL's meshes
# (tests/test_data.cmake); WORK_DIR is emptied first.
set -u
animate3d=$1
same_batch=$2
meshes=$3
work=$4

fail() {
  echo "slurm_batch_check: FAILED: $*" >&2
  exit 1
}
[ -n "${SLURM_CONF:-}" ] || fail "SLURM_CONF is not set: run this under tests/cluster/slurm_cluster.sh run"

# Waits until none of the jobs is pending or running (at most $2 seconds).
wait_for_job() {
  local id=$1 limit=$2 start=$SECONDS
  while [ -n "$(squeue -h -j "$id" -o %i 2>/dev/null)" ]; do
    [ $((SECONDS - start)) -lt "$limit" ] || {
      squeue >&2
      fail "job $id still queued or running after ${limit}s"
    }
    sleep 0.5
  done
}

json_field() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])' "$1" "$2"; }
count_status() {
  python3 -c 'import json,sys; print(sum(1 for a in json.load(open(sys.argv[1]))["assets"] if a["status"] == sys.argv[2]))' "$1" "$2"
}
# The NAMEs task $2 does, from OUTDIR/assets.txt (a header, then `name task input` lines).
share_of() { awk -F'\t' -v task="$2" 'NR > 1 && $2 == task {print $1}' "$1/assets.txt"; }

rm -rf "$work"
mkdir -p "$work/in/crowd" || fail "cannot create $work"
# 40 small characters: five of CGAL's meshes, eight variants each (two in a subfolder).
for variant in 1 2 3 4 5 6 7 8; do
  for mesh in eight hand knot cow elephant; do
    folder="$work/in"
    [ "$variant" -gt 6 ] && folder="$work/in/crowd"
    cp "$meshes/$mesh.off" "$folder/$mesh-$variant.off" || fail "no $meshes/$mesh.off"
  done
done
cd "$work" || fail "cannot enter $work"

echo "== 40 assets as 4 array tasks"
"$animate3d" batch in -o cluster --slurm --tasks 4 --submit --json >submit.json ||
  fail "batch --slurm --submit exited with $?"
cat submit.json
array=$(json_field submit.json array_job) || fail "no array_job in the answer"
merge=$(json_field submit.json merge_job) || fail "no merge_job in the answer"
grep -q -- '--array=0-3$' cluster/batch.sbatch || fail "batch.sbatch has no --array=0-3"
grep -q -- '--task "$SLURM_ARRAY_TASK_ID" --tasks 4$' cluster/batch.sbatch ||
  fail "batch.sbatch's task runs no share"
dependency=$(scontrol show job "$merge" -o | grep -o 'Dependency=[^ ]*')
echo "summary job $merge: $dependency"
case "$dependency" in
"Dependency=afterany:${array}_*"* | "Dependency=afterany:${array}("*) ;;
*) fail "the summary job is not chained after the array $array ($dependency)" ;;
esac
wait_for_job "$array" 600
wait_for_job "$merge" 120
[ -s cluster/batch.json ] || fail "the summary job wrote no batch.json (log: $(cat cluster/slurm-merge-*.out))"
[ -s cluster/batch.csv ] || fail "the summary job wrote no batch.csv"
[ "$(count_status cluster/batch.json ok)" = 40 ] || {
  cat cluster/batch.json
  fail "not all 40 assets are ok in the cluster's batch.json"
}
for task in 0 1 2 3; do
  ls cluster/slurm-"${array}_$task".out >/dev/null || fail "no log of array task $task"
done

echo "== the same inputs with --jobs 2 on this machine"
"$animate3d" batch in -o local --jobs 2 >local.txt || fail "batch --jobs 2 exited with $?"
"$same_batch" cluster/batch.json local/batch.json ||
  fail "the cluster's batch.json differs from the --jobs 2 run's"

echo "== task 0 cancelled halfway, then submitted again"
# Task 0's share, from the plan alone (no --submit writes assets.txt and submits nothing); its
# fifth asset hangs in this submission (the batch's test hook, passed on by sbatch), so the task
# is still running when the cancel comes however fast the others rig. The resubmission runs
# without the hook.
"$animate3d" batch in -o plan --slurm --tasks 4 >/dev/null || fail "batch --slurm (no --submit) exited with $?"
share=($(share_of plan 0))
[ ${#share[@]} = 10 ] || fail "task 0 has ${#share[@]} assets, not 10"
ANIMATE3D_TEST_FAULT="hang:${share[4]}" "$animate3d" batch in -o cancel --slurm --tasks 4 \
  --submit --json >submit2.json || fail "the second batch --slurm --submit exited with $?"
array=$(json_field submit2.json array_job)
merge=$(json_field submit2.json merge_job)
for _ in $(seq 600); do [ -s cancel/assets.txt ] && break; sleep 0.1; done
[ "$(share_of cancel 0 | tr '\n' ' ')" = "${share[*]} " ] || fail "task 0's share differs from the plan's"
done_count=0
start=$SECONDS
while [ "$done_count" -lt 3 ]; do
  [ $((SECONDS - start)) -lt 300 ] || fail "task 0 did not finish 3 assets in 300 s"
  done_count=0
  for name in "${share[@]}"; do [ -s "cancel/$name/report.json" ] && done_count=$((done_count + 1)); done
  sleep 0.05
done
scancel "${array}_0" || fail "scancel ${array}_0 failed"
wait_for_job "${array}_0" 60
# Done means a report that says ok: an asset stopped by the cancel may have none, or (were the
# batch to outlive its child by a moment) a failed one, and is done again either way.
report_ok() {
  python3 -c 'import json,sys; sys.exit(json.load(open(sys.argv[1])).get("status") != "ok")' "$1" 2>/dev/null
}
done_before=()
for name in "${share[@]}"; do report_ok "cancel/$name/report.json" && done_before+=("$name"); done
echo "task 0 cancelled with ${#done_before[@]} of its 10 assets done"
[ ${#done_before[@]} -lt 10 ] || fail "task 0 finished its share before scancel reached it"
for name in "${done_before[@]}"; do
  sha256sum "cancel/$name/report.json"
done >reports-before.txt
wait_for_job "$array" 600
wait_for_job "$merge" 120
missing=$((10 - ${#done_before[@]}))
[ "$(count_status cancel/batch.json failed)" = "$missing" ] || {
  cat cancel/batch.json
  fail "the summary after the cancel does not mark task 0's $missing unfinished assets failed"
}

again=$(sbatch --parsable --array=0 cancel/batch.sbatch) || fail "resubmitting task 0 failed"
again=${again%%;*}
merge=$(sbatch --parsable --dependency=afterany:"$again" cancel/merge.sbatch) ||
  fail "resubmitting the summary failed"
merge=${merge%%;*}
wait_for_job "$again" 600
wait_for_job "$merge" 120
log="cancel/slurm-${again}_0.out"
[ -s "$log" ] || fail "no log of the resubmitted task ($log)"
cat "$log"
grep -Eq "(^| )${#done_before[@]} skipped" "$log" ||
  fail "the resubmitted task did not skip the ${#done_before[@]} assets it had done"
sha256sum --quiet -c reports-before.txt || fail "a report done before the cancel was rewritten"
"$same_batch" cancel/batch.json local/batch.json ||
  fail "after the resubmitted task, batch.json differs from the --jobs 2 run's"
echo "slurm_batch_check: passed"
