# Sourced by make_results.sh and make_artist_pictures.sh, after they set `root` (the source
# tree) and `build`: the screenshots of both run through one helper.

# run_shots SCRIPT: runs the shell script SCRIPT on the X display, or on a virtual one when
# there is none.
run_shots() {
  if [ -n "${DISPLAY:-}" ]; then sh "$1"; else xvfb-run -a -s "-screen 0 1600x1000x24" sh "$1"; fi
}

# shoot_header CONFIG_DIR SIZE: the first lines of a screenshot script: the app's settings
# (recent files) go to CONFIG_DIR, not the user's, and shoot MESH ARGS... takes one picture
# of the 3D view at SIZE.
shoot_header() {
  cat <<HEADER
set -eu
export XDG_CONFIG_HOME="$1"
shoot() { "$build/bin/animate3d" open "\$@" --viewport-only --size $2 --frames 3 > /dev/null; }
HEADER
}
