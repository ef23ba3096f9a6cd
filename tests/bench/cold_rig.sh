#!/bin/sh
# cold_rig.sh ANIMATE3D BENCH_RIG RUNS MESH...: the rig as a user meets it, in a fresh process
# each time: `animate3d rig MESH --json` (allocation, page faults and thread start-up
# included), its timings_ms, against CGAL's mean-curvature skeleton run once in its own process
# (`bench_rig --only-cgal`, which builds the mesh outside its timed region). The two run
# alternately, A B A B, so other work on the machine weighs on both alike. Prints a Markdown
# row per mesh: medians of RUNS of the skeleton stages (voxelize to hierarchy), the weights,
# the total, CGAL (for OFF meshes; `-` for the formats CGAL's reader does not take), and the
# ratio of CGAL to our skeleton stages.
set -eu
program=$(realpath "$1"); bench=$(realpath "$2"); runs="$3"; shift 3
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
median() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
echo "| mesh | faces | skeleton ms | weights ms | total ms | CGAL ms | CGAL / skeleton |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for mesh in "$@"; do
  mesh=$(realpath "$mesh"); name=$(basename "$mesh")
  : >"$scratch/ours"
  : >"$scratch/cgal"
  for _ in $(seq "$runs"); do
    (cd "$scratch" && "$program" rig "$mesh" --json) | python3 -c '
import json, sys
d = json.load(sys.stdin)
t = d["timings_ms"]
skeleton = sum(t[k] for k in ("voxelize", "distance_transform", "thinning", "pruning", "joints", "hierarchy"))
print(skeleton, t["weights"], t["total"], d["mesh"]["faces"] if "mesh" in d and "faces" in d["mesh"] else "-")' >>"$scratch/ours"
    case "$mesh" in
      *.off) "$bench" --only-cgal "$mesh" 2>/dev/null | sed -n 's/^@cgal_ms \([0-9.]*\).*/\1/p' >>"$scratch/cgal" ;;
    esac
  done
  skeleton=$(cut -d' ' -f1 "$scratch/ours" | median)
  weights=$(cut -d' ' -f2 "$scratch/ours" | median)
  total=$(cut -d' ' -f3 "$scratch/ours" | median)
  faces=$(head -1 "$scratch/ours" | cut -d' ' -f4)
  if [ -s "$scratch/cgal" ]; then
    cgal=$(median <"$scratch/cgal")
    ratio=$(awk -v c="$cgal" -v s="$skeleton" 'BEGIN { printf "%.1fx", c / s }')
  else
    cgal=-; ratio=-
  fi
  printf '| %s | %s | %.0f | %.0f | %.0f | %s | %s |\n' "$name" "$faces" "$skeleton" "$weights" "$total" "$cgal" "$ratio"
done
