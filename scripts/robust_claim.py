#!/usr/bin/python3
"""Tables for results/tune/robust_claim.md: A, B, C and D at the paper's gains (D: its
defaults), tuned on the four pipes and tuned robustly, on the same held-out draws (issue 19).

Usage: /usr/bin/python3 scripts/robust_claim.py [DIR]   (DIR default: results/tune)

Reads, for each controller X of sine_a (A), shc_b (B), shc_c (C), gait_follower (D), whichever exist
(and DIR/robust_seeds/X_seed<k>/, the robust job at other optimiser seeds, if present):
  DIR/robust_X/                   the robust job (configs/tune/robust_X.yaml): its answer
                                  ("tuned robustly", the robustness stage's point best) and its
                                  start (the paper's gains: the job's base is the paper's config)
  DIR/heldout/X/                  results/tune/X/best_config.yaml run on the same draws by
                                  scripts/heldout.py ("tuned on the four pipes", point start)
from each its tune.json, the robustness stage's runs file (robustness_fresh_seeds_runs.csv)
and draws/draws.csv, and prints Markdown: per controller and gains, on the held-out draws
(the robustness stage's fresh seeds):
  passed       runs that succeeded (passed every narrowing, moved, no failure) / runs
  slip loss    per metre of COM travel, J/m, over the passing runs: the mean, and the CVaR 10%
               (the mean of the worst 10% of them, alpha n fractional as the tuner's cvar)
  speed        mean COM speed after the ramp over the passing runs, mm/s
then every draw that some controller fails, with its pipe (its narrowings: narrowest radius
x length at the start position), its friction, and who fails it and why. The draws must be
the same in every directory (the same seeds, draw_seed and distribution): it stops if not.
It reads only what wormtune wrote.
"""
import csv
import json
import math
import sys
from pathlib import Path

CONTROLLERS = {"sine_a": "A (sine)", "shc_b": "B (SHC)", "shc_c": "C (SHC + contact feedback)",
               "gait_follower": "D (gait follower)"}
SHORT = {"sine_a": "A", "shc_b": "B", "shc_c": "C", "gait_follower": "D"}
GAINS = (("paper", "paper's gains"), ("four_pipes", "tuned on the four pipes"), ("robust", "tuned robustly"))
ALPHA = 0.1


def gains_label(x, key, label):
    """D is not the paper's: its robust job starts from its defaults."""
    return "its defaults" if (x, key) == ("gait_follower", "paper") else label


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def cvar(values, alpha):
    """The mean of the worst alpha fraction (the largest values), alpha n fractional:
    optim/tune/aggregate.cc's cvar."""
    v = sorted(values, reverse=True)
    k = alpha * len(v)
    if k <= 1:
        return v[0]
    whole = math.floor(k)
    total = sum(v[:whole]) + ((k - whole) * v[whole] if whole < len(v) else 0.0)
    return total / k


class Source:
    """One controller's held-out runs: a tune directory's robustness runs of one point."""

    def __init__(self, directory, point):
        self.directory = directory
        summary = json.loads((directory / "tune.json").read_text())
        check = (summary.get("robustness") or {}).get("fresh_seeds")
        if not check or "runs" not in check:
            sys.exit(f"robust_claim.py: {directory}/tune.json has no robustness runs file (fresh seeds); "
                     "rerun the job with this wormtune to write it")
        self.runs = [r for r in read_rows(directory / check["runs"]) if r["point"] == point]
        draws = directory / "draws" / "draws.csv"  # an optimiser-seed directory may go without
        self.draws = {r["run"]: r for r in read_rows(draws) if r["set"] == "fresh_seeds"} if draws.is_file() else None
        self.parameters = check[point]["parameters"]
        self.algorithm_seed = summary.get("job", {}).get("algorithm_seed")

    def passing(self):
        return [r for r in self.runs if r["success"] == "1"]

    def row(self, label, gains):
        ok = self.passing()
        slip = [float(r["slip_loss_per_m"]) for r in ok]
        speed = [float(r["speed"]) for r in ok]
        n = len(self.runs)
        cells = [label, gains, f"{len(ok)}/{n}", f"{len(ok) / n:.2f}"]
        if ok:
            cells += [f"{sum(slip) / len(slip):.2f}", f"{cvar(slip, ALPHA):.2f}", f"{1e3 * sum(speed) / len(speed):.0f}"]
        else:
            cells += ["n/a"] * 3
        return "| " + " | ".join(cells) + " |"


def pipe_text(draw):
    """"2.03 m; 24.3 mm x 0.31 m at 0.92 m, 29.0 mm x 0.15 m at 1.41 m": the narrowings."""
    narrowings = []
    for feature in draw["features"].split():
        place, radius = feature.split("@")
        start, length = place.split("+")
        if float(radius) < float(draw["radius_m"]):
            narrowings.append(f"{1e3 * float(radius):.1f} mm x {float(length):.2f} m at {float(start):.2f} m")
    return f"{float(draw['length_m']):.2f} m; " + (", ".join(narrowings) if narrowings else "no narrowing")


def why(run):
    """A failure without its run's name ("pipes seed 2017: did not pass the narrowing")."""
    return run["failure"].split(": ", 1)[-1]


DEPTHS = ((None, "no narrowing"), (30, ">= 30 mm"), (27, "27-30 mm"), (25, "25-27 mm"), (0, "< 25 mm"))


def depth_of(draw):
    """The DEPTHS bin of a draw's narrowest narrowing."""
    if not draw["narrowest_radius_m"]:
        return "no narrowing"
    mm = 1e3 * float(draw["narrowest_radius_m"])
    return next(label for bound, label in DEPTHS if bound is not None and mm >= bound)


def pass_by_depth(sources, first):
    """Runs passed per bin of the draws' narrowest radius: where the failures are."""
    bins = [label for _, label in DEPTHS]
    count = {b: sum(depth_of(d) == b for d in first.draws.values()) for b in bins}
    out = ["### Passed, by the draw's narrowest narrowing", "",
           "| controller | gains | " + " | ".join(f"{b} ({count[b]} draw{'' if count[b] == 1 else 's'})" for b in bins) + " |",
           "| --- | --- | " + " | ".join("---" for _ in bins) + " |"]
    for x, label in CONTROLLERS.items():
        for key, gains in GAINS:
            if (x, key) not in sources:
                continue
            s = sources[(x, key)]
            ok = {b: 0 for b in bins}
            for r in s.passing():
                ok[depth_of(s.draws[r["run"]])] += 1
            out.append(f"| {label} | {gains_label(x, key, gains)} | " + " | ".join(f"{ok[b]}/{count[b]}" for b in bins) + " |")
    return out + [""]


def optimiser_seeds(root, sources, first):
    """The robust answers of other optimiser seeds (DIR/robust_seeds/<job>_seed<k>/, the
    robust job run with --set algorithm.seed=k) beside seed 1's: how much the optimiser's luck
    decides. Empty when there are none."""
    out = ["### Tuned robustly, by optimiser seed", "",
           "| controller | optimiser seed | passed | pass rate | slip loss per m, mean (J/m) | CVaR 10% (J/m) | speed (mm/s) |",
           "| --- | --- | --- | --- | --- | --- | --- |"]
    rows = 0
    for x, label in CONTROLLERS.items():
        others = sorted((root / "robust_seeds").glob(f"{x}_seed*/tune.json"), key=lambda p: p.parent.name)
        if not others or (x, "robust") not in sources:
            continue
        for s in [sources[(x, "robust")]] + [Source(p.parent, "best") for p in others]:
            if [r["run"] for r in s.runs] != [r["run"] for r in first.runs]:
                sys.exit(f"robust_claim.py: {s.directory} ran other held-out draws than {first.directory}")
            out.append(s.row(label, str(s.algorithm_seed)))
            rows += 1
    return out + ["", "Each the job's answer (its validation's choice) on the same held-out draws.", ""] if rows else []


def main():
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("results/tune")
    sources = {}
    for x in CONTROLLERS:
        if (root / f"robust_{x}" / "tune.json").is_file():
            sources[(x, "paper")] = Source(root / f"robust_{x}", "start")
            sources[(x, "robust")] = Source(root / f"robust_{x}", "best")
        if (root / "heldout" / x / "tune.json").is_file():
            sources[(x, "four_pipes")] = Source(root / "heldout" / x, "start")
    if not sources:
        sys.exit(f"robust_claim.py: no robust_<job>/ or heldout/<job>/ under {root}")
    first = next(iter(sources.values()))
    for s in sources.values():
        if s.draws != first.draws or [r["run"] for r in s.runs] != [r["run"] for r in first.runs]:
            sys.exit(f"robust_claim.py: {s.directory} ran other held-out draws than {first.directory}")
    n = len(first.runs)
    out = [f"### On the {n} held-out draws (the robust jobs' robustness.seeds)", "",
           "| controller | gains | passed | pass rate | slip loss per m, mean (J/m) | CVaR 10% (J/m) | speed (mm/s) |",
           "| --- | --- | --- | --- | --- | --- | --- |"]
    for x, label in CONTROLLERS.items():
        for key, gains in GAINS:
            if (x, key) in sources:
                out.append(sources[(x, key)].row(label, gains_label(x, key, gains)))
            else:
                out.append(f"| {label} | {gains_label(x, key, gains)} | not run | | | | |")
    out += ["", "Slip loss and speed over the passing runs; CVaR 10%: the mean of the worst 10% of them.", ""]
    out += optimiser_seeds(root, sources, first)
    out += pass_by_depth(sources, first)
    failing = {}
    for (x, key), s in sources.items():
        for r in s.runs:
            if r["success"] != "1":
                failing.setdefault(r["run"], []).append(f"{SHORT[x]} {gains_label(x, key, key.replace('_', ' '))}: {why(r)}")
    out += [f"### The held-out draws some controller fails ({len(failing)} of {n})", ""]
    if failing:
        out += ["| draw | pipe: length; narrowings (narrowest radius x length at start) | mu_s, mu_k | who fails it, and why |",
                "| --- | --- | --- | --- |"]
        for run in sorted(failing, key=lambda r: float(first.draws[r]["narrowest_radius_m"] or "inf")):
            d = first.draws[run]
            out.append(f"| {run} | {pipe_text(d)} | {float(d['mu_static']):.3f}, {float(d['mu_kinetic']):.3f} | "
                       f"{'; '.join(failing[run])} |")
    else:
        out.append("None.")
    print("\n".join(out))


if __name__ == "__main__":
    main()
