#!/bin/sh
# Lists the test cases the suite skipped (each logged by the doctest main, tests/test_main.cpp),
# so a skip reads as a skip in the summary, never as a pass:
#   tests/list_skipped.sh LOG...
count=0
for log in "$@"; do
  [ -s "$log" ] || continue
  count=$((count + $(wc -l < "$log")))
done
echo "skipped test cases: $count"
for log in "$@"; do
  [ -s "$log" ] && sed "s|^|  $(dirname "$log"): |" "$log"
done
exit 0
