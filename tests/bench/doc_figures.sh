#!/bin/sh
# The figures docs/algorithm.md and docs/formats.md quote in their prose, each printed by the
# command that gives it, so a stale figure shows as a difference:
#   tests/bench/doc_figures.sh [ANIMATE3D]
# ANIMATE3D defaults to build/bin/animate3d; the meshes are CGAL's, gathered by the tests into
# build/test-data/meshes, and the captures come from Debian's assimp-testmodels.
set -eu
. "$(dirname "$0")/figure_scripts_env.sh"

# What the pipeline's counts say of a rig: `animate3d rig MESH --json`, key `counts`.
rig_counts() { # MESH [rig options...]
  mesh=$1
  shift
  "$bin" rig "$mesh" --out "$work/rig" --json "$@" | python3 -c '
import json, sys
c = json.load(sys.stdin)["counts"]
print("%d joints, %d end joints, %d loops cut, %d holes capped"
      % (c["joints"], c["end_joints"], c["loops_cut"], c["holes_capped"]))'
}

echo "## Rigs at the defaults (animate3d rig MESH --json: counts)"
for name in elephant elephant-with-holes man; do
  line=$(rig_counts "$meshes/$name.off")
  echo "$name.off: $line"
done
line=$(rig_counts "$meshes/man.off" --fingers off)
echo "man.off --fingers off: $line"

echo
echo "## Shape similarity (animate3d library match MESH --json, a library of elephant, cow, man)"
library="$work/library.sqlite"
for name in elephant cow man; do
  "$bin" library add "$meshes/$name.off" --library "$library" > /dev/null
done
for name in elephant cow man hand; do
  "$bin" library match "$meshes/$name.off" --library "$library" --top 3 --json | python3 -c '
import json, sys
name = sys.argv[1]
ranked = json.load(sys.stdin)["matches"]
print(name + " vs " + ", ".join("%s %.3f" % (m["name"], m["similarity"]) for m in ranked))' "$name"
done

echo
echo "## Retargeting (animate3d retarget MOTION --skel S --mesh MESH --json)"
echo "| motion | onto | undriven | mean / max bone angle |"
echo "|---|---|---|---|"
retarget_row() { # LABEL MOTION MESH [retarget options...]
  label=$1 motion=$2 mesh=$3
  shift 3
  name=$(basename "$mesh")
  name=${name%.*}
  [ -f "$work/$name/$name.skel" ] || "$bin" rig "$mesh" --out "$work/$name" > /dev/null
  "$bin" retarget "$motion" --skel "$work/$name/$name.skel" --mesh "$mesh" \
    -o "$work/take.a3d" --force --json "$@" | python3 -c '
import json, sys
r = json.load(sys.stdin)
undriven = ", ".join("`%s`" % u for u in r.get("undriven", [])) or "none"
print("| %s | %s | %s | %.1f / %.1f |" % (sys.argv[1], sys.argv[2], undriven,
      r["mean_bone_angle_deg"], r["max_bone_angle_deg"]))' "$label" "$(basename "$mesh")"
}
retarget_row 'BCN_Epileptic.X (`Epileptisch`)' "$models/X/BCN_Epileptic.X" "$meshes/man.off"
retarget_row 'BCN_Epileptic.X (`Epileptisch`)' "$models/X/BCN_Epileptic.X" "$meshes/armadillo.off"
retarget_row 'Testwuson.X `--clip Wuson_Run`' "$models/X/Testwuson.X" "$models/MS3D/Wuson.ms3d" --clip Wuson_Run
retarget_row 'Testwuson.X `--clip Wuson_Walk`' "$models/X/Testwuson.X" "$models/MS3D/Wuson.ms3d" --clip Wuson_Walk
retarget_row '01_01.bvh (CMU)' "$models/BVH/01_01.bvh" "$meshes/man.off"
retarget_row '01_01.bvh (CMU)' "$models/BVH/01_01.bvh" "$meshes/armadillo.off"
retarget_row '01_01.bvh (CMU) `--force`' "$models/BVH/01_01.bvh" "$models/MS3D/Wuson.ms3d"
