#!/bin/sh
# import_vs_assimp.sh ANIMATE3D RUNS FILE...: reading a file as a user meets it, a fresh process
# each time: `animate3d info FILE --json` against assimp's own command-line tool on the same
# file (`assimp info FILE`, Debian's assimp-utils, the same libassimp 5.2 we link), and
# `assimp info FILE --raw` (no post-processing). Each program's bare start-up is timed too
# (`animate3d --version`, `assimp version`: load, link, exit), so reading and starting can be
# told apart. The five commands run in turn, A B C D E A B C D E, so other work on the machine
# weighs on all alike, after one untimed run of each (the file in the page cache, the
# triangle count from our JSON). Output is discarded; the time is wall time from spawn to exit,
# taken by python3 (perf_counter around subprocess.run). Prints a Markdown row per file:
# triangles, the medians of RUNS in ms, and the ratio of `assimp info` to ours. A command that
# exits non-zero shows `failed`.
set -eu
program=$(realpath "$1"); runs="$2"; shift 2
command -v assimp >/dev/null || { echo "import_vs_assimp.sh: needs assimp (Debian: assimp-utils)" >&2; exit 1; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
median() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
# wall_ms CMD...: one run of CMD, output discarded; its wall time in ms, or `failed`.
wall_ms() {
  python3 -c '
import subprocess, sys, time
start = time.perf_counter()
done = subprocess.run(sys.argv[1:], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                      stderr=subprocess.DEVNULL)
ms = (time.perf_counter() - start) * 1000
print("%.3f" % ms if done.returncode == 0 else "failed")' "$@"
}
# cell FILE: the median of FILE's times, or `failed` when any run failed.
cell() { if grep -q failed "$1"; then echo failed; else median <"$1"; fi; }
echo "| file | triangles | animate3d info --json ms | assimp info ms | assimp info --raw ms | assimp info / ours | animate3d --version ms | assimp version ms |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|"
for file in "$@"; do
  file=$(realpath "$file"); name=$(basename "$file")
  triangles=$("$program" info "$file" --json 2>/dev/null | python3 -c 'import json, sys; print(json.load(sys.stdin)["faces"])') || triangles=failed
  assimp info "$file" >/dev/null 2>&1 || true
  assimp info "$file" --raw >/dev/null 2>&1 || true
  for k in ours assimp raw ours_start assimp_start; do : >"$scratch/$k"; done
  for _ in $(seq "$runs"); do
    wall_ms "$program" info "$file" --json >>"$scratch/ours"
    wall_ms assimp info "$file" >>"$scratch/assimp"
    wall_ms assimp info "$file" --raw >>"$scratch/raw"
    wall_ms "$program" --version >>"$scratch/ours_start"
    wall_ms assimp version >>"$scratch/assimp_start"
  done
  ours=$(cell "$scratch/ours"); theirs=$(cell "$scratch/assimp"); raw=$(cell "$scratch/raw")
  ours_start=$(cell "$scratch/ours_start"); assimp_start=$(cell "$scratch/assimp_start")
  case "$ours $theirs" in
    *failed*) ratio=- ;;
    *) ratio=$(awk -v a="$theirs" -v o="$ours" 'BEGIN { printf "%.2fx", a / o }') ;;
  esac
  fmt() { case "$1" in failed) echo failed ;; *) awk -v v="$1" 'BEGIN { printf "%.1f", v }' ;; esac; }
  printf '| %s | %s | %s | %s | %s | %s | %s | %s |\n' "$name" "$triangles" "$(fmt "$ours")" \
    "$(fmt "$theirs")" "$(fmt "$raw")" "$ratio" "$(fmt "$ours_start")" "$(fmt "$assimp_start")"
done
