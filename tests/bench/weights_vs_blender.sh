#!/bin/sh
# Skin weights against Blender's bone heat, same run (docs/benchmarks.md, "Skin weights against
# Blender's bone heat"): ours is the weights stage alone with its own voxelization
# (bench_weights: the skeleton made first, untimed), Blender's is "With Automatic Weights"
# (blender_bone_heat.py: parent_set ARMATURE_AUTO alone) on an armature built from our .skel,
# on the same surface vertex for vertex. Both on one core (taskset -c CORE), both single-threaded,
# median of RUNS. Prints a Markdown table: wall and CPU time per side, their ratios, and the
# vertices each leaves unweighted.
#
#   tests/bench/weights_vs_blender.sh BUILD_DIR [RUNS] [CORE] [FILE...]
#
# Without FILE: every mesh of the test data and every assimp-testmodels character (what
# bench_weights runs by default).
set -eu
build=${1:?usage: weights_vs_blender.sh BUILD_DIR [RUNS] [CORE] [FILE...]}
runs=${2:-5}
core=${3:-1}
shift $(($# < 3 ? $# : 3))
here=$(cd "$(dirname "$0")" && pwd)
command -v blender >/dev/null || { echo "weights_vs_blender.sh: blender not found" >&2; exit 2; }
[ -x "$build/bin/bench_weights" ] || { echo "weights_vs_blender.sh: no $build/bin/bench_weights" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
taskset -c "$core" "$build/bin/bench_weights" --runs "$runs" --threads 1 --write-dir "$work" "$@" \
  >"$work/ours.txt"
pairs=""
for name in $(awk '/^@weights/ {print $2}' "$work/ours.txt"); do
  pairs="$pairs $work/$name.off $work/$name.skel"
done
# shellcheck disable=SC2086
taskset -c "$core" blender -b --factory-startup --python "$here/blender_bone_heat.py" -- \
  "$runs" $pairs >"$work/blender.log" 2>&1 || true
grep '^blender bone heat:' "$work/blender.log" >"$work/blender.txt" || true
if [ "$(wc -l <"$work/blender.txt")" -ne "$(wc -l <"$work/ours.txt")" ]; then
  echo "weights_vs_blender.sh: Blender stopped early:" >&2
  tail -5 "$work/blender.log" >&2
fi
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"

echo
echo "| mesh | vertices | ours wall ms | ours CPU ms | Blender wall ms | Blender CPU ms | Blender / ours (CPU) | unweighted ours | unweighted Blender |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
# ours:    @weights NAME vertices V joints J median of R: wall W ms cpu C ms unweighted U ...
# blender: blender bone heat: NAME V vertices B bones median of R: wall W ms (..) cpu C ms unweighted U
awk '
  FNR == NR { ow[$2] = $11; oc[$2] = $14; ou[$2] = $17; ov[$2] = $4; order[++n] = $2; next }
  { bw[$4] = $13; bc[$4] = $19; bu[$4] = $22 }
  END {
    for (i = 1; i <= n; ++i) {
      m = order[i]
      ratio = (m in bc && oc[m] > 0) ? sprintf("%.2fx", bc[m] / oc[m]) : "-"
      printf "| %s | %s | %.1f | %.1f | %s | %s | %s | %s | %s |\n", m, ov[m], ow[m], oc[m],
             (m in bw) ? bw[m] : "-", (m in bc) ? bc[m] : "-", ratio, ou[m], (m in bu) ? bu[m] : "-"
    }
  }' "$work/ours.txt" "$work/blender.txt"
