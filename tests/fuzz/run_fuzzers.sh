#!/bin/sh
# Runs every reader's fuzz target and prints how many inputs each survived.
#   tests/fuzz/run_fuzzers.sh BUILD_DIR [SECONDS] [READER...]
# Budgets: the readers that run in this process (OFF, OBJ, glTF and GLB, the text formats, the
# project manifest, the damaged imported scenes of `parts`) run FUZZ_RUNS inputs each when it is set
# and above 0 (`make fuzz`: a million), else SECONDS (default 120); the assimp-read formats
# run SECONDS each in fork mode.
# FUZZ_SECONDS_<reader> (FUZZ_SECONDS_fbx=600) and FUZZ_RUNS_<reader> set one reader's own. Each
# reader's log, grown corpus and any crashing input stay in BUILD_DIR/fuzz/<reader>/. Exits 1
# when any reader crashed, hung, ran out of memory or tripped a sanitizer, naming the input
# that did it, and when a reader named or listed did not run its budget: its target missing,
# failing to start, or stopping before its time or its count of inputs.
set -u
build=$1
seconds=${2:-120}
shift
[ $# -gt 0 ] && shift
here=$(cd "$(dirname "$0")" && pwd)

# reader, -max_len (bytes: room for a few records of text, a small binary model), dictionary
# (tests/fuzz/dict/NAME.dict; `words`: the one the build made from the reader's test data),
# whether it runs assimp (whose loaders leak on bad input: leak checks off there)
readers="off 8192 off -
obj 8192 obj -
parts 4096 - -
glb 65536 gltf -
gltf 16384 gltf -
fbx 65536 words assimp
dae 32768 words assimp
x 16384 words assimp
smd 16384 words assimp
ms3d 32768 words assimp
ply 16384 words assimp
stl 16384 words assimp
bvh 16384 bvh -
skel 4096 skel -
weights 4096 weights -
summary 4096 - -
a3d 4096 a3d -
manifest 4096 manifest -"

# Counts the reports in a log whose problem is ours: for each report (a sanitizer error, a
# hang, an out-of-memory), the first frame of its stack that is either in libassimp
# (Debian's build, not instrumented: assimp's) or in this repository's sources, a .cpp or .h
# line (ours); the
# sanitizers, libFuzzer, the C and C++ runtimes and header-only libraries in between are
# passed over, whatever names their frames carry. UBSan's reports are always ours.
repository=$(cd "$here/../.." && pwd)
ours() {
  awk -v repository="$repository/" '
    /^SUMMARY:/ { next }
    /==[0-9]+==ERROR|ALARM: working|out-of-memory \(|deadly signal/ { if (open && !seen) n++; open = 1; seen = 0; next }
    /runtime error:/ { n++; open = 0; next }
    open && !seen && /^ *#[0-9]+ 0x/ {
      if ($0 ~ /libassimp\.so/) { seen = 1; next }
      if (index($0, repository) == 0 || $0 !~ /[.](cpp|h):[0-9]+/ || $0 ~ /fuzzer::|LLVMFuzzerTestOneInput/) next
      seen = 1
      n++
    }
    END { if (open && !seen) n++; print n + 0 }' "$1"
}

failed="$build/fuzz/failed-$$.txt"  # this run's own: runs side by side stay apart
rm -f "$failed"
mkdir -p "$build/fuzz"
# A reader asked for by name that the table lacks did not run either.
for asked in "$@"; do
  if ! echo "$readers" | cut -d ' ' -f 1 | grep -qx -- "$asked"; then
    echo "no such reader: $asked (readers: $(echo "$readers" | cut -d ' ' -f 1 | tr '\n' ' '))"
    echo "$asked" >> "$failed"
  fi
done
printf '%-9s %12s %8s %7s  %s\n' reader executions seconds corpus result
echo "$readers" | while read -r reader max_len dict library; do
  if [ $# -gt 0 ]; then
    case " $* " in *" $reader "*) ;; *) continue ;; esac
  fi
  dir="$build/fuzz/$reader"
  mkdir -p "$dir/corpus" "$dir/seeds"
  target="$build/bin/fuzz_$reader"
  if [ ! -x "$target" ]; then
    printf '%-9s %12s %8s %7s  %s\n' "$reader" - - - "FAILED: did not run: no target $target"
    echo "$reader" >> "$failed"
    continue
  fi
  own=$(eval echo "\${FUZZ_SECONDS_$reader:-$seconds}")
  # The in-process readers' budget is a count of inputs when one is given, else time; the
  # assimp-read ones' is always time (fork mode counts no inputs it could stop at).
  own_runs=0
  [ "$library" = - ] && own_runs=$(eval echo "\${FUZZ_RUNS_$reader:-${FUZZ_RUNS:-0}}")
  if [ "$own_runs" -gt 0 ]; then
    budget="-runs=$own_runs"
  else
    budget="-max_total_time=$own"
  fi
  touch "$dir/started"
  dict_option=""
  [ "$dict" = words ] && [ -s "$dir/words.dict" ] && dict_option="-dict=$dir/words.dict"
  [ "$dict" != - ] && [ "$dict" != words ] && dict_option="-dict=$here/dict/$dict.dict"
  # assimp's loaders leak and crash on bad input, inside the library: there the fuzzer keeps
  # going after a crash (-fork, -ignore_*) and each report is sorted into ours or assimp's.
  leaks=1
  keep_going=""
  if [ "$library" = assimp ]; then
    leaks=0
    keep_going="-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1"
  fi
  # -timeout: one input running this long is a hang; -rss_limit_mb also bounds any single
  # allocation (malloc_limit_mb defaults to it), so a huge allocation is a finding too.
  began=$(date +%s)
  ASAN_OPTIONS="detect_leaks=$leaks${ASAN_OPTIONS:+:$ASAN_OPTIONS}" \
  UBSAN_OPTIONS="print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}" \
  "$target" $keep_going $budget -max_len="$max_len" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -detect_leaks=$leaks -artifact_prefix="$dir/" $dict_option \
    "$dir/corpus" "$dir/seeds" > "$dir/log.txt" 2>&1
  status=$?
  took=$(($(date +%s) - began))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log.txt" | tail -n 1)
  # (fork mode prints no stats, only its progress lines "#RUNS: cov: ...")
  [ -z "$runs" ] && runs=$(sed -n 's/^#\([0-9][0-9]*\):* .*/\1/p' "$dir/log.txt" | tail -n 1)
  corpus=$(find "$dir/corpus" -type f | wc -l)
  # Fork mode logs only the first line of each report: replay every input it kept, alone,
  # to see where each problem is.
  upstream=0
  mine=0
  if [ "$library" = assimp ]; then
    for input in $(find "$dir" -maxdepth 1 -newer "$dir/started" -name 'crash-*' -o \
                   -maxdepth 1 -newer "$dir/started" -name 'timeout-*' -o \
                   -maxdepth 1 -newer "$dir/started" -name 'oom-*'); do
      # (the slow unwinder: assimp has no frame pointers, so a hang's stack is empty without it)
      # An allocation over 2 GB is reported where it is made (max_allocation_size_mb), so an
      # out-of-memory has a stack to place it by; the process as a whole may grow to 4 GB.
      ASAN_OPTIONS=detect_leaks=0:fast_unwind_on_fatal=0:max_allocation_size_mb=2048:allocator_may_return_null=0 \
        UBSAN_OPTIONS=print_stacktrace=1 \
        timeout 120 "$target" -timeout=10 -rss_limit_mb=4096 -malloc_limit_mb=2048 "$input" \
        > "$input.log" 2>&1
      if [ "$(ours "$input.log")" -eq 0 ]; then
        upstream=$((upstream + 1))
      else
        mine=$((mine + 1))
        echo "in our code: $input (log: $input.log)" >> "$dir/log.txt"
      fi
    done
  fi
  # Whether the target ran its budget: libFuzzer says so at a normal end ("Done N runs in S
  # second(s)"; in fork mode "fuzzed for S seconds", then "exiting: CODE", CODE being the last
  # job's: a crash, timeout or out-of-memory it was told to go on after ends it as well as a
  # clean one, and every such input is replayed and placed above). A target that could not
  # start (a missing library, a crash before the first input) or stopped early says neither.
  finding=$(grep -c -E '^(==[0-9]+==ERROR|.*runtime error|.*ALARM|.*out-of-memory|.*deadly signal)|Test unit written to|^in our code:' "$dir/log.txt")
  short=""
  if [ "$library" = assimp ]; then
    fuzzed=$(sed -n 's/^INFO: fuzzed for \([0-9][0-9]*\) seconds.*/\1/p' "$dir/log.txt" | tail -n 1)
    if [ -z "$fuzzed" ] || ! grep -q '^INFO: exiting: [0-9]* ' "$dir/log.txt"; then
      short="stopped after ${took} s of $own without finishing (exit $status)"
    elif [ "$fuzzed" -lt "$own" ]; then
      short="fuzzed ${fuzzed} s of $own"
    fi
  elif [ "$finding" -eq 0 ]; then
    done_runs=$(sed -n 's/^Done \([0-9][0-9]*\) runs in \([0-9][0-9]*\) second.*/\1/p' "$dir/log.txt" | tail -n 1)
    done_seconds=$(sed -n 's/^Done \([0-9][0-9]*\) runs in \([0-9][0-9]*\) second.*/\2/p' "$dir/log.txt" | tail -n 1)
    if [ -z "$done_runs" ]; then
      short="stopped after ${took} s without finishing (exit $status)"
    elif [ "$own_runs" -gt 0 ] && [ "$done_runs" -lt "$own_runs" ]; then
      short="ran $done_runs inputs of $own_runs"
    elif [ "$own_runs" -eq 0 ] && [ "$done_seconds" -lt "$own" ]; then
      short="ran $done_seconds s of $own"
    fi
  fi
  [ -z "$runs" ] && [ -z "$short" ] && short="printed no count of inputs (exit $status)"
  [ "$own_runs" -gt 0 ] && own=$took
  # (an in-process target stops at its first finding, which is reported as such below)
  if [ -n "$short" ] && { [ "$library" = assimp ] || [ "$finding" -eq 0 ]; }; then
    result="FAILED: did not run its budget: $short (log: $dir/log.txt)"
    echo "$reader" >> "$failed"
  elif [ "$library" = assimp ] && [ "$mine" -eq 0 ]; then
    # Every problem was inside assimp itself: the application runs assimp in a child process
    # with a time limit (engine/scene_import.cpp), so such a file costs the child only.
    result="no crash, hang or sanitizer report in our code"
    [ "$upstream" -gt 0 ] && result="$result; $upstream inputs that trip assimp itself kept in $dir"
  elif [ $status -eq 0 ] && [ "$finding" -eq 0 ]; then
    result="no crash, hang or sanitizer report"
  else
    artifact=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$dir/log.txt" | tail -n 1)
    summary=$(grep -m 1 -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error|.*ALARM|.*out-of-memory|.*deadly signal|in our code:)' "$dir/log.txt")
    result="FAILED: ${summary:-exit $status} (input: ${artifact:-none}; log: $dir/log.txt)"
    echo "$reader" >> "$failed"
  fi
  printf '%-9s %12s %8s %7s  %s\n' "$reader" "${runs:-?}" "$own" "$corpus" "$result"
done
if [ -s "$failed" ]; then
  echo "fuzzing found problems in or could not run: $(sort -u "$failed" | tr '\n' ' ')"
  rm -f "$failed"
  exit 1
fi
