#!/bin/sh
# run_under_xvfb.sh OUTPUT_DIR PROGRAM [ARGS...]: runs a GUI program on a virtual display with
# software OpenGL, then prints its exit code (tests match it).
# Each run gets config and data directories of its own, made fresh and removed afterwards, so no
# test sees the settings, recent files or recovery packages another left. A test that needs a
# state (a hand-written settings.json, a recovery package) makes it in a folder with config/ and
# data/ and names that folder in A3D_GUI_STATE; that folder is used as it is and kept.
# The code is the program's own: xvfb-run can fail afterwards while removing its temporary
# directory (exit 5) when several runs share the machine, and that says nothing about the test.
set -u
out="$1"; shift
mkdir -p "$out"
if [ -n "${A3D_GUI_STATE:-}" ]; then
  state=$A3D_GUI_STATE
  fresh=
else
  state=$(mktemp -d "$out/gui-state.XXXXXX")
  fresh=$state
fi
mkdir -p "$state/config" "$state/data"
code_file=$(mktemp "$out/exit-code.XXXXXX")
XDG_CONFIG_HOME="$state/config" XDG_DATA_HOME="$state/data" LIBGL_ALWAYS_SOFTWARE=1 \
  A3D_CODE_FILE="$code_file" xvfb-run -a -s "-screen 0 1920x1200x24" \
  sh -c '"$@"; echo $? > "$A3D_CODE_FILE"' run "$@" 2>&1
status=$?
code=$(cat "$code_file" 2>/dev/null)
rm -f "$code_file"
[ -n "$fresh" ] && rm -rf "$fresh"
[ -n "$code" ] || code=$status  # the program never ran: xvfb-run's own failure
echo "exit code $code"
exit "$code"
