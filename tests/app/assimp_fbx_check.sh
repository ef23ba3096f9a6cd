#!/bin/sh
# assimp_fbx_check.sh OUT_DIR ANIMATE3D MAKE_TEST_CLIP MESH: does assimp's FBX writer give
# Blender the character we export? MESH is rigged (`animate3d rig`), given make_test_clip's
# 24-frame clip, exported as glTF (`animate3d export`), and that .glb converted by assimp's
# command-line tool (Debian's assimp-utils) to binary FBX (`assimp export X.glb X.fbx`) and to
# ASCII FBX (`-ffbxa`), and the binary FBX once more with the nested-block sentinels that
# assimp 5.2.5 leaves out put back (tests/app/fbx_add_sentinels.py), to see the rest of what
# its writer wrote, and that once more for the clip without scale keys, baked to a key per
# frame. Blender imports each at its importer's defaults and
# tests/app/blender_fbx_check.py reports bones, vertex groups, weights, the action and the
# armature deform at four clip frames against `animate3d pose` (docs/formats.md, "Why glTF
# and not FBX"). Exit code 1 when any file fails a check.
set -eu
out="$1"; animate3d="$2"; make_clip="$3"; mesh="$4"
here=$(dirname "$(realpath "$0")")
name=$(basename "$mesh"); name="${name%.*}"
dir="$out/$name-fbx"
rm -rf "$dir"; mkdir -p "$dir"
"$animate3d" rig "$mesh" --out "$dir" > /dev/null
skel="$dir/$name.skel"; weights="$dir/$name.weights"; clip="$dir/$name-clip.a3d"
"$make_clip" "$skel" "$clip" --frames 24
"$animate3d" export "$mesh" --skel "$skel" --weights "$weights" --anim "$clip" -o "$dir/$name.glb"
assimp export "$dir/$name.glb" "$dir/$name.fbx" > "$dir/assimp-fbx.log" 2>&1
assimp export "$dir/$name.glb" "$dir/$name-ascii.fbx" -ffbxa > "$dir/assimp-fbxa.log" 2>&1
python3 "$here/fbx_add_sentinels.py" "$dir/$name.fbx" "$dir/$name-sentinels.fbx" > /dev/null
fps=$(awk '$1 == "frame_rate" { print $2; exit }' "$clip")
first=$(awk '$1 == "range" { print $2; exit }' "$clip")
last=$(awk '$1 == "range" { print $3; exit }' "$clip")
"$animate3d" pose "$mesh" --skel "$skel" --weights "$weights" -o "$dir/rest.obj" > /dev/null
# pose_frames CLIP STEM: the mesh posed by CLIP at the four frames the checks look at (the
# first, one past the middle, two before the last, the last) as STEMF.obj; prints "F STEMF.obj"
# for each, the checker's arguments.
pose_frames() {
  for frame in "$first" $(( (first + last) / 2 + 1 )) $(( last - 2 )) "$last"; do
    "$animate3d" pose "$mesh" --skel "$skel" --weights "$weights" --anim "$1" --frame "$frame" \
      -o "$2$frame.obj" > /dev/null
    printf ' %s %s' "$frame" "$2$frame.obj"
  done
}
frames=$(pose_frames "$clip" "$dir/frame-")
# The same clip without its scale keys and baked to a key per frame (linear), so that neither
# the dropped scale channel nor the lost step interpolation is in play: the pose as assimp
# wrote it, looked up at the stretched frames.
plain="$dir/$name-plain"
awk 'NF >= 13 && $1 ~ /^[0-9]+$/ { $10 = 1; $11 = 1; $12 = 1 } { print }' "$clip" > "$plain-keys.a3d"
"$animate3d" anim bake "$plain-keys.a3d" -o "$plain.a3d" > /dev/null
"$animate3d" export "$mesh" --skel "$skel" --weights "$weights" --anim "$plain.a3d" -o "$plain.glb" > /dev/null
assimp export "$plain.glb" "$plain-binary.fbx" > "$dir/assimp-plain.log" 2>&1
python3 "$here/fbx_add_sentinels.py" "$plain-binary.fbx" "$plain-sentinels.fbx" > /dev/null
plain_frames=$(pose_frames "$plain.a3d" "$plain-frame-")
status=0
check() {
  log="$1.blender.log"; file="$1"; shift
  # shellcheck disable=SC2086
  blender -b --factory-startup --python-exit-code 1 --python "$here/blender_fbx_check.py" -- \
    "$file" "$skel" "$weights" "$dir/rest.obj" "$first" "$last" "$fps" "$@" \
    > "$log" 2>&1 || status=1
  sed -n '/^[^ ]*\.\(glb\|fbx\): *$/,$p' "$log" | grep -v "^Blender quit\|^$" || cat "$log"
}
for file in "$dir/$name.glb" "$dir/$name.fbx" "$dir/$name-ascii.fbx" "$dir/$name-sentinels.fbx"; do
  # shellcheck disable=SC2086
  check "$file" $frames
done
# shellcheck disable=SC2086
check "$plain-sentinels.fbx" $plain_frames
exit "$status"
