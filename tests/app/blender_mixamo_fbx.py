# Writes a Mixamo-style FBX "without skin" with Blender's own exporter: an armature of
# mixamorig: bones in T-pose, no mesh, one 31-frame clip at 30 fps (forearms waving, thighs
# swinging, the hips travelling). For tests/app/motion_fbx_check.sh.
# blender -b --factory-startup --python blender_mixamo_fbx.py -- OUT.fbx
import bpy, sys, math
argv = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
arm_data = bpy.data.armatures.new("Armature")
arm = bpy.data.objects.new("Armature", arm_data)
bpy.context.scene.collection.objects.link(arm)
bpy.context.view_layer.objects.active = arm
bpy.ops.object.mode_set(mode='EDIT')
# Blender is Z up; x to the character's left is +x here, facing -y.
bones = [
 ("Hips", None, (0,0,1.0), (0,0,1.1)),
 ("Spine", "Hips", (0,0,1.1), (0,0,1.25)),
 ("Spine1", "Spine", (0,0,1.25), (0,0,1.4)),
 ("Neck", "Spine1", (0,0,1.5), (0,0,1.6)),
 ("Head", "Neck", (0,0,1.6), (0,0,1.8)),
 ("LeftShoulder", "Spine1", (0.05,0,1.45), (0.18,0,1.45)),
 ("LeftArm", "LeftShoulder", (0.18,0,1.45), (0.45,0,1.45)),
 ("LeftForeArm", "LeftArm", (0.45,0,1.45), (0.7,0,1.45)),
 ("LeftHand", "LeftForeArm", (0.7,0,1.45), (0.8,0,1.45)),
 ("RightShoulder", "Spine1", (-0.05,0,1.45), (-0.18,0,1.45)),
 ("RightArm", "RightShoulder", (-0.18,0,1.45), (-0.45,0,1.45)),
 ("RightForeArm", "RightArm", (-0.45,0,1.45), (-0.7,0,1.45)),
 ("RightHand", "RightForeArm", (-0.7,0,1.45), (-0.8,0,1.45)),
 ("LeftUpLeg", "Hips", (0.1,0,0.95), (0.1,0,0.5)),
 ("LeftLeg", "LeftUpLeg", (0.1,0,0.5), (0.1,0,0.08)),
 ("LeftFoot", "LeftLeg", (0.1,0,0.08), (0.1,-0.12,0.02)),
 ("LeftToeBase", "LeftFoot", (0.1,-0.12,0.02), (0.1,-0.2,0.02)),
 ("RightUpLeg", "Hips", (-0.1,0,0.95), (-0.1,0,0.5)),
 ("RightLeg", "RightUpLeg", (-0.1,0,0.5), (-0.1,0,0.08)),
 ("RightFoot", "RightLeg", (-0.1,0,0.08), (-0.1,-0.12,0.02)),
 ("RightToeBase", "RightFoot", (-0.1,-0.12,0.02), (-0.1,-0.2,0.02)),
]
for name, parent, head, tail in bones:
    b = arm_data.edit_bones.new("mixamorig:" + name)
    b.head, b.tail = head, tail
    if parent: b.parent = arm_data.edit_bones["mixamorig:" + parent]
bpy.ops.object.mode_set(mode='POSE')
scene = bpy.context.scene
scene.render.fps = 30
scene.frame_start, scene.frame_end = 1, 31
for f in range(1, 32):
    t = (f - 1) / 30.0
    for side, sign in (("Left", 1), ("Right", -1)):
        p = arm.pose.bones["mixamorig:%sForeArm" % side]
        p.rotation_mode = 'XYZ'; p.rotation_euler = (0, 0, sign * math.radians(60) * math.sin(2 * math.pi * t))
        p.keyframe_insert("rotation_euler", frame=f)
        q = arm.pose.bones["mixamorig:%sUpLeg" % side]
        q.rotation_mode = 'XYZ'; q.rotation_euler = (sign * math.radians(30) * math.sin(2 * math.pi * t), 0, 0)
        q.keyframe_insert("rotation_euler", frame=f)
    h = arm.pose.bones["mixamorig:Hips"]
    h.location = (0, 0.3 * t, 0); h.keyframe_insert("location", frame=f)
bpy.ops.object.mode_set(mode='OBJECT')
bpy.ops.export_scene.fbx(filepath=argv[0], object_types={'ARMATURE'}, add_leaf_bones=True, bake_anim=True)
