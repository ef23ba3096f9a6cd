#!/bin/sh
# run_under_xvfb.sh OUTPUT_DIR PROGRAM [ARGS...]: runs a GUI program on a virtual display with
# software OpenGL and private config and data directories, then prints its exit code (tests match it).
set -u
out="$1"; shift
mkdir -p "$out/config"
XDG_CONFIG_HOME="$out/config" XDG_DATA_HOME="$out/data" LIBGL_ALWAYS_SOFTWARE=1 \
  xvfb-run -a -s "-screen 0 1920x1200x24" "$@" 2>&1
code=$?
echo "exit code $code"
exit $code
