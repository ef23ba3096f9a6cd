#!/bin/sh
# file_rig_check.sh OUT_DIR ANIMATE3D VALIDATE_JS MODEL JOINTS CLIPS
#
# A file's own rig through the command line and real clients: `project new MODEL --file-rig`,
# `export` to .glb and .gltf, the Khronos glTF-Validator on both (no errors, no warnings), then
# Blender's importer on the .glb: one bone per joint (JOINTS) and an action per clip (CLIPS).
# A missing node or blender fails the test: CI installs both.
set -eu
out="$1"; animate3d="$2"; validate="$3"; model="$4"; joints="$5"; clips="$6"
name=$(basename "$model"); name="${name%.*}"
dir="$out/$name"
rm -rf "$dir"; mkdir -p "$dir"
"$animate3d" project new "$model" --file-rig -o "$dir/$name.a3dproj" > /dev/null
"$animate3d" export "$dir/$name.a3dproj" -o "$dir/$name.glb" > /dev/null
"$animate3d" export "$dir/$name.a3dproj" -o "$dir/$name.gltf" > /dev/null
command -v node > /dev/null || { echo "node (Debian package nodejs) is missing: run .ci/install-deps"; exit 1; }
node "$validate" "$dir/$name.glb"
node "$validate" "$dir/$name.gltf"
command -v blender > /dev/null || { echo "blender (Debian package blender) is missing: run .ci/install-deps"; exit 1; }
cat > "$dir/check.py" <<'PY'
import sys
import bpy
import numpy
if not hasattr(numpy, "bool"):  # Debian's Blender 3.4 with numpy 1.24
    numpy.bool = bool
glb, joints, clips = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=glb)
armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
bones = sum(len(a.data.bones) for a in armatures)
actions = len(bpy.data.actions)
print("blender: %d bones, %d actions" % (bones, actions))
if bones != int(joints) or actions != int(clips):
    raise SystemExit("file_rig_check: FAILED: expected %s bones and %s actions" % (joints, clips))
PY
if blender -b --factory-startup --python-exit-code 1 --python "$dir/check.py" -- "$dir/$name.glb" \
    "$joints" "$clips" > "$dir/blender.log" 2>&1; then
  grep "^blender:" "$dir/blender.log"
else
  tail -n 20 "$dir/blender.log"
  exit 1
fi
echo "file rig of $name: ok"
