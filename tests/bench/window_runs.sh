# window_runs.sh, sourced by window_open.sh and window_rig.sh: what both do the same way. Needs
# $scratch (the run's scratch folder) and $runs.

# The median of the numbers on stdin, one a line.
median() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

# window_log PROGRAM MESH SCRIPT: the window opened on MESH under Xvfb, running SCRIPT, with
# settings and data of its own in $scratch; its log on stdout.
window_log() {
  XDG_CONFIG_HOME="$scratch/config" XDG_DATA_HOME="$scratch/data" \
    xvfb-run -a -s "-screen 0 1600x1000x24" "$1" open "$2" --script "$3" 2>&1
}

# has_every_run FILE WHAT: FILE has one line for each of the $runs runs, else it says that a
# window run did not WHAT and the script fails.
has_every_run() {
  [ "$(grep -c . "$1")" -eq "$runs" ] || { echo "a window run did not $2"; exit 1; }
}

# The load average, to print beside every figure.
load_average() { cut -d' ' -f1-3 /proc/loadavg; }
