#!/bin/sh
# window_open.sh ANIMATE3D MESH [RUNS]: opening a mesh in the window against reading it on the
# command line. Each run times `animate3d info MESH` (the whole process: read, report, parts),
# then opens the window under Xvfb with a script that waits a little and prints the log, and
# takes from it the open ("read in N ms": the file read, the halfedge mesh and the report) and
# the first frame with the mesh drawn ("first frame: N ms after start", from the process's
# start to the buffer swap). Prints the median of RUNS (default 5) of each and the ratio of the
# window's open to the command line's.
set -eu
program=$(realpath "$1"); mesh=$(realpath "$2"); runs="${3:-5}"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
printf 'idle 3\nprint-log\nquit\n' >"$scratch/open.txt"
. "$(dirname "$0")/window_runs.sh"
cd "$scratch"
: >cli.txt
: >window.txt
# Alternately, so that other work on the machine weighs on both alike.
for _ in $(seq "$runs"); do
  start=$(date +%s%N)
  "$program" info "$mesh" >/dev/null
  echo $(( ($(date +%s%N) - start) / 1000000 )) >>cli.txt
  window_log "$program" "$mesh" open.txt | tr '\n' ' ' |
    sed -n 's/.* read in \([0-9]*\) ms.*first frame: \([0-9]*\) ms after start.*/\1 \2\n/p' \
      >>window.txt
done
has_every_run window.txt "log its first frame"
cli=$(median <cli.txt)
open=$(cut -d' ' -f1 window.txt | median)
first=$(cut -d' ' -f2 window.txt | median)
awk -v m="$(basename "$mesh")" -v c="$cli" -v o="$open" -v f="$first" \
  -v load="$(load_average)" \
  'BEGIN { printf "%s: command line info %.0f ms; window open %.0f ms (%.2fx), first frame %.0f ms after start (load average %s)\n", m, c, o, o / c, f, load }'
