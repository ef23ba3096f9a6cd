# What Blender makes of a rigged, animated character file: the checks of blender_gltf_check.py
# (one bone per joint with our names, vertex groups, at most four influences, an action
# spanning the clip, the armature deform against `animate3d pose`), run as a report rather
# than stopping at the first failure, for any file Blender imports (.fbx through
# import_scene.fbx, .glb/.gltf through import_scene.gltf, each at its defaults). It also
# compares the bone heads with our joints and every vertex's weights with ours.
#
#   blender -b --factory-startup --python-exit-code 1 --python blender_fbx_check.py -- \
#       FILE SKEL WEIGHTS REST.obj FIRST LAST FPS FRAME POSED.obj [FRAME POSED.obj ...]
#
# The files are those of blender_gltf_check.py. Our mesh coordinates are matched to Blender's
# by the Y-up to Z-up turn both importers apply ((x, y, z) -> (x, -z, y)) or none, and one
# uniform scale (an FBX file's unit), whichever puts Blender's rest vertices on ours; every
# distance is then reported as a fraction of the bounding-box diagonal. Clip frame F is looked
# at in Blender at the frame its time gives (action start + (F - FIRST) * scene fps / FPS)
# and, when the action's length differs from the clip's, also at the frame the action's span
# gives (start + (F - FIRST) * action length / clip length), which tells a wrong time scale
# from a wrong pose. Prints one line per check and ends with "blender_fbx_check: OK" or
# "blender_fbx_check: FAILED: ..." (exit code 1 with --python-exit-code 1).
import os
import sys

import bpy
import mathutils

sys.dont_write_bytecode = True  # no __pycache__ left in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_gltf_check as gltf_check  # noqa: E402  (numpy.bool for the glTF importer too)

TOLERANCE = 1e-3  # of the bounding-box diagonal, as for the glTF export


def read_joints(skel):
    joints = []
    with open(skel) as f:
        for line in f:
            fields = line.split()
            if fields and fields[0] == "joint":
                joints.append((fields[2], tuple(float(v) for v in fields[4:7])))
    return joints


MAPPINGS = {
    "Y-up to Z-up (x, -z, y)": lambda p: mathutils.Vector((p[0], -p[2], p[1])),
    "unchanged": lambda p: mathutils.Vector(p),
}


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    path, skel, weights, rest_obj = args[0:4]
    first, last, fps = int(args[4]), int(args[5]), float(args[6])
    checks = [(int(args[i]), args[i + 1]) for i in range(7, len(args), 2)]
    failures = []

    def check(ok, what):
        print(("  ok    " if ok else "  FAIL  ") + what)
        if not ok:
            failures.append(what)

    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    scene = bpy.context.scene
    scene.render.fps = int(round(fps))
    scene.render.fps_base = scene.render.fps / fps
    print(f"{os.path.basename(path)}:")
    try:
        if path.lower().endswith(".fbx"):
            result = bpy.ops.import_scene.fbx(filepath=path)
        else:
            result = bpy.ops.import_scene.gltf(filepath=path)
    except Exception as error:  # the importer's own exception: the file is not read
        check(False, f"import raised {type(error).__name__}: {error}")
        raise SystemExit("blender_fbx_check: FAILED: " + "; ".join(failures))
    check(result == {"FINISHED"}, f"import returned {sorted(result)}")
    scene_fps = scene.render.fps / scene.render.fps_base
    kinds = {}
    for o in scene.objects:
        kinds[o.type] = kinds.get(o.type, 0) + 1
    print(f"  objects: {kinds}; scene {scene_fps:g} fps")

    armatures = [o for o in scene.objects if o.type == "ARMATURE"]
    meshes = [o for o in scene.objects if o.type == "MESH"]
    check(len(armatures) == 1 and len(meshes) == 1,
          f"{len(armatures)} armature(s) and {len(meshes)} mesh(es) (one of each expected)")
    if not armatures or not meshes:
        raise SystemExit("blender_fbx_check: FAILED: " + "; ".join(failures))
    arm, mesh_obj = armatures[0], meshes[0]

    # The rest pose: Blender's undeformed mesh on ours, which fixes the axes and the scale.
    ours_rest = gltf_check.read_obj_positions(rest_obj)
    world = mesh_obj.matrix_world
    theirs = [world @ v.co for v in mesh_obj.data.vertices]

    def diagonal_of(points):
        lo = [min(p[i] for p in points) for i in range(3)]
        hi = [max(p[i] for p in points) for i in range(3)]
        return (mathutils.Vector(hi) - mathutils.Vector(lo)).length

    scale = diagonal_of(theirs) / diagonal_of(ours_rest)
    best = None
    for name, turn in MAPPINGS.items():
        mapped = [turn(p) * scale for p in ours_rest]
        tree = mathutils.kdtree.KDTree(len(mapped))
        for i, p in enumerate(mapped):
            tree.insert(p, i)
        tree.balance()
        match, worst = [], 0.0
        for q in theirs:
            _, index, distance = tree.find(q)
            match.append(index)
            worst = max(worst, distance)
        if best is None or worst < best[1]:
            best = (name, worst, match, turn)
    mapping, worst, match, turn = best
    diagonal = diagonal_of(ours_rest) * scale
    to_blender = lambda p: turn(p) * scale  # noqa: E731
    print(f"  rest pose: {len(theirs)} vertices (ours {len(ours_rest)}), axes {mapping}, "
          f"scale {scale:g}")
    check(worst <= 1e-5 * diagonal and len(set(match)) == len(ours_rest) == len(theirs),
          f"rest vertices on ours: largest distance {worst / diagonal:.2e} of the diagonal, "
          f"{len(set(match))} of our {len(ours_rest)} vertices matched")

    joints = read_joints(skel)
    bones = {b.name: b for b in arm.data.bones}
    names = [n for n, _ in joints]
    check(sorted(bones) == sorted(names),
          f"{len(bones)} bones for {len(names)} joints"
          + ("" if sorted(bones) == sorted(names) else
             f"; differing names {sorted(set(bones) ^ set(names))[:8]}"))
    heads = [((arm.matrix_world @ bones[n].head_local) - to_blender(p)).length
             for n, p in joints if n in bones]
    if heads:
        check(max(heads) <= 1e-4 * diagonal,
              f"bone heads on our joints: largest distance {max(heads) / diagonal:.2e} of the diagonal")

    ours_weights = gltf_check.read_weights(weights)
    used = set().union(*ours_weights)
    groups = {g.index: g.name for g in mesh_obj.vertex_groups}
    nonzero, most, weight_error = set(), 0, 0.0
    for v, index in zip(mesh_obj.data.vertices, match):
        theirs_w = {groups[g.group]: g.weight for g in v.groups if g.weight > 0.0}
        most = max(most, len(theirs_w))
        nonzero.update(theirs_w)
        ours_w = ours_weights[index] if index < len(ours_weights) else {}
        for joint in set(theirs_w) | set(ours_w):
            weight_error = max(weight_error, abs(theirs_w.get(joint, 0.0) - ours_w.get(joint, 0.0)))
    check(nonzero == used and set(groups.values()) <= set(names),
          f"{len(groups)} vertex groups, {len(nonzero)} with weight; our weights use {len(used)} joints")
    check(most <= 4, f"at most {most} influences per vertex")
    check(weight_error <= 1.0 / 255.0,
          f"weights against ours: largest difference {weight_error:.2e}")

    actions = list(bpy.data.actions)
    action = arm.animation_data.action if arm.animation_data else None
    print(f"  actions: {[a.name for a in actions]}")
    check(action is not None, "the armature has an action" if action else "the armature has no action")
    if action is None:
        raise SystemExit("blender_fbx_check: FAILED: " + "; ".join(failures))
    start, end = action.frame_range
    keys = [k.co[0] for c in action.fcurves for k in c.keyframe_points] or [start]
    clip_length = (last - first) * scene_fps / fps
    print(f"  action '{action.name}': {len(action.fcurves)} curves, {len(keys)} keys, frames "
          f"{min(keys):g}..{max(keys):g} (frame_range {start:g}..{end:g})")
    check(abs((end - start) - clip_length) <= 1e-3,
          f"action length {end - start:g} frames, the clip's {clip_length:g} "
          f"({last - first + 1} frames at {fps:g} fps)")

    for frame, posed_obj in checks:
        ours = [to_blender(p) for p in gltf_check.read_obj_positions(posed_obj)]
        at_time = start + (frame - first) * scene_fps / fps
        candidates = [("at its time", at_time)]
        if abs((end - start) - clip_length) > 1e-3 and last > first:
            candidates.append(("at the action's span",
                               start + (frame - first) * (end - start) / (last - first)))
        for label, blender_frame in candidates:
            whole = int(blender_frame // 1)
            scene.frame_set(whole, subframe=blender_frame - whole)
            error = gltf_check.largest_deform_error(mesh_obj, match, ours)
            check(error <= TOLERANCE * diagonal,
                  f"clip frame {frame} {label} (Blender frame {blender_frame:g}): largest "
                  f"difference from animate3d pose {error / diagonal:.2e} of the diagonal")

    if failures:
        raise SystemExit(f"blender_fbx_check: FAILED: {len(failures)} check(s)")
    print("blender_fbx_check: OK")


main()
