#!/usr/bin/env python3
"""ctest helper: whether two output directories of one job hold the same results.

  same_outputs.py DIR_A DIR_B

Every file must be in both and byte-identical, but for what a run's wall clock and its
directory's name change: the wall times (summary.json's wall_time_s, the wall_time_s
column of evaluations.csv and sweep.csv, timing.json), a sweep's shard files, the output directory (config.resolved.yaml's
output.dir, the directory's absolute path anywhere in a file) and plots/. Prints the first difference and
exits 1, or prints "same outputs: N files" and exits 0.
"""
import csv
import io
import json
import os
import re
import sys

SKIPPED = {"timing.json"}


def files(root):
    found = set()
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [d for d in dirnames if d != "plots"]
        for name in filenames:
            if name not in SKIPPED and not name.startswith(".") and not re.fullmatch(r"(timing|sweep)\.shard\d+of\d+\.(json|csv)", name):
                found.add(os.path.relpath(os.path.join(dirpath, name), root))
    return found


def normalised(path, root):
    with open(path, encoding="utf-8", errors="surrogateescape") as f:
        text = f.read().replace(os.path.abspath(root), "OUT")
    name = os.path.basename(path)
    if name == "summary.json":
        data = json.loads(text)
        data.pop("wall_time_s", None)
        return json.dumps(data, sort_keys=True)
    if name == "config.resolved.yaml":
        return "\n".join(line for line in text.splitlines() if not line.startswith("  dir:"))
    if name in ("evaluations.csv", "sweep.csv"):
        rows = list(csv.reader(io.StringIO(text)))
        if rows and "wall_time_s" in rows[0]:
            k = rows[0].index("wall_time_s")
            rows = [row[:k] + row[k + 1:] for row in rows]
        return "\n".join(",".join(row) for row in rows)
    return text


def main():
    a, b = sys.argv[1], sys.argv[2]
    fa, fb = files(a), files(b)
    if fa != fb:
        print(f"different files: only in {a}: {sorted(fa - fb)[:5]}; only in {b}: {sorted(fb - fa)[:5]}")
        return 1
    if not fa:
        print(f"no files in {a}")
        return 1
    for rel in sorted(fa):
        if normalised(os.path.join(a, rel), a) != normalised(os.path.join(b, rel), b):
            print(f"{rel} differs between {a} and {b}")
            return 1
    print(f"same outputs: {len(fa)} files")
    return 0


if __name__ == "__main__":
    sys.exit(main())
