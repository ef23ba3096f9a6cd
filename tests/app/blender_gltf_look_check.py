# Checks that an Animate3D glTF export keeps the source's look as Blender's own glTF importer
# sees it, headless:
#
#   blender -b --factory-startup --python-exit-code 1 --python blender_gltf_look_check.py -- \
#       [--same-actions] SOURCE.gltf|.glb EXPORT.glb|.gltf [EXPORT ...]
#
# SOURCE is the file the export was made from (a glTF too, read by the same importer). For each
# EXPORT: the same number of mesh objects as the source, with the same object (node) and mesh
# names; per mesh the same number of UV maps and colour attributes; every image a material of
# the export uses found (its pixels loaded, packed in the file, or its file on disk), and as
# many such images as the source has; with --same-actions, as many actions (clips) as the
# source, each with its name. Any failure raises, and --python-exit-code 1 makes
# Blender exit 1.
import os
import sys

import bpy
import numpy

# Debian's Blender 3.4 and numpy 1.24: the importer still uses numpy.bool.
if not hasattr(numpy, "bool"):
    numpy.bool = bool


def fail(message):
    raise SystemExit("blender_gltf_look_check: FAILED: " + message)


def colour_layers(mesh):
    if hasattr(mesh, "color_attributes"):
        return len(mesh.color_attributes)
    return len(mesh.vertex_colors)


def image_found(image):
    if image.packed_file is not None:
        return True
    if image.filepath and os.path.exists(bpy.path.abspath(image.filepath)):
        return True
    return image.has_data and image.size[0] > 0


def look_of(path):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=path)
    meshes = {}
    images = {}
    for obj in bpy.context.scene.objects:
        if obj.type != "MESH":
            continue
        mesh = obj.data
        meshes[obj.name] = (mesh.name, len(mesh.uv_layers), colour_layers(mesh))
        for slot in obj.material_slots:
            if slot.material is None or not slot.material.use_nodes:
                continue
            for node in slot.material.node_tree.nodes:
                if node.type == "TEX_IMAGE" and node.image is not None:
                    images[node.image.name] = image_found(node.image)
    actions = sorted(action.name for action in bpy.data.actions)
    return meshes, images, actions


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    same_actions = "--same-actions" in args
    args = [arg for arg in args if arg != "--same-actions"]
    if len(args) < 2:
        fail("usage: -- [--same-actions] SOURCE EXPORT [EXPORT ...]")
    source_meshes, source_images, source_actions = look_of(args[0])
    print(f"{args[0]}: {len(source_meshes)} meshes {sorted(source_meshes.items())}, "
          f"{len(source_images)} images")
    for path in args[1:]:
        meshes, images, actions = look_of(path)
        print(f"{path}: {len(meshes)} meshes {sorted(meshes.items())}, images {images}")
        if len(meshes) != len(source_meshes):
            fail(f"{path}: {len(meshes)} meshes, the source has {len(source_meshes)}")
        for name, (mesh_name, uv_maps, colours) in source_meshes.items():
            if name not in meshes:
                fail(f"{path}: no object '{name}' (it has {sorted(meshes)})")
            got = meshes[name]
            if got[0] != mesh_name:
                fail(f"{path}: object '{name}' holds mesh '{got[0]}', the source's '{mesh_name}'")
            if got[1] != uv_maps:
                fail(f"{path}: mesh '{mesh_name}' has {got[1]} UV maps, the source {uv_maps}")
            if got[2] != colours:
                fail(f"{path}: mesh '{mesh_name}' has {got[2]} colour attributes, the source {colours}")
        if len(images) != len(source_images):
            fail(f"{path}: its materials use {len(images)} images, the source's {len(source_images)}")
        if same_actions:
            print(f"{path}: actions {actions}, the source's {source_actions}")
            if not source_actions or len(actions) != len(source_actions):
                fail(f"{path}: {len(actions)} actions {actions}, the source has "
                     f"{len(source_actions)} {source_actions}")
        missing = [name for name, found in images.items() if not found]
        if missing:
            fail(f"{path}: images not found: {missing}")
    print("look kept: ok")


main()
