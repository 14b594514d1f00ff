#!/usr/bin/python3
"""The table of issue 19, item 7: which algorithm the shipped jobs should use, from the runs
of scripts/compare_algorithms.sh (each algorithm with several optimiser seeds at the same
budget of distinct points, its best 5 points validated on other seeds).

Usage: /usr/bin/python3 scripts/algorithm_table.py [DIR]   (DIR default: results/tune/algorithms/shc_c)

Reads DIR/*/tune.json and evaluations.csv (a directory per algorithm and seed; the algorithm
and seed are read from tune.json's job, not from the name) and prints Markdown: per algorithm,
the median and range over its seeds of
  best (tuning)       the search's best feasible objective on the tuning seeds
                      (validation.top[0]'s tuning value: the best by the search's ranking)
  chosen (validation) the answer's objective on the validation seeds (the best of the top 5
                      there: validation.top[chosen]'s validation value)
  points to ISRES     how many points (evaluations.csv's rows in order, the start counted as
                      the first) a run took until a feasible row reached GN_ISRES's final value:
                      the median over GN_ISRES's seeds of their best (tuning); "> N" for a run
                      that never did in its N points
then every run on its own row. A directory without a finished tune.json with a validation
block (a run still going) is left out, said on stderr. It reads only what wormtune wrote.
"""
import csv
import json
import statistics
import sys
from pathlib import Path

REFERENCE = "GN_ISRES"


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class Run:
    def __init__(self, directory, summary):
        v = summary["validation"]
        self.name = directory.name
        self.algorithm = summary["job"]["algorithm"]["algorithm"]
        self.seed = summary["job"]["algorithm_seed"]
        self.points = summary["evaluations"]
        self.best = v["top"][0]["tuning"]
        self.chosen = v["top"][v["chosen"]]
        rows = sorted(read_rows(directory / "evaluations.csv"), key=lambda r: int(r["index"]))
        self.feasible = [(n, float(r["objective"])) for n, r in enumerate(rows, 1) if r["feasible"] == "1"]

    def reached(self, target):
        """The number of points until a feasible one at or below target; None if none."""
        return next((n for n, value in self.feasible if value <= target), None)


def spread(values, digits=3):
    """"2.97 (2.91-3.05)": the median and the range."""
    if not values:
        return "n/a"
    return f"{statistics.median(values):.{digits}g} ({min(values):.{digits}g}-{max(values):.{digits}g})"


def points_spread(counts):
    """The median and range of points, a run that never reached counting as more than any."""
    if not counts:
        return "n/a"
    ranked = sorted(counts, key=lambda c: (c[0] is None, c[0] or c[1]))
    text = [f"{c[0]}" if c[0] is not None else f"> {c[1]}" for c in ranked]
    return f"{text[len(text) // 2]} ({text[0]} to {text[-1]})" if len(text) > 1 else text[0]


def main():
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("results/tune/algorithms/shc_c")
    runs = []
    for d in sorted(root.iterdir()) if root.is_dir() else []:
        summary = json.loads((d / "tune.json").read_text()) if (d / "tune.json").is_file() else None
        if summary is None or summary["status"] != "finished" or not summary.get("validation"):
            why = "no tune.json yet" if summary is None else f"{summary['status']}, validation: {bool(summary.get('validation'))}"
            print(f"algorithm_table.py: note: {d.name} left out ({why})", file=sys.stderr)
            continue
        runs.append(Run(d, summary))
    if not runs:
        sys.exit(f"algorithm_table.py: no <algorithm>_seed<k>/tune.json under {root}")
    by_algorithm = {}
    for r in runs:
        by_algorithm.setdefault(r.algorithm, []).append(r)
    for r in runs:
        if not r.best["feasible"]:
            print(f"algorithm_table.py: note: {r.name} found no feasible point", file=sys.stderr)
    reference = [r.best["objective"] for r in by_algorithm.get(REFERENCE, []) if r.best["feasible"]]
    target = statistics.median(reference) if reference else None
    head = f"points to reach {REFERENCE}'s final value ({target:.4g})" if target is not None else None
    out = ["| algorithm | seeds | points | best on the tuning seeds | chosen point on the validation seeds |" +
           (f" {head} |" if head else ""),
           "| --- | --- | --- | --- | --- |" + (" --- |" if head else "")]
    for algorithm, group in by_algorithm.items():
        cells = [algorithm, ", ".join(str(r.seed) for r in sorted(group, key=lambda r: r.seed)),
                 spread([r.points for r in group], 4),
                 spread([r.best["objective"] for r in group if r.best["feasible"]]),
                 spread([r.chosen["validation"]["objective"] for r in group if r.chosen["validation"]["feasible"]])]
        if head:
            cells.append(points_spread([(r.reached(target), r.points) for r in group]))
        out.append("| " + " | ".join(cells) + " |")
    out += ["", "Median (range) over the optimiser seeds. Objective: the job's (J/m for slip loss per metre).", "",
            "| run | algorithm | seed | points | best (tuning) | chosen (tuning) | chosen (validation) |" +
            (" points to reach |" if head else ""),
            "| --- | --- | --- | --- | --- | --- | --- |" + (" --- |" if head else "")]
    for r in runs:
        cells = [r.name, r.algorithm, str(r.seed), str(r.points), f"{r.best['objective']:.4g}",
                 f"{r.chosen['tuning']['objective']:.4g}", f"{r.chosen['validation']['objective']:.4g}"]
        if head:
            n = r.reached(target)
            cells.append(str(n) if n is not None else f"> {r.points}")
        out.append("| " + " | ".join(cells) + " |")
    print("\n".join(out))


if __name__ == "__main__":
    main()
