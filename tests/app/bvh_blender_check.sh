#!/bin/sh
# bvh_blender_check.sh OUT_DIR ANIMATE3D MAKE_TEST_CLIP CHECKER MESH [SKEL CLIP]
#
# Writes MESH's skeleton posed by a clip as BVH (`animate3d anim export-bvh`) and has Blender's
# BVH importer read it (CHECKER: tests/app/blender_bvh_check.py): the bones and the action's
# frames against the file, and the bone heads at three frames against `animate3d anim joints`.
# Without SKEL CLIP the mesh is rigged with `animate3d rig` and given a 24-frame clip by
# make_test_clip (it turns, moves and scales joints). A missing blender fails the test: CI
# installs it.
set -eu
out="$1"; animate3d="$2"; make_clip="$3"; checker="$4"; mesh="$5"
name=$(basename "$mesh"); name="${name%.*}"
dir="$out/$name-bvh"
rm -rf "$dir"; mkdir -p "$dir"
if [ $# -ge 7 ]; then
  skel="$6"; clip="$7"
else
  "$animate3d" rig "$mesh" --out "$dir" --no-weights > /dev/null
  skel="$dir/$name.skel"; clip="$dir/$name-clip.a3d"
  "$make_clip" "$skel" "$clip" --frames 24
fi
"$animate3d" anim export-bvh "$clip" --skel "$skel" -o "$dir/$name.bvh"
command -v blender > /dev/null || { echo "blender (Debian package blender) is missing: run .ci/install-deps"; exit 1; }
fps=$(awk '$1 == "frame_rate" { print $2; exit }' "$clip")
first=$(awk '$1 == "range" { print $2; exit }' "$clip")
last=$(awk '$1 == "range" { print $3; exit }' "$clip")
checks=""
for frame in "$first" $(( (first + last) / 2 + 1 )) "$last"; do
  "$animate3d" anim joints "$clip" --skel "$skel" --frame "$frame" --json > "$dir/joints-$frame.json"
  checks="$checks $(( frame - first + 1 )) $dir/joints-$frame.json"
done
status=0
# shellcheck disable=SC2086
blender -b --factory-startup --python-exit-code 1 --python "$checker" -- \
  "$dir/$name.bvh" "$fps" $checks > "$dir/blender.log" 2>&1 || status=$?
grep -v "^Read prefs\|^Blender quit\|^$" "$dir/blender.log" || true
exit "$status"
