#!/usr/bin/python3
"""Plots of a `wormtune tune` output directory.

Usage: /usr/bin/python3 scripts/plot_tune.py DIR

Reads only what wormtune wrote: DIR/evaluations.csv and DIR/tune.json. Writes into DIR:
  convergence.png  the objective of every evaluation and the best so far against the
                   evaluation's index, the start's value marked; failures (which score a
                   penalty of 1e6 or more) are drawn apart, at the top
  parameters.png   each parameter against the evaluation's index, coloured by objective
                   (successes; failures in grey), its bounds as the axis limits
  draws.png        with random scenarios: the radius profiles of their drawn pipes
                   (DIR/draws/profiles.csv)
"""
import csv
import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_reproduce import directory_argument  # noqa: E402

PENALTY = 1e6  # optim/tune/objective.h: kFailurePenalty; successes score below it


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def convergence(rows, summary, out):
    index = [int(r["index"]) for r in rows]
    value = [float(r["objective"]) for r in rows]
    ok = [r["status"] == "ok" for r in rows]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    good = [(i, v) for i, v, o in zip(index, value, ok) if o and v < PENALTY]
    if good:
        ax.scatter([i for i, _ in good], [v for _, v in good], s=10, color="tab:blue", alpha=0.5,
                   label="evaluation (ok)")
        top = max(v for _, v in good)
    else:
        top = 1.0
    failed = [i for i, o in zip(index, ok) if not o]
    if failed:
        ax.scatter(failed, [top] * len(failed), marker="x", s=14, color="tab:red",
                   label=f"failed or screened ({len(failed)}), drawn at the top")
    best, so_far = math.inf, []
    for i, v, o in zip(index, value, ok):
        if o:
            best = min(best, v)
        so_far.append(best if math.isfinite(best) else None)
    ax.step(index, so_far, where="post", color="black", label="best so far")
    start = summary.get("start") or {}
    if start.get("status") == "ok":
        ax.axhline(start["objective"], color="tab:green", ls="--", label="start")
    objective = summary["job"]["objective"]
    over = (f"{objective['over_scenarios']} over scenarios" if "over_scenarios" in objective else
            objective["aggregate"] + "".join(f" {k} {objective[k]:g}" for k in ("alpha", "q") if k in objective) +
            " over runs")
    ax.set_ylabel(" + ".join(f"{t['weight']:g} {t['metric']}" for t in objective["terms"]) + f" ({over})")
    ax.set_xlabel("evaluation")
    stages = ", ".join(f"{s['stage']} {s['algorithm']}{' in AUGLAG' if s['auglag'] else ''}"
                       for s in summary["stages"])
    ax.set_title(f"convergence: {stages}", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "convergence.png", dpi=110)
    plt.close(fig)


def parameters(rows, summary, out):
    params = summary["job"]["parameters"]
    fig, axes = plt.subplots(len(params), 1, figsize=(7, 1.9 * len(params) + 0.6), sharex=True, squeeze=False)
    index = [int(r["index"]) for r in rows]
    ok = [r["status"] == "ok" for r in rows]
    value = [float(r["objective"]) for r in rows]
    good = [v for v, o in zip(value, ok) if o]
    lo, hi = (min(good), max(good)) if good else (0, 1)
    sc = None
    for ax, p in zip(axes[:, 0], params):
        x = [float(r[p["key"]]) for r in rows]
        bad = [(i, v) for i, v, o in zip(index, x, ok) if not o]
        if bad:
            ax.scatter([i for i, _ in bad], [v for _, v in bad], s=8, color="0.75")
        pts = [(i, v, f) for i, v, f, o in zip(index, x, value, ok) if o]
        if pts:
            sc = ax.scatter([i for i, _, _ in pts], [v for _, v, _ in pts], c=[f for _, _, f in pts], s=10,
                            cmap="viridis_r", vmin=lo, vmax=hi)
        if p["scale"] == "log":
            ax.set_yscale("log")
        ax.set_ylim(p["lower"], p["upper"])
        ax.set_ylabel(p["key"].split(".")[-1], fontsize=8)
        best = (summary.get("best") or {}).get("parameters", {})
        if p["key"] in best:
            ax.axhline(best[p["key"]], color="black", lw=0.8, ls=":")
    axes[-1, 0].set_xlabel("evaluation")
    if sc is not None:
        fig.colorbar(sc, ax=axes[:, 0].tolist(), label="objective (ok evaluations)")
    fig.suptitle("parameters against evaluation (dotted: the best; grey: failed)", fontsize=9)
    fig.savefig(out / "parameters.png", dpi=110)
    plt.close(fig)


def draws(path, out):
    """draws.png: the radius profile of every drawn pipe (draws/profiles.csv)."""
    profiles = {}
    for r in read_rows(path):
        x, radius = profiles.setdefault(r["draw"], ([], []))
        x.append(float(r["x_m"]))
        radius.append(1000 * float(r["radius_m"]))
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for name, (x, radius) in profiles.items():
        ax.plot(x, radius, lw=0.9, alpha=0.8, label=name if len(profiles) <= 10 else None)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("pipe radius (mm)")
    ax.set_title(f"the {len(profiles)} drawn pipes of the random scenarios (at the tuning seeds)", fontsize=9)
    if len(profiles) <= 10:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "draws.png", dpi=110)
    plt.close(fig)


def main():
    out = directory_argument(__doc__)
    if not (out / "tune.json").is_file() or not (out / "evaluations.csv").is_file():
        raise SystemExit(f"plot_tune.py: {out} has no tune.json and evaluations.csv (not a wormtune tune output)")
    summary = json.loads((out / "tune.json").read_text())
    rows = read_rows(out / "evaluations.csv")
    if not rows:
        raise SystemExit("plot_tune.py: no evaluation to plot")
    convergence(rows, summary, out)
    parameters(rows, summary, out)
    written = "convergence.png, parameters.png"
    if (out / "draws" / "profiles.csv").is_file():
        draws(out / "draws" / "profiles.csv", out)
        written += ", draws.png"
    print(f"plots in {out}: {written}")


if __name__ == "__main__":
    main()
