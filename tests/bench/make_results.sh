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
rm -rf "$work"
mkdir -p "$work/graphs" "$work/shots" "$images"

"$build/bin/bench_results" --meshes "$meshes" --graphs "$work/graphs" > "$work/tables.md"

# One X server for every screenshot; the app's settings (recent files) go to the scratch
# folder, not the user's.
cat > "$work/shoot.sh" <<SHOOT
set -eu
export XDG_CONFIG_HOME="$work/config"
shoot() { "$build/bin/animate3d" open "\$@" --viewport-only --size 1400x900 --frames 3 > /dev/null; }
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
if [ -n "${DISPLAY:-}" ]; then sh "$work/shoot.sh"; else xvfb-run -a -s "-screen 0 1600x1000x24" sh "$work/shoot.sh"; fi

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
} > "$root/docs/results.md"
echo "wrote $root/docs/results.md and $images/"
