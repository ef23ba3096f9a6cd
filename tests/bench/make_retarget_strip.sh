#!/bin/sh
# make_retarget_strip.sh ANIMATE3D MESH CAPTURE.bvh OUT.png [FRAMES]: the picture strip of
# docs/algorithm.md ("Motion capture onto our skeletons"): MESH rigged at the defaults, the
# capture retargeted onto it, and at each of FRAMES (default 1,300,600,900) the posed figure
# with the capture's own bones drawn over it in orange, side by side. Needs xvfb-run and ffmpeg.
set -eu
program=$(realpath "$1"); mesh=$(realpath "$2"); capture=$(realpath "$3"); out=$4
frames=${5:-1,300,600,900}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
name=$(basename "$mesh"); stem=${name%.*}
(cd "$scratch" && "$program" rig "$mesh" --out . > /dev/null)
"$program" retarget "$capture" --skel "$scratch/$stem.skel" --mesh "$mesh" -o "$scratch/take.a3d" \
  --graph-out "$scratch" --graph-frames "$frames"
inputs=""
count=0
for frame in $(echo "$frames" | tr ',' ' '); do
  xvfb-run -a -s "-screen 0 1920x1200x24" "$program" open "$mesh" --skel "$scratch/$stem.skel" \
    --weights "$scratch/$stem.weights" --anim "$scratch/take.a3d" --frame "$frame" --pause \
    --graph "$scratch/capture-$frame.obj" --overlay graph --view front --viewport-only \
    --size 1000x900 --screenshot "$scratch/frame-$frame.png" > /dev/null
  inputs="$inputs -i $scratch/frame-$frame.png"
  count=$((count + 1))
done
# shellcheck disable=SC2086
ffmpeg -loglevel error -y $inputs -filter_complex "hstack=inputs=$count,scale=1600:-1" "$out"
echo "$out: $count frames of $(basename "$capture") on $name"
