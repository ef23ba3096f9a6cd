#!/bin/sh
# run_under_xvfb.sh OUTPUT_DIR PROGRAM [ARGS...]: runs a GUI program on a virtual display with
# software OpenGL and private config and data directories, then prints its exit code (tests match it).
# The code is the program's own: xvfb-run can fail afterwards while removing its temporary
# directory (exit 5) when several runs share the machine, and that says nothing about the test.
set -u
out="$1"; shift
mkdir -p "$out/config"
code_file=$(mktemp "$out/exit-code.XXXXXX")
XDG_CONFIG_HOME="$out/config" XDG_DATA_HOME="$out/data" LIBGL_ALWAYS_SOFTWARE=1 \
  A3D_CODE_FILE="$code_file" xvfb-run -a -s "-screen 0 1920x1200x24" \
  sh -c '"$@"; echo $? > "$A3D_CODE_FILE"' run "$@" 2>&1
status=$?
code=$(cat "$code_file" 2>/dev/null)
rm -f "$code_file"
[ -n "$code" ] || code=$status  # the program never ran: xvfb-run's own failure
echo "exit code $code"
exit "$code"
