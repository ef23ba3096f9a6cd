# Checks an Animate3D glTF export the way an animator meets it: imported by Blender's own glTF
# importer, headless, then deformed by Blender's armature modifier.
#
#   blender -b --factory-startup --python-exit-code 1 --python blender_gltf_check.py -- \
#       EXPORT.glb SKEL WEIGHTS REST.obj FIRST LAST FPS FRAME POSED.obj [FRAME POSED.obj ...]
#
# SKEL and WEIGHTS are the rig's files; REST.obj is the mesh at rest and each POSED.obj the
# mesh at that clip frame, both written by `animate3d pose` (in the mesh's coordinates). With
# A3D_EXPORT_UP=z in the environment the export was made with --up z: (x, y, z) became glTF's
# (x, z, -y), which Blender's Y-up to Z-up conversion turns back into (x, y, z).
# Checks: one bone per joint with our names; one vertex group per joint the weights use; at
# most 4 influences per vertex; the action spans the clip's frames; at each FRAME, every
# vertex of Blender's deformed mesh within 0.1% of the bounding-box diagonal of ours. Any
# failure raises, and --python-exit-code 1 makes Blender exit 1.
import os
import sys

import bpy
import mathutils
import numpy

# Debian's Blender 3.4 and numpy 1.24: the importer still uses numpy.bool.
if not hasattr(numpy, "bool"):
    numpy.bool = bool


def fail(message):
    raise SystemExit("blender_gltf_check: FAILED: " + message)


def read_obj_positions(path):
    positions = []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                x, y, z = (float(v) for v in line.split()[1:4])
                positions.append((x, y, z))
    return positions


def read_joint_names(skel):
    names = []
    with open(skel) as f:
        for line in f:
            fields = line.split()
            if fields and fields[0] == "joint":
                names.append(fields[2])
    return names


def read_weights(weights):
    """Each vertex's weights above 0 as a dict of joint name to weight, from a .weights file."""
    names, per_vertex = {}, []
    with open(weights) as f:
        for line in f:
            fields = line.split()
            if not fields:
                continue
            if fields[0] == "joint":
                names[int(fields[1])] = fields[2]
            elif fields[0] == "w":
                count = int(fields[2])
                per_vertex.append({names[int(fields[3 + 2 * k])]: float(fields[4 + 2 * k])
                                   for k in range(count) if float(fields[4 + 2 * k]) > 0.0})
    return per_vertex


def read_used_joints(weights):
    return set().union(*read_weights(weights))


def largest_deform_error(mesh_obj, match, ours):
    """The farthest any vertex of Blender's deformed mesh lies from ours[match[vertex]], at the
    scene's current frame."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = mesh_obj.evaluated_get(depsgraph)
    deformed = evaluated.to_mesh()
    matrix = evaluated.matrix_world
    error = 0.0
    for v, index in zip(deformed.vertices, match):
        error = max(error, ((matrix @ v.co) - ours[index]).length)
    evaluated.to_mesh_clear()
    return error


def to_blender(p):  # glTF Y-up (x, y, z) -> Blender Z-up (x, -z, y), as the importer converts
    if os.environ.get("A3D_EXPORT_UP") == "z":
        return mathutils.Vector(p)
    return mathutils.Vector((p[0], -p[2], p[1]))


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    glb, skel, weights, rest_obj = args[0:4]
    first, last, fps = int(args[4]), int(args[5]), float(args[6])
    checks = [(int(args[i]), args[i + 1]) for i in range(7, len(args), 2)]

    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    scene = bpy.context.scene
    scene.render.fps = int(round(fps))
    scene.render.fps_base = scene.render.fps / fps
    bpy.ops.import_scene.gltf(filepath=glb)

    armatures = [o for o in scene.objects if o.type == "ARMATURE"]
    meshes = [o for o in scene.objects if o.type == "MESH"]
    if len(armatures) != 1 or len(meshes) != 1:
        fail(f"expected one armature and one mesh, got {len(armatures)} and {len(meshes)}")
    arm, mesh_obj = armatures[0], meshes[0]

    joints = read_joint_names(skel)
    bones = [b.name for b in arm.data.bones]
    if sorted(bones) != sorted(joints):
        fail(f"bones {sorted(set(bones) ^ set(joints))} differ between Blender and the skeleton")
    print(f"{len(bones)} bones, named as the skeleton's joints")

    used = read_used_joints(weights)
    groups = {g.index: g.name for g in mesh_obj.vertex_groups}
    nonzero = set()
    worst = 0
    for v in mesh_obj.data.vertices:
        influences = [g for g in v.groups if g.weight > 0.0]
        worst = max(worst, len(influences))
        nonzero.update(groups[g.group] for g in influences)
    if worst > 4:
        fail(f"a vertex has {worst} influences")
    if nonzero != used:
        fail(f"vertex groups with weight {sorted(nonzero)} are not the joints used {sorted(used)}")
    if len(set(groups.values())) != len(groups) or not set(groups.values()) <= set(joints):
        fail("vertex groups that are not joints, or twice the same")
    print(f"{len(nonzero)} vertex groups with weight, one per influencing joint; at most {worst} influences")

    if not arm.animation_data or not arm.animation_data.action:
        fail("the armature has no action")
    action = arm.animation_data.action
    start, end = action.frame_range
    if abs(start - 0.0) > 1e-3 or abs(end - (last - first)) > 1e-3:
        fail(f"the action spans {start}..{end}, the clip {last - first + 1} frames")
    print(f"action '{action.name}' spans frames {start:g}..{end:g} (clip frames {first}..{last})")

    ours_rest = [to_blender(p) for p in read_obj_positions(rest_obj)]
    lo = [min(p[i] for p in ours_rest) for i in range(3)]
    hi = [max(p[i] for p in ours_rest) for i in range(3)]
    diagonal = (mathutils.Vector(hi) - mathutils.Vector(lo)).length
    tree = mathutils.kdtree.KDTree(len(ours_rest))
    for i, p in enumerate(ours_rest):
        tree.insert(p, i)
    tree.balance()
    world = mesh_obj.matrix_world
    match = []
    for v in mesh_obj.data.vertices:
        co, index, distance = tree.find(world @ v.co)
        if distance > 1e-5 * diagonal:
            fail(f"Blender's rest vertex {v.index} is {distance} from every vertex of ours")
        match.append(index)

    for frame, posed_obj in checks:
        ours = [to_blender(p) for p in read_obj_positions(posed_obj)]
        scene.frame_set(frame - first)
        error = largest_deform_error(mesh_obj, match, ours)
        print(f"frame {frame}: largest difference {error / diagonal:.2e} of the diagonal")
        if error > 1e-3 * diagonal:
            fail(f"frame {frame}: Blender's deformed mesh is {error / diagonal:.2e} of the "
                 f"diagonal from animate3d pose's")
    print("blender_gltf_check: OK")


if __name__ == "__main__":  # blender --python runs it as __main__; blender_fbx_check imports it
    main()
