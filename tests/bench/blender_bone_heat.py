# The peer of docs/benchmarks.md, "Skin weights against Blender's bone heat": Blender's
# "With Automatic Weights" (bpy.ops.object.parent_set(type='ARMATURE_AUTO'), bone heat) on an
# armature built from our own skeleton, timed alone: the mesh and the armature are made first,
# and each run starts from a mesh with no vertex groups, no modifier and no parent.
#
#   blender -b --factory-startup --python tests/bench/blender_bone_heat.py -- RUNS MESH.off MESH.skel ...
#
# MESH.off and MESH.skel come in pairs, as bench_weights --write-dir writes them (the surface
# our weights are computed for, vertex for vertex, and the skeleton the rig gave it). One bone
# per skeleton edge, from the parent joint to the child, connected to the bone ending at the
# parent, so every bone of ours is one of Blender's. Prints one line per mesh: vertices,
# bones, the median of RUNS runs (wall and the process's CPU time: on a loaded machine the
# second is the steadier) and the vertices left with no weight at all (bone heat leaves
# a vertex unweighted where its solver fails, as on a surface in several pieces).
import sys
import time

import bpy


def read_off(path):
    # Line by line: an OFF may carry colours after each vertex (COFF) or each face.
    with open(path) as f:
        lines = [line.split("#")[0].split() for line in f]
    lines = [fields for fields in lines if fields]
    if not lines or not lines[0][0].endswith("OFF"):
        raise SystemExit("%s: not an OFF file" % path)
    header = lines[0][1:] if len(lines[0]) > 1 else lines[1]
    body = lines[1:] if len(lines[0]) > 1 else lines[2:]
    nv, nf = int(header[0]), int(header[1])
    vertices = [tuple(float(w) for w in fields[:3]) for fields in body[:nv]]
    faces = [tuple(int(w) for w in fields[1:1 + int(fields[0])]) for fields in body[nv:nv + nf]]
    return vertices, faces


def read_skel(path):
    joints = []  # (name, parent, position)
    with open(path) as f:
        for line in f:
            fields = line.split()
            if fields and fields[0] == "joint":
                joints.append((fields[2], int(fields[3]),
                               (float(fields[4]), float(fields[5]), float(fields[6]))))
    if not joints:
        raise SystemExit("%s: no joint records" % path)
    return joints


def build(name, off_path, skel_path):
    vertices, faces = read_off(off_path)
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(vertices, [], faces)
    mesh.validate()
    body = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(body)

    joints = read_skel(skel_path)
    armature = bpy.data.armatures.new(name + "_rig")
    rig = bpy.data.objects.new(name + "_rig", armature)
    bpy.context.scene.collection.objects.link(rig)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    bone_ending_at = {}
    bones = 0
    for index, (joint_name, parent, position) in enumerate(joints):
        if parent < 0:
            continue
        bone = armature.edit_bones.new(joint_name)
        bone.head = joints[parent][2]
        bone.tail = position
        if parent in bone_ending_at:
            bone.parent = armature.edit_bones[bone_ending_at[parent]]
            bone.use_connect = True
        bone_ending_at[index] = bone.name
        bones += 1
    bpy.ops.object.mode_set(mode="OBJECT")
    return body, rig, bones, len(vertices)


def bone_heat(body, rig):
    body.parent = None
    body.modifiers.clear()
    body.vertex_groups.clear()
    bpy.ops.object.select_all(action="DESELECT")
    body.select_set(True)
    rig.select_set(True)
    bpy.context.view_layer.objects.active = rig
    start, cpu_start = time.perf_counter(), time.process_time()
    bpy.ops.object.parent_set(type="ARMATURE_AUTO")
    return ((time.perf_counter() - start) * 1000.0, (time.process_time() - cpu_start) * 1000.0)


def unweighted(body):
    return sum(1 for v in body.data.vertices if not any(g.weight > 0.0 for g in v.groups))


args = sys.argv[sys.argv.index("--") + 1:]
runs = int(args[0])
pairs = args[1:]
if runs < 1 or not pairs or len(pairs) % 2:
    raise SystemExit("usage: blender -b --factory-startup --python blender_bone_heat.py -- "
                     "RUNS MESH.off MESH.skel ...")
for off_path, skel_path in zip(pairs[0::2], pairs[1::2]):
    name = off_path.rsplit("/", 1)[-1].rsplit(".", 1)[0]
    body, rig, bones, vertex_count = build(name, off_path, skel_path)
    measured = [bone_heat(body, rig) for _ in range(runs)]
    wall = sorted(m[0] for m in measured)
    cpu = sorted(m[1] for m in measured)
    print("blender bone heat: %s %d vertices %d bones median of %d: wall %.1f ms (%.1f to %.1f) "
          "cpu %.1f ms unweighted %d" % (name, vertex_count, bones, runs, wall[len(wall) // 2],
                                         wall[0], wall[-1], cpu[len(cpu) // 2], unweighted(body)))
    bpy.data.objects.remove(body)
    bpy.data.objects.remove(rig)
