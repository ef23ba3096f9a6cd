#!/bin/sh
# motion_fbx_check.sh OUT_DIR ANIMATE3D MAKER MESH
# A Mixamo-style FBX without skin, written by Blender (MAKER: blender_mixamo_fbx.py), is a
# motion source: info lists its clip, retarget drives every limb of MESH's rig with it, none
# undriven, a mean bone angle of at most 10 degrees. A missing blender fails the test.
set -eu
dir=$1 animate3d=$2 maker=$3 mesh=$4
command -v blender > /dev/null || { echo "blender (Debian package blender) is missing: run .ci/install-deps"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir"
blender -b --factory-startup --python-exit-code 1 --python "$maker" -- "$dir/noskin.fbx" \
  > "$dir/blender.log" 2>&1 || { cat "$dir/blender.log"; exit 1; }
"$animate3d" info "$dir/noskin.fbx" --json > "$dir/info.json"
grep -q '"frames": 31' "$dir/info.json" || { echo "info lists no 31-frame clip"; cat "$dir/info.json"; exit 1; }
grep -q '"rate": 30' "$dir/info.json" || { echo "info gives no 30 fps rate"; exit 1; }
"$animate3d" rig "$mesh" --no-weights --out "$dir" > /dev/null
skel=$(ls "$dir"/*.skel)
"$animate3d" retarget "$dir/noskin.fbx" --skel "$skel" -o "$dir/clip.a3d" --json > "$dir/retarget.json"
grep -q '"undriven": \[\]' "$dir/retarget.json" || { echo "chains undriven:"; grep -A8 '"undriven"' "$dir/retarget.json"; exit 1; }
mean=$(sed -n 's/.*"mean_bone_angle_deg": \([0-9.e+-]*\).*/\1/p' "$dir/retarget.json")
awk -v m="$mean" 'BEGIN { if (m + 0 > 10) { print "mean bone angle " m " above 10"; exit 1 } print "mean bone angle " m }'
echo "motion from the FBX without skin: ok"
