#!/bin/sh
# window_rig.sh ANIMATE3D MESH [RUNS] [PACING]: the rig started in the window, as the Pipeline
# panel's Rig button starts it, against the same rig on the command line. Each run of
# `animate3d rig MESH --json` gives timings_ms.total; each run of the window (a script:
# `pacing PACING`, rig, wait, print-log) gives the time from the start to the installed result,
# from the rig's log line. PACING is interactive (the default: the window draws as it does for
# a user) or continuous (every pass, as --screenshot and --script runs draw); `-` leaves the
# line out, for a build that predates it (which drew continuously while a job ran).
# Prints the median of RUNS (default 5) of each and their ratio.
set -eu
program=$(realpath "$1"); mesh=$(realpath "$2"); runs="${3:-5}"; pacing="${4:-interactive}"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
{
  [ "$pacing" = "-" ] || echo "pacing $pacing"
  printf 'idle 5\nrig\nwait\nprint-log\nquit\n'
} >"$scratch/rig.txt"
. "$(dirname "$0")/window_runs.sh"
cd "$scratch"
# Alternately, so that other work on the machine weighs on both alike.
: >cli.txt
: >window.txt
for _ in $(seq "$runs"); do
  "$program" rig "$mesh" --json |
    python3 -c 'import json, sys; print(json.load(sys.stdin)["timings_ms"]["total"])' >>cli.txt
  window_log "$program" "$mesh" rig.txt |
    sed -n 's/.* skeleton points in \([0-9]*\) ms (installed \([0-9]*\) ms after it started).*/\1 \2/p' \
      >>window.txt
done
has_every_run window.txt "report its rig"
cli=$(median <cli.txt)
job=$(cut -d' ' -f1 window.txt | median)
window=$(cut -d' ' -f2 window.txt | median)
awk -v m="$(basename "$mesh")" -v c="$cli" -v j="$job" -v w="$window" -v p="$pacing" \
  -v load="$(load_average)" \
  'BEGIN { printf "%s: command line %.0f ms; window (pacing %s) %.0f ms to installed (the job itself %.0f ms): %.2fx (load average %s)\n", m, c, p, w, j, w / c, load }'
