#!/bin/sh
# The table of labels in docs/results.md: every test mesh and rigged game character of the test
# data rigged at the defaults, with the plan its skeleton was labelled with and the limbs found.
#   tests/bench/label_table.sh [ANIMATE3D] > table.md
# ANIMATE3D defaults to build/bin/animate3d; the meshes are the ones the tests gather into
# build/test-data/meshes (CGAL's) and Debian's assimp-testmodels under /usr/share/assimp/models.
set -eu
. "$(dirname "$0")/figure_scripts_env.sh"

echo "| character | plan | confidence | arms | legs | head | tail | toes | extra chains | fingers (left + right) | up axis |"
echo "|---|---|---:|---|---:|---|---|---:|---:|---|---|"
for mesh in "$meshes"/*.off "$models/X/BCN_Epileptic.X" "$models/FBX/animation_with_skeleton.fbx" \
            "$models/Collada/human.zae" "$models/MS3D/Wuson.ms3d" "$models/SMD/WusonSMD.smd" \
            "$models/FBX/spider.fbx"; do
  "$bin" rig "$mesh" --out "$work" --json > "$work/rig.json" 2> /dev/null || {
    echo "| $(basename "$mesh") | failed to rig | | | | | | | | | |"
    continue
  }
  python3 - "$(basename "$mesh")" "$work/rig.json" <<'PY'
import json, sys
name, path = sys.argv[1], sys.argv[2]
rig = json.load(open(path))
joints, labels = rig["joints"], rig["labels"]
def count(label, side=None):
    return sum(1 for j in joints if j["label"] == label and (side is None or j["side"] == side))
def has(label, side):
    return count(label, side) > 0
arms = " + ".join(s for s in ("left", "right") if has("hand", s)) or "none"
# Legs: a biped's or quadruped's feet by side and front/back; a multileg figure's numbered legs.
legs = len({(j["side"], j.get("leg", 0), j["label"]) for j in joints
            if j["label"] in ("foot", "front_foot")})
extras = len({j["parent"] for j in joints if j["label"] == "extra"
              and joints[j["parent"]]["label"] != "extra"})
fingers = {s: len({j["label"] for j in joints if j.get("tip") and j["side"] == s}) for s in ("left", "right")}
up = rig["up_axis"]
print(f"| {name} | {labels['plan']} | {labels['confidence']:.2f} | {arms} | {legs} | "
      f"{'yes' if count('head') else 'no'} | {'yes' if count('tail') else 'no'} | "
      f"{count('toe')} | {extras} | {fingers['left']} + {fingers['right']} | "
      f"{up['axis']} ({up['source']}) |")
PY
done
