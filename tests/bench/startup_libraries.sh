#!/bin/sh
# startup_libraries.sh ANIMATE3D CGAL_MESHES ASSIMP_MODELS: the shared libraries each command
# maps, from the dynamic loader's own log (LD_DEBUG=files; a forked child's are counted with
# its parent's), as a Markdown table: how many, and which of the heavy ones (FFmpeg, assimp,
# libcrypto, GLFW/X11/OpenGL/EGL, libpq). `render` runs without a display (EGL), the window
# under xvfb-run.
set -u
program=$(realpath "$1"); meshes=$(realpath "$2"); models=$(realpath "$3")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
heavy="libavformat.so.59 libavcodec.so.59 libavutil.so.57 libswscale.so.6 libassimp.so.5 libcrypto.so.3 libglfw.so.3 libX11.so.6 libGL.so.1 libEGL.so.1 libpq.so.5 libpqxx-6.4.so"
echo "| command | libraries mapped | heavy ones among them |"
echo "|---|---:|---|"
wrapper=""  # what runs the traced command (xvfb-run for the window), itself untraced
row() {
  label="$1"; shift
  rm -f "$scratch"/ld.*
  if ! (cd "$scratch" && $wrapper env LD_DEBUG=files LD_DEBUG_OUTPUT="$scratch/ld" "$@" >/dev/null 2>&1); then
    echo "startup_libraries: $label failed" >&2
    exit 1
  fi
  mapped=$(cat "$scratch"/ld.* | sed -n 's/.*file=\([^ ]*\) .*/\1/p' | sed 's|.*/||' | sort -u)
  found=""
  for library in $heavy; do
    echo "$mapped" | grep -qx "$library" && found="$found $library"
  done
  echo "| \`$label\` | $(echo "$mapped" | wc -l) |${found:- none} |"
}
row "--version" "$program" --version
row "info cow.off" "$program" info "$meshes/cow.off"
row "rig eight.off" "$program" rig "$meshes/eight.off" --out "$scratch/rig"
row "info Wuson.ms3d" "$program" info "$models/MS3D/Wuson.ms3d"
row "batch eight.off" "$program" batch "$meshes/eight.off" -o "$scratch/batch"
row "render eight.off (EGL)" env -u DISPLAY LIBGL_ALWAYS_SOFTWARE=1 "$program" render "$meshes/eight.off" -o "$scratch/eight.avi" --size 64x48 --frames 1:2
wrapper="xvfb-run -a"
row "open eight.off --screenshot (Xvfb)" env LIBGL_ALWAYS_SOFTWARE=1 "$program" open "$meshes/eight.off" --screenshot "$scratch/eight.png" --frames 2 --size 320x240
