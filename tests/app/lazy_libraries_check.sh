#!/bin/sh
# lazy_libraries_check.sh OUT_DIR NAME ABSENT LOADED COMMAND...: runs COMMAND with the dynamic
# loader's LD_DEBUG=files log and checks which shared libraries the process (and any child it
# forks) mapped: none of the sonames in ABSENT, every one in LOADED (space-separated lists,
# either may be empty). COMMAND must exit 0. Prints the libraries it mapped, what is wrong,
# and "exit code N" (0 when it holds) for the test's pattern.
set -u
out="$1"; name="$2"; absent="$3"; loaded="$4"; shift 4
fail() { echo "lazy_libraries_check: $name: $*"; echo "exit code 1"; exit 1; }
mkdir -p "$out" || fail "cannot make $out"
rm -f "$out/$name.ld".*
env LD_DEBUG=files LD_DEBUG_OUTPUT="$out/$name.ld" XDG_CONFIG_HOME="$out/config" \
  XDG_DATA_HOME="$out/data" "$@" > "$out/$name.out" 2>&1
code=$?
[ "$code" -eq 0 ] || { cat "$out/$name.out"; fail "$* exited with $code"; }
# Every library the loader opened: "file=libavcodec.so.59 [0];  needed by ..." at start-up,
# "... dynamically loaded by ..." for a dlopen; by file name, as a library found by its path
# is logged under the path.
mapped=$(cat "$out/$name.ld".* 2>/dev/null | sed -n 's/.*file=\([^ ]*\) .*/\1/p' | sed 's|.*/||' | sort -u)
[ -n "$mapped" ] || fail "the loader logged nothing (LD_DEBUG unsupported?)"
echo "$name maps $(echo "$mapped" | wc -l) libraries:" $mapped
for library in $absent; do
  echo "$mapped" | grep -qx "$library" && fail "maps $library, which it does not need"
done
for library in $loaded; do
  echo "$mapped" | grep -qx "$library" || fail "does not map $library, which it needs"
done
echo "exit code 0"
