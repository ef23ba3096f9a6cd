#!/bin/sh
# batch_throughput.sh ANIMATE3D [ASSETS] [JOBS]: assets a minute for a batch of ASSETS
# (default 200) meshes, `animate3d batch --jobs JOBS` (default 2) against a shell loop over
# `animate3d rig` (one process a mesh, the pipeline on every core, as a user would script it
# before batch existed). The assets are the shared CGAL meshes the rig handles in well under
# a second (eight, femur, hand, knot, cow, dino, camel, elephant), copied round-robin under
# distinct names. The batch writes more per asset (a project package and a report) than the
# loop (.skel and .weights). Prints both rates and their ratio; exit 1 if any asset failed.
set -eu
program=$(realpath "$1"); assets="${2:-200}"; jobs="${3:-2}"
data="$(dirname "$program")/../test-data/meshes"
[ -d "$data" ] || data="${ANIMATE3D_TEST_DATA_DIR:?set ANIMATE3D_TEST_DATA_DIR}/meshes"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir "$scratch/in"
set -- eight femur hand knot cow dino camel elephant
i=0
while [ "$i" -lt "$assets" ]; do
  for mesh in "$@"; do
    [ "$i" -lt "$assets" ] || break
    cp "$data/$mesh.off" "$scratch/in/$(printf '%s-%03d' "$mesh" "$i").off"
    i=$((i + 1))
  done
done
# Wall, user and system seconds of each (/usr/bin/time); the CPU time is the less noisy
# figure on a shared machine.
/usr/bin/time -f '%e %U %S' -o "$scratch/loop.time" sh -c '
  for mesh in "$1"/in/*.off; do "$2" rig "$mesh" --out "$1/loop" >/dev/null || exit 1; done' \
  sh "$scratch" "$program"
/usr/bin/time -f '%e %U %S' -o "$scratch/batch.time" \
  "$program" batch "$scratch/in" -o "$scratch/batch" --jobs "$jobs" >/dev/null
ok=$(python3 -c 'import json, sys; c = json.load(open(sys.argv[1]))["counts"]; print(c["ok"])' "$scratch/batch/batch.json")
[ "$ok" -eq "$assets" ] || { echo "only $ok of $assets assets ok"; exit 1; }
read -r loop loop_user loop_sys <"$scratch/loop.time"
read -r batch batch_user batch_sys <"$scratch/batch.time"
awk -v n="$assets" -v l="$loop" -v lu="$loop_user" -v ls="$loop_sys" -v b="$batch" \
  -v bu="$batch_user" -v bs="$batch_sys" -v j="$jobs" -v cores="$(nproc)" \
  -v load="$(cut -d' ' -f1-3 /proc/loadavg)" \
  'BEGIN { printf "%d assets on %d cores: shell loop over rig %.1f s (%.0f assets/min, CPU %.1f s user %.1f s system); batch --jobs %d %.1f s (%.0f assets/min, CPU %.1f s user %.1f s system): %.2fx (load average %s)\n", n, cores, l, 60 * n / l, lu, ls, j, b, 60 * n / b, bu, bs, l / b, load }'
