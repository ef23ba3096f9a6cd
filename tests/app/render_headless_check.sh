#!/bin/sh
# render_headless_check.sh ANIMATE3D PIXEL_DIFFERENCE RUN_GUI OUT_DIR NAME RENDER_ARGS...:
# `animate3d render RENDER_ARGS` twice into FFV1 (lossless) AVIs: once with DISPLAY unset and
# no X server, where it must draw through EGL, and once under Xvfb, where it must draw through
# GLX. Both are decoded with ffmpeg and compared: the same number of frames and a mean absolute
# pixel difference of at most 2 of 255. Both in software (LIBGL_ALWAYS_SOFTWARE), so a GPU
# that EGL could reach does not make the comparison one of two rasterisers. Prints what it
# found and "exit code N" (0 when it holds) for the test's pattern.
set -u
animate3d="$1"; pixel_difference="$2"; run_gui="$3"; out="$4"; name="$5"; shift 5
fail() { echo "render_headless_check: $name: $*"; echo "exit code 1"; exit 1; }
mkdir -p "$out/config" || fail "cannot make $out"
egl="$out/$name-egl.avi"; glx="$out/$name-glx.avi"
rm -f "$egl" "$glx" "$egl.rgb" "$glx.rgb"

log=$(env -u DISPLAY -u WAYLAND_DISPLAY XDG_CONFIG_HOME="$out/config" XDG_DATA_HOME="$out/data" \
  LIBGL_ALWAYS_SOFTWARE=1 "$animate3d" render "$@" -o "$egl" --codec ffv1 2>&1)
code=$?
echo "without a display: $log"
[ "$code" -eq 0 ] || fail "render without a display: exit code $code"
echo "$log" | grep -q '^render: OpenGL through EGL (' || fail "without a display, the log names no EGL context"

log=$("$run_gui" "$out" "$animate3d" render "$@" -o "$glx" --codec ffv1)
code=$?
echo "under Xvfb: $log"
[ "$code" -eq 0 ] || fail "render under Xvfb: exit code $code"
echo "$log" | grep -q '^render: OpenGL through GLX, ' || fail "under Xvfb, the log names no GLX context"

for file in "$egl" "$glx"; do
  codec=$(ffprobe -v error -select_streams v:0 -show_entries stream=codec_name -of default=nw=1:nk=1 "$file")
  [ "$codec" = ffv1 ] || fail "$file: codec '$codec', not ffv1"
  frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
    -of default=nw=1:nk=1 "$file")
  # Distinct frames: two blank videos would compare equal, and prove nothing.
  distinct=$(ffmpeg -v error -i "$file" -f framemd5 - | grep -v '^#' | awk -F, '{print $6}' | sort -u | wc -l)
  [ "$distinct" -gt $((frames / 2)) ] || fail "$file: only $distinct distinct frames of $frames"
  echo "$file: ffv1, $frames frames, $distinct distinct"
  ffmpeg -v error -i "$file" -f rawvideo -pix_fmt rgb24 -y "$file.rgb" || fail "ffmpeg cannot decode $file"
done
"$pixel_difference" "$egl.rgb" "$glx.rgb" 2
code=$?
rm -f "$egl.rgb" "$glx.rgb"
[ "$code" -eq 0 ] || fail "the frames drawn through EGL and through GLX differ"
echo "exit code 0"
