#!/bin/sh
# window_idle_cpu.sh ANIMATE3D MESH [SECONDS]: opens MESH in the window on a virtual display,
# lets it settle for 5 s, then prints how much CPU the idle window used over SECONDS (default
# 20), as a share of one core, read from /proc/PID/stat (utime + stime, every thread).
# Nothing touches the window meanwhile: this is the window left open while the user is away.
set -eu
program=$(realpath "$1"); mesh=$(realpath "$2"); seconds="${3:-20}"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
XDG_CONFIG_HOME="$scratch/config" XDG_DATA_HOME="$scratch/data" \
  xvfb-run -a -s "-screen 0 1600x1000x24" "$program" open "$mesh" >"$scratch/log" 2>&1 &
runner=$!
pid=""
for _ in $(seq 50); do
  pid=$(pgrep -n -f "^$program open $mesh" || true)
  [ -n "$pid" ] && break
  sleep 0.2
done
[ -n "$pid" ] || { echo "the window did not start"; cat "$scratch/log"; exit 1; }
sleep 5
ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
before=$(ticks "$pid")
sleep "$seconds"
after=$(ticks "$pid")
hz=$(getconf CLK_TCK)
kill "$pid"
wait "$runner" 2>/dev/null || true
awk -v t=$((after - before)) -v hz="$hz" -v s="$seconds" -v load="$(cut -d' ' -f1-3 /proc/loadavg)" \
  'BEGIN { printf "idle window: %.1f%% of one core over %d s (%.2f s of CPU; load average %s)\n", 100 * t / hz / s, s, t / hz, load }'
