#!/bin/sh
# startup.sh ANIMATE3D MESH [RUNS [OLDER_ANIMATE3D]]: start-up as a user meets it. Whole
# processes, side by side
# (A B C A B C ..., so other work on the machine weighs on all alike): `assimp version` (the
# peer: a small program over the same scene library), `animate3d --version` and
# `animate3d info MESH`, RUNS times each (default 10), and prints each one's median wall time
# in milliseconds and its ratio to assimp's; with OLDER_ANIMATE3D (another build), its two
# commands too, in the same rounds. Give the load average (`uptime`) beside the figures it
# prints; tests/bench/startup_libraries.sh lists the libraries each command maps.
set -eu
program=$(realpath "$1"); mesh=$(realpath "$2"); runs="${3:-10}"; older="${4:-}"
[ -z "$older" ] || older=$(realpath "$older")
python3 - "$program" "$mesh" "$runs" "$older" <<'PY'
import statistics, subprocess, sys, time
program, mesh, runs, older = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
name = mesh.rsplit("/", 1)[-1]
commands = [("assimp version", ["assimp", "version"]),
            ("animate3d --version", [program, "--version"]),
            ("animate3d info " + name, [program, "info", mesh])]
if older:
    commands += [("older animate3d --version", [older, "--version"]),
                 ("older animate3d info " + name, [older, "info", mesh])]
times = {name: [] for name, _ in commands}
for _ in range(runs):
    for name, argv in commands:
        start = time.perf_counter()
        subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        times[name].append((time.perf_counter() - start) * 1000.0)
peer = statistics.median(times["assimp version"])
print("| command | median ms of %d | / assimp version |" % runs)
print("|---|---:|---:|")
for name, _ in commands:
    m = statistics.median(times[name])
    print("| `%s` | %.1f | %.2fx |" % (name, m, m / peer))
PY
