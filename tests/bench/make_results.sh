#!/bin/sh
# Regenerates docs/results.md and its pictures (docs/images/results/) from one run:
# bench_results for the tables and the comparison graphs, then the application itself for
# the pictures (our skeleton, the multiresolution Reeb graph and CGAL's skeleton over the
# see-through mesh, from one camera), tiled side by side. Run it as `make results`.
set -eu

root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD_DIR:-$root/build}
meshes=${MESHES_DIR:-$build/test-data/meshes}
work=$build/results
images=$root/docs/images/results
. "$root/tests/bench/pictures.sh"

# Every shared mesh the build gathers (tests/test_data.cmake) must be there: a missing one
# would leave a hole in every table of docs/results.md, so stop before writing anything.
expected=$(sed -n '/^set(a3d_test_meshes/,/)/p' "$root/tests/test_data.cmake" |
  tr ' ()' '\n\n\n' | grep -E '\.(off|obj)$')
[ -n "$expected" ] || { echo "make_results.sh: no mesh list in tests/test_data.cmake" >&2; exit 1; }
for name in $expected; do
  if [ ! -f "$meshes/$name" ]; then
    echo "make_results.sh: $meshes/$name is missing (configure the build to gather the test data, or set MESHES_DIR); docs/results.md left as it was" >&2
    exit 1
  fi
done

rm -rf "$work"
mkdir -p "$work/graphs" "$work/shots" "$images"

"$build/bin/bench_results" --meshes "$meshes" --graphs "$work/graphs" > "$work/tables.md"
[ -s "$work/tables.md" ] || { echo "make_results.sh: bench_results wrote no tables" >&2; exit 1; }

# One X server for every screenshot.
shoot_header "$work/config" 1400x900 > "$work/shoot.sh"
cat >> "$work/shoot.sh" <<SHOOT
for mesh in "$meshes"/*.off "$meshes"/*.obj; do
  [ -f "\$mesh" ] || continue
  stem=\$(basename "\$mesh"); stem=\${stem%.*}
  shoot "\$mesh" --rig --overlay control,xray --screenshot "$work/shots/\$stem.ours.png"
  shoot "\$mesh" --graph "$work/graphs/\$stem.mrg.obj" --overlay graph,xray --screenshot "$work/shots/\$stem.mrg.png"
  if [ -f "$work/graphs/\$stem.cgal.obj" ]; then
    shoot "\$mesh" --graph "$work/graphs/\$stem.cgal.obj" --overlay graph,xray --screenshot "$work/shots/\$stem.cgal.png"
  else
    shoot "\$mesh" --overlay xray --screenshot "$work/shots/\$stem.cgal.png"
  fi
  "$build/bin/bench_results" --tile "$images/\$stem.png" "$work/shots/\$stem.ours.png" \
    "$work/shots/\$stem.mrg.png" "$work/shots/\$stem.cgal.png"
done
SHOOT
run_shots "$work/shoot.sh"

BUILD_DIR="$build" "$root/tests/bench/make_artist_pictures.sh" > /dev/null

machine="$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), $(nproc) hardware threads, $(. /etc/os-release && echo "$PRETTY_NAME"), $(date -u +%Y-%m-%d)"
{
  sed -n '1,/@TABLES@/p' "$root/tests/bench/results_template.md" | sed '$d' | sed "s|@MACHINE@|$machine|"
  cat "$work/tables.md"
  sed -n '/@TABLES@/,/@PICTURES@/p' "$root/tests/bench/results_template.md" | sed '1d;$d'
  for mesh in "$meshes"/*.off "$meshes"/*.obj; do
    [ -f "$mesh" ] || continue
    name=$(basename "$mesh"); stem=${name%.*}
    printf '### %s\n\n![%s: ours, MRG, CGAL](images/results/%s.png)\n\n' "$name" "$name" "$stem"
  done
  sed -n '/@PICTURES@/,/@ARTIST@/p' "$root/tests/bench/results_template.md" | sed '1d;$d'
  sed -n '/^### As imported/,/^### With/p' "$build/artist/tables.md" | sed '1,2d;$d'
  sed -n '/@ARTIST@/,/@ARTIST_PICTURES@/p' "$root/tests/bench/results_template.md" | sed '1d;$d'
  for picture in "$root"/docs/images/artist/*.png; do
    stem=$(basename "$picture" .png)
    printf '![%s: ours (left), the artist'"'"'s (right)](images/artist/%s.png)\n\n' "$stem" "$stem"
  done
  sed -n '/@ARTIST_PICTURES@/,$p' "$root/tests/bench/results_template.md" | sed '1d'
} > "$work/results.md"
# Whole or not at all: a run stopped halfway leaves the old docs/results.md.
cp "$work/results.md" "$root/docs/results.md.new"
mv -f "$root/docs/results.md.new" "$root/docs/results.md"
echo "wrote $root/docs/results.md and $images/"
