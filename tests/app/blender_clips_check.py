# Checks that a glTF export holds every clip as Blender meets it: imported by Blender's own
# glTF importer, headless, there is one action per clip, named after it, spanning its frames.
#
#   blender -b --factory-startup --python-exit-code 1 --python blender_clips_check.py -- \
#       EXPORT.glb NAME:FRAMES:RATE [NAME:FRAMES:RATE ...]
#
# NAME is the clip's name (as `animate3d anim list` prints it; may hold spaces, one argument
# each), FRAMES its frame count and RATE its frames per second. Blender 3.4 names the action of
# an animation on the armature "NAME_Armature" and places keys at seconds times the scene's
# frame rate, so a clip spans (FRAMES - 1) / RATE seconds of scene frames. Any failure raises,
# and --python-exit-code 1 makes Blender exit 1.
import sys

import bpy
import numpy

# Debian's Blender 3.4 and numpy 1.24: the importer still uses numpy.bool.
if not hasattr(numpy, "bool"):
    numpy.bool = bool


def fail(message):
    raise SystemExit("blender_clips_check: FAILED: " + message)


args = sys.argv[sys.argv.index("--") + 1:]
if len(args) < 2:
    fail("usage: EXPORT.glb NAME:FRAMES:RATE [NAME:FRAMES:RATE ...]")
export, clips = args[0], []
for arg in args[1:]:
    name, frames, rate = arg.rsplit(":", 2)
    clips.append((name, int(frames), float(rate)))

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=export)
fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
actions = {action.name: action for action in bpy.data.actions}
print("actions:", ", ".join(sorted(actions)))
if len(actions) != len(clips):
    fail("%d actions for %d clips: %s" % (len(actions), len(clips), sorted(actions)))
for name, frames, rate in clips:
    action = actions.get(name + "_Armature") or actions.get(name)
    if action is None:
        fail("no action for the clip '%s' among %s" % (name, sorted(actions)))
    first, last = action.frame_range
    span = (frames - 1) / rate * fps
    if abs((last - first) - span) > 0.01 * max(1.0, span):
        fail("'%s' spans %.3f scene frames, the clip %.3f" % (action.name, last - first, span))
    print("clip '%s': action '%s' over %.2f scene frames" % (name, action.name, last - first))
print("blender_clips_check: %d clips, an action for each: ok" % len(clips))
