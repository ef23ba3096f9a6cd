# Checks a BVH file from `animate3d anim export-bvh` the way an animator meets it: imported by
# Blender's own BVH importer, headless.
#
#   blender -b --factory-startup --python-exit-code 1 --python blender_bvh_check.py -- \
#       EXPORT.bvh FPS FRAME JOINTS.json [FRAME JOINTS.json ...]
#
# FRAME counts from 1 (the file's first frame, Blender's frame 1 at the importer's default
# start) and each JOINTS.json is `animate3d anim joints --json` at the matching clip frame.
# Checks: one bone per joint the file names (End Sites are bone tails, not bones), with its
# name; the action spans frames 1 to the file's Frames:; at each FRAME every bone's head within
# 1e-4 of the joints' bounding-box diagonal of where we put the joint. The import keeps the
# file's axes (forward Y, up Z: no conversion). Any failure raises, and --python-exit-code 1
# makes Blender exit 1.
import builtins
import json
import sys

import bpy

# Debian's Blender 3.4 importer opens the file with mode 'rU', which Python 3.11 refuses.
_open = builtins.open


def _open_without_u(file, mode="r", *args, **kwargs):
    return _open(file, mode.replace("U", ""), *args, **kwargs)


builtins.open = _open_without_u


def fail(message):
    raise SystemExit("blender_bvh_check: FAILED: " + message)


def read_file_counts(path):
    """Joint names (ROOT and JOINT lines) and Frames: as the file states them."""
    names, frames = [], None
    with _open(path) as f:
        for line in f:
            words = line.split()
            if not words:
                continue
            if words[0] in ("ROOT", "JOINT"):
                names.append(" ".join(words[1:]))
            elif words[0] == "Frames:":
                frames = int(words[1])
    return names, frames


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    bvh, fps = args[0], float(args[1])
    checks = [(int(args[i]), args[i + 1]) for i in range(2, len(args), 2)]
    names, frames = read_file_counts(bvh)

    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj, do_unlink=True)
    bpy.context.scene.render.fps = int(round(fps))
    result = bpy.ops.import_anim.bvh(filepath=bvh, axis_forward="Y", axis_up="Z",
                                     update_scene_duration=True)
    if "FINISHED" not in result:
        fail("the importer did not finish: %s" % result)
    armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
    if len(armatures) != 1:
        fail("expected one armature, found %d" % len(armatures))
    arm = armatures[0]

    bones = [b.name for b in arm.data.bones]
    if len(bones) != len(names):
        fail("%d bones, the file has %d joints" % (len(bones), len(names)))
    if sorted(bones) != sorted(names):
        fail("bone names %s differ from the file's joints %s" % (sorted(bones), sorted(names)))
    action = arm.animation_data.action if arm.animation_data else None
    if action is None:
        fail("no action")
    first, last = (int(round(v)) for v in action.frame_range)
    if (first, last) != (1, frames):
        fail("the action spans frames %d to %d, the file has %d frames" % (first, last, frames))
    print("blender_bvh_check: %d bones, action frames %d to %d (file: %d joints, %d frames)"
          % (len(bones), first, last, len(names), frames))

    for frame, joints_json in checks:
        with _open(joints_json) as f:
            joints = json.load(f)["joints"]
        ours = {j["name"]: j["position"] for j in joints}
        low = [min(p[a] for p in ours.values()) for a in range(3)]
        high = [max(p[a] for p in ours.values()) for a in range(3)]
        diagonal = sum((high[a] - low[a]) ** 2 for a in range(3)) ** 0.5
        bpy.context.scene.frame_set(frame)
        bpy.context.view_layer.update()
        worst, worst_bone = 0.0, None
        for bone in arm.pose.bones:
            if bone.name not in ours:
                fail("bone %s is not one of our joints" % bone.name)
            head = arm.matrix_world @ bone.head
            error = sum((head[a] - ours[bone.name][a]) ** 2 for a in range(3)) ** 0.5
            if error > worst:
                worst, worst_bone = error, bone.name
        print("blender_bvh_check: frame %d: largest bone head error %.3g (%.3g of the diagonal, %s)"
              % (frame, worst, worst / diagonal, worst_bone))
        if worst > 1e-4 * diagonal:
            fail("frame %d: bone %s is %.3g from our joint (diagonal %.3g)"
                 % (frame, worst_bone, worst, diagonal))
    print("blender_bvh_check: OK")


main()
