# The peer figure of docs/benchmarks.md, "BVH": Blender's own BVH parser (io_anim_bvh's
# read_bvh, the file to its node list, before any armature is made) on one file, 3 runs.
#
#   blender -b --factory-startup --python tests/bench/blender_bvh_read.py -- FILE.bvh
import builtins
import sys
import time

import bpy
from io_anim_bvh import import_bvh

# Debian's Blender 3.4 opens the file with mode 'rU', which Python 3.11 refuses.
_open = builtins.open
builtins.open = lambda file, mode="r", *args, **kwargs: _open(file, mode.replace("U", ""), *args, **kwargs)

path = sys.argv[sys.argv.index("--") + 1]
times = []
for run in range(3):
    start = time.perf_counter()
    nodes, frame_time, frames = import_bvh.read_bvh(bpy.context, path)
    times.append((time.perf_counter() - start) * 1000.0)
print("blender read_bvh: %d joints, %d frames, median of 3 runs %.1f ms (%s)"
      % (len(nodes), frames, sorted(times)[1], ", ".join("%.1f" % t for t in times)))
