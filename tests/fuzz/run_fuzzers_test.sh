#!/bin/sh
# run_fuzzers.sh's verdicts on stand-in targets (shell scripts that print what libFuzzer prints,
# or not): a target that ran its budget passes; one that is missing, cannot start, stops
# before its time or its count of inputs, or a reader the table lacks fails the run.
#   tests/fuzz/run_fuzzers_test.sh SCRATCH_DIR
set -u
scratch=$1
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$scratch"
mkdir -p "$scratch/bin"
failures=0

# stand_in READER BODY: bin/fuzz_READER runs BODY with the budget it was given in $runs and
# $seconds (0 when not given).
stand_in() {
  cat > "$scratch/bin/fuzz_$1" <<SCRIPT
#!/bin/sh
runs=0
seconds=0
for arg in "\$@"; do
  case "\$arg" in
    -runs=*) runs=\${arg#-runs=} ;;
    -max_total_time=*) seconds=\${arg#-max_total_time=} ;;
  esac
done
echo "INFO: Seed: 1"
$2
SCRIPT
  chmod +x "$scratch/bin/fuzz_$1"
}
finishing='if [ "$runs" -gt 0 ]; then n=$runs; s=1; else n=5000; s=$seconds; fi
echo "#2	INITED cov: 10 ft: 10 corp: 1/1b exec/s: 0 rss: 30Mb"
echo "Done $n runs in $s second(s)"
echo "stat::number_of_executed_units: $n"'

# expect NAME STATUS PATTERN COMMAND...: the runner's exit status and a line of its table.
expect() {
  name=$1 status=$2 pattern=$3
  shift 3
  output=$("$@" 2>&1)
  got=$?
  if [ "$got" -ne "$status" ] || ! printf '%s\n' "$output" | grep -qE -- "$pattern"; then
    echo "FAIL: $name: exit $got (wanted $status), output:"
    printf '%s\n' "$output"
    failures=$((failures + 1))
  else
    echo "ok: $name"
  fi
}

runner="$here/run_fuzzers.sh"
stand_in off "$finishing"
expect "a target that runs its time passes" 0 '^off +5000 +3 .*no crash' sh "$runner" "$scratch" 3 off
expect "a target that runs its count of inputs passes" 0 '^off +1000 ' \
  env FUZZ_RUNS=1000 sh "$runner" "$scratch" 3 off
expect "a missing target fails the run" 1 '^obj .*FAILED: did not run: no target' \
  sh "$runner" "$scratch" 3 off obj
stand_in bvh 'echo "fuzz_bvh: error while loading shared libraries: libassimp.so.5" >&2; exit 127'
expect "a target that cannot start fails the run" 1 '^bvh +\? .*FAILED: did not run its budget.*exit 127' \
  sh "$runner" "$scratch" 3 bvh
stand_in skel 'exit 0'
expect "a target that exits at once, status 0, fails the run" 1 '^skel .*FAILED: did not run its budget' \
  sh "$runner" "$scratch" 3 skel
stand_in a3d 'echo "Done 200 runs in 1 second(s)"'
expect "a target that stops before its time fails the run" 1 '^a3d .*FAILED: .*ran 1 s of 3' \
  sh "$runner" "$scratch" 3 a3d
stand_in weights 'echo "Done 400 runs in 1 second(s)"'
expect "a target that stops before its count fails the run" 1 '^weights .*FAILED: .*ran 400 inputs of 1000' \
  env FUZZ_RUNS=1000 sh "$runner" "$scratch" 3 weights
stand_in fbx 'echo "#300: cov: 10 ft: 10 corp: 3 exec/s 100 oom/timeout/crash: 0/0/0 time: 3s job: 1"
echo "INFO: fuzzed for $seconds seconds, wrapping up soon"
echo "INFO: exiting: 0 time: $seconds"s'
expect "a fork-mode target that runs its time passes" 0 '^fbx +300 +3 .*no crash' \
  sh "$runner" "$scratch" 3 fbx
# Its last job ran out of memory inside assimp, which it was told to go on after: the code
# libFuzzer ends with is that job's, and the run still finished its time.
stand_in x 'echo "#300: cov: 10 ft: 10 corp: 3 exec/s 100 oom/timeout/crash: 1/0/0 time: 3s job: 1"
echo "INFO: fuzzed for $seconds seconds, wrapping up soon"
echo "INFO: exiting: 71 time: $seconds"s
exit 71'
expect "a fork-mode target whose last job ran out of memory still ran its time" 0 '^x +300 +3 .*no crash' \
  sh "$runner" "$scratch" 3 x
stand_in dae 'echo "#30: cov: 10 ft: 10 corp: 3 exec/s 100 oom/timeout/crash: 0/0/0 time: 1s job: 1"
exit 1'
expect "a fork-mode target that stops early fails the run" 1 '^dae .*FAILED: did not run its budget' \
  sh "$runner" "$scratch" 3 dae
expect "a reader the table lacks fails the run" 1 'no such reader: fbxx' sh "$runner" "$scratch" 3 off fbxx
stand_in manifest 'echo "==1==ERROR: AddressSanitizer: heap-buffer-overflow"
echo "Test unit written to '"$scratch"'/fuzz/manifest/crash-1"
exit 1'
expect "a crash is a finding, not a target that did not run" 1 '^manifest .*FAILED: ==1==ERROR: AddressSanitizer.*crash-1' \
  sh "$runner" "$scratch" 3 manifest

[ "$failures" -eq 0 ] || { echo "$failures case(s) failed"; exit 1; }
echo "all cases passed"
