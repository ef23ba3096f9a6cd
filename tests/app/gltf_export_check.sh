#!/bin/sh
# gltf_export_check.sh validate|blender|look OUT_DIR ANIMATE3D MAKE_TEST_CLIP CHECKER MESH [SKEL WEIGHTS CLIP]
#
# Exports MESH with its rig and a clip and checks the file with a real client:
#   validate  the Khronos glTF-Validator (CHECKER: tests/app/gltf_validate.js, run with node):
#             no errors, no warnings, for the .glb and the .gltf;
#   blender   Blender's importer and armature deform (CHECKER: tests/app/blender_gltf_check.py)
#             against `animate3d pose` at three frames;
#   look      a glTF MESH's look (CHECKER: tests/app/blender_gltf_look_check.py): the .glb and
#             the .gltf (its images beside it) pass the validator with no errors and no
#             warnings, and Blender finds in them the source's meshes, names, UV maps, colour
#             attributes and images. With SKEL WEIGHTS (CLIP made by make_test_clip when not
#             given) the export is rigged; without, MESH goes alone. With --file-rig in place
#             of SKEL, MESH becomes a project with its own rig and clips (`project new
#             --file-rig`), the project is exported, and Blender must also find as many
#             actions in the export as in MESH.
# Without SKEL WEIGHTS CLIP the mesh is rigged with `animate3d rig` and given a 24-frame clip
# by make_test_clip. A missing node or blender fails the test: CI installs both.
set -eu
mode="$1"; out="$2"; animate3d="$3"; make_clip="$4"; checker="$5"; mesh="$6"
name=$(basename "$mesh"); name="${name%.*}"
dir="$out/$name-$mode-up-${A3D_EXPORT_UP:-y}${A3D_EXPORT_TEMPLATE:+-$A3D_EXPORT_TEMPLATE}"
if [ "$mode" = look ]; then
  # Tests of one source as .gltf, as .glb and as a project run side by side: a folder each.
  case "${7:-}" in --file-rig) how=-file-rig ;; "") how="" ;; *) how=-rigged ;; esac
  dir="$out/$(basename "$mesh" | tr . _)-look$how"
  rm -rf "$dir"; mkdir -p "$dir"
  command -v node > /dev/null || { echo "node (Debian package nodejs) is missing: run .ci/install-deps"; exit 1; }
  command -v blender > /dev/null || { echo "blender (Debian package blender) is missing: run .ci/install-deps"; exit 1; }
  rig=""; source="$mesh"; actions=""
  if [ "${7:-}" = --file-rig ]; then
    source="$dir/$name.a3dproj"; actions="--same-actions"
    "$animate3d" project new "$mesh" --file-rig -o "$source"
  elif [ $# -ge 8 ]; then
    clip="${9:-$dir/$name-clip.a3d}"
    [ $# -ge 9 ] || "$make_clip" "$7" "$clip" --frames 24
    rig="--skel $7 --weights $8 --anim $clip"
  fi
  for format in glb gltf; do
    # shellcheck disable=SC2086
    "$animate3d" export "$source" $rig -o "$dir/$name.$format"
    node "$(dirname "$checker")/gltf_validate.js" "$dir/$name.$format"
  done
  status=0
  # shellcheck disable=SC2086
  blender -b --factory-startup --python-exit-code 1 --python "$checker" -- $actions \
    "$mesh" "$dir/$name.glb" "$dir/$name.gltf" > "$dir/blender.log" 2>&1 || status=$?
  grep -v "^Read prefs\|^Blender quit\|^$\|FutureWarning\|hasattr(numpy" "$dir/blender.log" || true
  exit "$status"
fi
rm -rf "$dir"; mkdir -p "$dir"
if [ $# -ge 9 ]; then
  skel="$7"; weights="$8"; clip="$9"
else
  # A3D_EXPORT_TEMPLATE=T rigs with --template T (an engine template's bones and bone roll).
  "$animate3d" rig "$mesh" --out "$dir" ${A3D_EXPORT_TEMPLATE:+--template "$A3D_EXPORT_TEMPLATE"} > /dev/null
  skel="$dir/$name.skel"; weights="$dir/$name.weights"; clip="$dir/$name-clip.a3d"
  "$make_clip" "$skel" "$clip" --frames 24
fi
# A3D_EXPORT_UP=z exports with --up z (the Blender check then expects a Z-up mesh).
"$animate3d" export "$mesh" --skel "$skel" --weights "$weights" --anim "$clip" \
  --up "${A3D_EXPORT_UP:-y}" -o "$dir/$name.glb"
case "$mode" in
  validate)
    command -v node > /dev/null || { echo "node (Debian package nodejs) is missing: run .ci/install-deps"; exit 1; }
    node "$checker" "$dir/$name.glb"
    "$animate3d" export "$mesh" --skel "$skel" --weights "$weights" --anim "$clip" -o "$dir/$name.gltf"
    node "$checker" "$dir/$name.gltf"
    "$animate3d" export "$mesh" -o "$dir/$name-mesh-only.glb"
    node "$checker" "$dir/$name-mesh-only.glb"
    ;;
  blender)
    command -v blender > /dev/null || { echo "blender (Debian package blender) is missing: run .ci/install-deps"; exit 1; }
    fps=$(awk '$1 == "frame_rate" { print $2; exit }' "$clip")
    first=$(awk '$1 == "range" { print $2; exit }' "$clip")
    last=$(awk '$1 == "range" { print $3; exit }' "$clip")
    "$animate3d" pose "$mesh" --skel "$skel" --weights "$weights" -o "$dir/rest.obj" > /dev/null
    frames=""
    for frame in "$first" $(( (first + last) / 2 + 1 )) $(( last - 2 )); do
      "$animate3d" pose "$mesh" --skel "$skel" --weights "$weights" --anim "$clip" --frame "$frame" \
        -o "$dir/frame-$frame.obj" > /dev/null
      frames="$frames $frame $dir/frame-$frame.obj"
    done
    status=0
    # shellcheck disable=SC2086
    blender -b --factory-startup --python-exit-code 1 --python "$checker" -- \
      "$dir/$name.glb" "$skel" "$weights" "$dir/rest.obj" "$first" "$last" "$fps" $frames \
      > "$dir/blender.log" 2>&1 || status=$?
    grep -v "^Read prefs\|^Blender quit\|^$" "$dir/blender.log" || true
    exit "$status"
    ;;
  *) echo "gltf_export_check.sh: mode validate, blender or look, not $mode"; exit 1 ;;
esac
