#!/bin/sh
# render_cancel_check.sh OUT_DIR ANIMATE3D MESH: `render` stopped by Ctrl-C (SIGINT) while it
# records, as a user at a terminal stops it. Prints its stderr, every file left in OUT_DIR
# ("left: NAME") and its exit code; the test wants "render stopped by", exit code 5 and nothing
# left, neither the video nor a temporary.
set -u
out="$1"; animate3d="$2"; mesh="$3"
rm -rf "$out"
mkdir -p "$out/video"
# Without a display (EGL), and far more frames than it can record before the signal comes.
env -u DISPLAY LIBGL_ALWAYS_SOFTWARE=1 "$animate3d" render "$mesh" -o "$out/video/cancelled.avi" \
  --size 64x48 --frames 1:20000 >"$out/stdout" 2>"$out/stderr" &
pid=$!
# The context's line comes just before the first frame: from then on it records.
waited=0
until grep -q "^render: OpenGL" "$out/stderr"; do
  kill -0 "$pid" 2>/dev/null || break
  waited=$((waited + 1))
  [ "$waited" -gt 1200 ] && break
  sleep 0.1
done
sleep 1
kill -INT "$pid"
wait "$pid"
code=$?
cat "$out/stderr"
for file in "$out/video"/*; do
  [ -e "$file" ] && echo "left: $(basename "$file")"
done
echo "exit code $code"
