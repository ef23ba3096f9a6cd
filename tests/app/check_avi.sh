#!/bin/sh
# check_avi.sh FILE.avi CODEC FRAMES RATE WIDTH HEIGHT: the file is an AVI of that codec, frame
# count, frame rate (as ffprobe writes it, e.g. 24/1) and size, and its frames are not all the
# same picture (the animation, or the turntable, moves). Prints what it found; exit 1 if not.
set -eu
file="$1"; codec="$2"; frames="$3"; rate="$4"; width="$5"; height="$6"
fail() { echo "check_avi: $file: $*"; exit 1; }
[ -f "$file" ] || fail "no such file"
format=$(ffprobe -v error -show_entries format=format_name -of default=nw=1:nk=1 "$file")
[ "$format" = avi ] || fail "container is '$format', not avi"
stream=$(ffprobe -v error -count_frames -select_streams v:0 \
  -show_entries stream=codec_name,width,height,r_frame_rate,nb_read_frames \
  -of default=nw=1 "$file")
echo "$stream"
value() { echo "$stream" | sed -n "s/^$1=//p"; }
[ "$(value codec_name)" = "$codec" ] || fail "codec is '$(value codec_name)', not $codec"
[ "$(value width)" = "$width" ] || fail "width is $(value width), not $width"
[ "$(value height)" = "$height" ] || fail "height is $(value height), not $height"
[ "$(value r_frame_rate)" = "$rate" ] || fail "frame rate is $(value r_frame_rate), not $rate"
[ "$(value nb_read_frames)" = "$frames" ] || fail "$(value nb_read_frames) frames, not $frames"
# One checksum per decoded frame: a still picture would give a single distinct one.
distinct=$(ffmpeg -v error -i "$file" -f framemd5 - | grep -v '^#' | awk -F, '{print $6}' | sort -u | wc -l)
[ "$distinct" -gt $((frames / 2)) ] || fail "only $distinct distinct frames of $frames"
echo "check_avi: $file: avi, $codec, $frames frames at $rate, ${width}x$height, $distinct distinct frames"
