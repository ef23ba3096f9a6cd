#!/bin/sh
# Our rigs beside the artists' skeletons, one picture per rigged test character of Debian's
# assimp-testmodels, into docs/images/artist/: bench_artist writes the artist skeletons as
# OBJ lines and our rigs as .skel/.weights (its tables go to build/artist/tables.md), then
# the application renders each model twice from one camera (ours over the see-through
# surface | the artist's), and bench_artist --tile joins the two. Run it as `make artist`;
# it needs an X display or xvfb-run.
set -eu

root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD_DIR:-$root/build}
models=${ASSIMP_MODELS_DIR:-/usr/share/assimp/models}
work=$build/artist
images=$root/docs/images/artist
. "$root/tests/bench/pictures.sh"
rm -rf "$work"
mkdir -p "$work/rigs" "$work/shots" "$images"

"$build/bin/bench_artist" --models "$models" --out "$work/rigs" > "$work/tables.md"

# The six models of the issue; the names must match bench_artist's list.
shoot_header "$work/config" 900x900 > "$work/shoot.sh"
cat >> "$work/shoot.sh" <<SHOOT
for model in X/BCN_Epileptic.X FBX/animation_with_skeleton.fbx Collada/human.zae \
             SMD/WusonSMD.smd MS3D/Wuson.ms3d FBX/spider.fbx; do
  mesh="$models/\$model"
  stem=\$(basename "\$model"); stem=\${stem%.*}
  rigs="$work/rigs/\$stem"
  if [ -f "\$rigs.skel" ]; then
    shoot "\$mesh" --skel "\$rigs.skel" --weights "\$rigs.weights" --overlay control,xray \
      --screenshot "$work/shots/\$stem.ours.png"
  else
    shoot "\$mesh" --overlay xray --screenshot "$work/shots/\$stem.ours.png"
  fi
  if [ -f "\$rigs.artist.obj" ]; then
    shoot "\$mesh" --graph "\$rigs.artist.obj" --overlay graph,xray \
      --screenshot "$work/shots/\$stem.artist.png"
  else
    shoot "\$mesh" --overlay xray --screenshot "$work/shots/\$stem.artist.png"
  fi
  "$build/bin/bench_artist" --tile "$images/\$stem.png" "$work/shots/\$stem.ours.png" \
    "$work/shots/\$stem.artist.png"
done
SHOOT
run_shots "$work/shoot.sh"
echo "wrote $images/ and $work/tables.md"
