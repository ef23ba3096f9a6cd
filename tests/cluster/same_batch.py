#!/usr/bin/env python3
"""Whether two batch.json files describe the same batch, as docs/formats.md defines it: the same
assets with the same fields, ignoring `seconds` and `timings_ms`, with `skipped` counted as
`ok`. Prints the first difference and exits 1 when they differ, 2 when a file cannot be read.

    same_batch.py A/batch.json B/batch.json
"""
import json
import sys

IGNORED = {"seconds", "timings_ms"}


def normalised(value):
    if isinstance(value, dict):
        return {k: normalised(v) for k, v in value.items() if k not in IGNORED}
    if isinstance(value, list):
        return [normalised(v) for v in value]
    return value


def rows(path):
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
        assets = summary["assets"]
    except (OSError, ValueError, KeyError, TypeError) as error:
        print(f"same_batch: {path}: not a batch.json ({error})", file=sys.stderr)
        sys.exit(2)
    result = []
    for row in assets:
        row = normalised(row)
        if row.get("status") == "skipped":
            row["status"] = "ok"
        result.append(row)
    return result


def main():
    if len(sys.argv) != 3:
        print("usage: same_batch.py A/batch.json B/batch.json", file=sys.stderr)
        return 2
    a, b = rows(sys.argv[1]), rows(sys.argv[2])
    if len(a) != len(b):
        print(f"same_batch: {len(a)} assets in {sys.argv[1]}, {len(b)} in {sys.argv[2]}")
        return 1
    for row_a, row_b in zip(a, b):
        if row_a != row_b:
            print(f"same_batch: the assets differ:\n  {json.dumps(row_a)}\n  {json.dumps(row_b)}")
            return 1
    print(f"same_batch: the same {len(a)} assets")
    return 0


if __name__ == "__main__":
    sys.exit(main())
