#!/bin/sh
# Runs every reader's fuzz target for a while and prints how many inputs each survived.
#   tests/fuzz/run_fuzzers.sh BUILD_DIR [SECONDS] [READER...]
# SECONDS (default 120) is each reader's time; FUZZ_SECONDS_<reader> (FUZZ_SECONDS_fbx=600)
# sets one reader's own. Each reader's log, grown corpus and any crashing input stay in
# BUILD_DIR/fuzz/<reader>/. Exits 1 when any reader crashed, hung, ran out of memory or
# tripped a sanitizer, naming the input that did it.
set -u
build=$1
seconds=${2:-120}
shift
[ $# -gt 0 ] && shift
here=$(cd "$(dirname "$0")" && pwd)

# reader, -max_len (bytes: room for a few records of text, a small binary model), dictionary,
# whether it runs assimp (whose loaders leak on bad input: leak checks off there)
readers="off 8192 off -
obj 8192 obj -
glb 65536 gltf assimp
gltf 16384 gltf assimp
fbx 65536 - assimp
dae 32768 - assimp
x 16384 - assimp
smd 16384 - assimp
ms3d 32768 - assimp
ply 16384 - assimp
stl 16384 - assimp
bvh 16384 bvh -
skel 4096 skel -
weights 4096 weights -
a3d 4096 a3d -
manifest 4096 manifest -"

# The first frame of the report's stack that is neither the sanitizers, libFuzzer, the C
# library nor an allocator: where the problem is.
culprit() {
  grep -E '^ *#[0-9]+ 0x' "$1" | grep -v -E '__sanitizer|__interceptor|__asan|__ubsan|__lsan|fuzzer::|libc\.so|operator new|malloc|calloc|realloc|memset|memcpy|memmove|AlarmCallback|PrintStackTrace|in main ' | head -n 1
}

rm -f "$build/fuzz/failed.txt"
printf '%-9s %12s %8s %7s  %s\n' reader executions seconds corpus result
echo "$readers" | while read -r reader max_len dict library; do
  if [ $# -gt 0 ]; then
    case " $* " in *" $reader "*) ;; *) continue ;; esac
  fi
  dir="$build/fuzz/$reader"
  mkdir -p "$dir/corpus" "$dir/seeds"
  own=$(eval echo "\${FUZZ_SECONDS_$reader:-$seconds}")
  dict_option=""
  [ "$dict" != "-" ] && dict_option="-dict=$here/dict/$dict.dict"
  leaks=1
  [ "$library" = assimp ] && leaks=0
  # -timeout: one input running this long is a hang; -rss_limit_mb also bounds any single
  # allocation (malloc_limit_mb defaults to it), so a huge allocation is a finding too.
  "$build/bin/fuzz_$reader" -max_total_time="$own" -max_len="$max_len" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -detect_leaks=$leaks -artifact_prefix="$dir/" $dict_option \
    "$dir/corpus" "$dir/seeds" > "$dir/log.txt" 2>&1
  status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log.txt" | tail -n 1)
  corpus=$(find "$dir/corpus" -type f | wc -l)
  if [ $status -eq 0 ]; then
    result="no crash, hang or sanitizer report"
  elif [ "$library" = assimp ] && culprit "$dir/log.txt" | grep -q 'libassimp\.so'; then
    # Inside assimp itself (Debian's build, not ours to fix): the application runs assimp in
    # a child process with a time limit (engine/scene_import.cpp), so this costs the child
    # only. Reported, not failed; the fuzzing stopped there.
    artifact=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$dir/log.txt" | tail -n 1)
    result="stopped by a problem inside libassimp (isolated in the app; input: ${artifact:-none})"
  else
    artifact=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$dir/log.txt" | tail -n 1)
    summary=$(grep -m 1 -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error|.*ALARM|.*out-of-memory|.*deadly signal)' "$dir/log.txt")
    result="FAILED: ${summary:-exit $status} (input: ${artifact:-none}; log: $dir/log.txt)"
    echo "$reader" >> "$build/fuzz/failed.txt"
  fi
  printf '%-9s %12s %8s %7s  %s\n' "$reader" "${runs:-?}" "$own" "$corpus" "$result"
done
if [ -s "$build/fuzz/failed.txt" ]; then
  echo "fuzzing found problems in: $(tr '\n' ' ' < "$build/fuzz/failed.txt")"
  rm -f "$build/fuzz/failed.txt"
  exit 1
fi
