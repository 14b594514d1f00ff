#!/usr/bin/python3
"""Plots of a `wormtune tune` output directory.

Usage: /usr/bin/python3 scripts/plot_tune.py DIR

Reads only what wormtune wrote: DIR/evaluations.csv and DIR/tune.json. Writes into DIR:
  convergence.png  the objective of every evaluation against its index: feasible points,
                   points that ran but miss a constraint, and the best feasible so far
                   (which ends at tune.json's best); failures, screened and invalid
                   points (penalties of 1e6 and more) in a strip of their own above
  parameters.png   each parameter against the evaluation's index, coloured by the
                   objective of the feasible points (the scale ends at their 90th
                   percentile, so one bad point does not wash out the rest), the others
                   grey; the bounds are the axis limits
  pairs.png        every pair of parameters, coloured the same way, the bounds drawn as
                   a box and the best point starred
  draws.png        with random scenarios: the radius profiles of their drawn pipes
                   (DIR/draws/profiles.csv), a panel per set (tuning, validation, the
                   robustness stage's fresh seeds and held-out scenarios), each coloured
                   by its narrowest radius, and beside it each draw's narrowest narrowing,
                   radius against length (DIR/draws/draws.csv)
"""
import csv
import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, MaxNLocator  # noqa: E402

from plot_reproduce import directory_argument  # noqa: E402

CONSTRAINTS = ("min_speed", "shc_screen")  # optim/tune/objective.cc: constraint_names()


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def is_feasible(row):
    """evaluations.csv's feasible column; for a log written before it, the same rule."""
    if "feasible" in row:
        return row["feasible"] == "1"
    return row["status"] == "ok" and all(float(row[c]) <= 0 for c in CONSTRAINTS if c in row)


def objective_label(summary):
    """"slip_loss_per_m (mean over scenarios)": weights shown only where they are not 1."""
    objective = summary["job"]["objective"]
    terms = [t["metric"] if t["weight"] == 1 else f"{t['weight']:g} x {t['metric']}" for t in objective["terms"]]
    over = (f"{objective['over_scenarios']} over scenarios" if "over_scenarios" in objective else
            objective["aggregate"] + "".join(f" {k} {objective[k]:g}" for k in ("alpha", "q") if k in objective) +
            " over runs")
    return " + ".join(terms) + f" ({over})"


def plain_number(v, _=None):
    return f"{v:g}"


def convergence(rows, summary, out):
    index = [int(r["index"]) for r in rows]
    value = [float(r["objective"]) for r in rows]
    feasible = [is_feasible(r) for r in rows]
    ran = [r["status"] == "ok" for r in rows]
    # Points that did not run to a value: a strip of their own above, a row per status.
    statuses = sorted({r["status"] for r in rows if r["status"] != "ok"})
    if statuses:
        fig, (top, ax) = plt.subplots(2, 1, figsize=(8.5, 4.8), sharex=True,
                                      gridspec_kw={"height_ratios": [1 + len(statuses), 12]})
        for k, status in enumerate(statuses):
            xs = [i for i, r in zip(index, rows) if r["status"] == status]
            top.scatter(xs, [k] * len(xs), marker="x", s=14, color="tab:red")
        top.set_yticks(range(len(statuses)), [f"{s} ({sum(r['status'] == s for r in rows)})" for s in statuses])
        top.set_ylim(-0.7, len(statuses) - 0.3)
        top.set_title("not run to a value (scored 1e6 and more)", fontsize=8)
        top.tick_params(labelsize=7)
    else:
        fig, ax = plt.subplots(figsize=(8.5, 4.2))

    good = [(i, v) for i, v, f in zip(index, value, feasible) if f]
    short = [(i, v) for i, v, f, o in zip(index, value, feasible, ran) if o and not f]
    if good:
        ax.scatter(*zip(*good), s=10, color="tab:blue", alpha=0.6, label=f"feasible ({len(good)})")
    if short:
        ax.scatter(*zip(*short), s=14, facecolors="none", edgecolors="tab:orange",
                   label=f"ran, misses a constraint ({len(short)})")
    best, so_far = math.inf, []
    for v, f in zip(value, feasible):
        if f:
            best = min(best, v)
        so_far.append(best if math.isfinite(best) else math.nan)
    ax.step(index, so_far, where="post", color="black", label="best feasible so far")
    start = summary.get("start") or {}
    if start.get("status") == "ok":
        ax.axhline(start["objective"], color="tab:green", ls="--", label="start")
    final = summary.get("best") or {}
    if final.get("feasible"):
        ax.axhline(final["objective"], color="black", ls=":", lw=0.8, label="tune.json's best")
    shown = [v for _, v in good + short]
    if shown and min(shown) > 0 and max(shown) / min(shown) > 30:
        ax.set_yscale("log")
    ax.set_ylabel(objective_label(summary), fontsize=8)
    ax.set_xlabel("evaluation")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    stages = ", ".join(f"{s['stage']} {s['algorithm']}{' in AUGLAG' if s['auglag'] else ''}"
                       for s in summary["stages"])
    fig.suptitle(f"convergence: {stages}", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    fig.tight_layout()
    fig.savefig(out / "convergence.png", dpi=110)
    plt.close(fig)


def colour_scale(rows):
    """vmin, vmax of the feasible objectives: from the best to their 90th percentile."""
    good = sorted(float(r["objective"]) for r in rows if is_feasible(r))
    if not good:
        return 0.0, 1.0
    return good[0], good[min(len(good) - 1, int(0.9 * (len(good) - 1) + 0.5))] or good[0] + 1


def log_ticks(axis, decades):
    """Ticks at 1, 2 and 5 per decade over a short range, at each decade over a long one,
    written as plain numbers."""
    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0) if decades <= 2 else (1.0,), numticks=12))
    axis.set_major_formatter(FuncFormatter(plain_number))
    axis.set_minor_formatter(FuncFormatter(lambda v, _: ""))


def parameter_axis(ax, p, which):
    axis = ax.yaxis if which == "y" else ax.xaxis
    if p["scale"] == "log":
        (ax.set_yscale if which == "y" else ax.set_xscale)("log")
        log_ticks(axis, math.log10(p["upper"] / p["lower"]))
    (ax.set_ylim if which == "y" else ax.set_xlim)(p["lower"], p["upper"])


def parameters(rows, summary, out):
    params = summary["job"]["parameters"]
    fig, axes = plt.subplots(len(params), 1, figsize=(7.5, 1.9 * len(params) + 0.6), sharex=True, squeeze=False)
    index = [int(r["index"]) for r in rows]
    feasible = [is_feasible(r) for r in rows]
    value = [float(r["objective"]) for r in rows]
    lo, hi = colour_scale(rows)
    best = (summary.get("best") or {}).get("parameters", {})
    sc = None
    for ax, p in zip(axes[:, 0], params):
        x = [float(r[p["key"]]) for r in rows]
        other = [(i, v) for i, v, f in zip(index, x, feasible) if not f]
        if other:
            ax.scatter(*zip(*other), s=8, color="0.75")
        pts = [(i, v, o) for i, v, o, f in zip(index, x, value, feasible) if f]
        if pts:
            sc = ax.scatter([i for i, _, _ in pts], [v for _, v, _ in pts], c=[o for _, _, o in pts], s=10,
                            cmap="viridis_r", vmin=lo, vmax=hi)
        parameter_axis(ax, p, "y")
        ax.set_ylabel(p["key"].split(".")[-1], fontsize=8)
        ax.tick_params(labelsize=7)
        if p["key"] in best:
            ax.axhline(best[p["key"]], color="black", lw=0.8, ls=":")
    axes[-1, 0].set_xlabel("evaluation")
    axes[-1, 0].xaxis.set_major_locator(MaxNLocator(integer=True))
    if sc is not None:
        fig.colorbar(sc, ax=axes[:, 0].tolist(), extend="max", label="objective (feasible points)")
    fig.suptitle("parameters against evaluation (dotted: the best; grey: infeasible or failed)", fontsize=9)
    fig.savefig(out / "parameters.png", dpi=110)
    plt.close(fig)


SET_TITLES = {"tuning": "tuning runs", "validation": "validation runs",
              "fresh_seeds": "robustness: fresh seeds (held-out draws)", "held_out": "robustness: held-out scenarios"}


def draws(path, out):
    """draws.png: the radius profile of every drawn pipe (draws/profiles.csv), a row per
    set of runs, each profile coloured by its narrowest radius so that the deep ones stand
    out among a hundred; beside it (draws/draws.csv) each draw's narrowest narrowing, its
    radius against its length."""
    sets = {}
    for r in read_rows(path):
        profiles = sets.setdefault(r.get("set", "tuning"), {})  # a file of 0.10.0: the tuning draws only
        x, radius = profiles.setdefault(r["draw"], ([], []))
        x.append(float(r["x_m"]))
        radius.append(1000 * float(r["radius_m"]))
    table = path.parent / "draws.csv"
    narrowest_of = {}
    if table.is_file():
        for r in read_rows(table):
            if r["narrowest_radius_m"]:
                narrowest_of.setdefault(r["set"], []).append((float(r["narrowest_length_m"]),
                                                              1000 * float(r["narrowest_radius_m"])))
    narrowest = [min(radius) for profiles in sets.values() for _, radius in profiles.values()]
    norm = matplotlib.colors.Normalize(vmin=min(narrowest), vmax=max(max(narrowest), min(narrowest) + 1e-9))
    cmap = plt.get_cmap("viridis")
    names = sorted(sets, key=lambda n: list(SET_TITLES).index(n) if n in SET_TITLES else len(SET_TITLES))
    fig, axes = plt.subplots(len(names), 2, figsize=(10, 1.2 + 2.2 * len(names)), sharey=True, squeeze=False,
                             gridspec_kw={"width_ratios": [3, 1]})
    for (ax, side), name in zip(axes, names):
        profiles = sets[name]
        alpha = 0.9 if len(profiles) <= 20 else max(0.25, 20 / len(profiles))
        # The narrowest last, on top.
        for draw, (x, radius) in sorted(profiles.items(), key=lambda kv: -min(kv[1][1])):
            ax.plot(x, radius, lw=0.8, alpha=alpha, color=cmap(norm(min(radius))),
                    label=draw if len(profiles) <= 10 else None)
        ax.set_title(f"{SET_TITLES.get(name, name)}: {len(profiles)} drawn pipes", fontsize=9)
        ax.set_ylabel("radius (mm)")
        if len(profiles) <= 10:
            ax.legend(fontsize=6, ncol=2)
        points = narrowest_of.get(name, [])
        if points:
            side.scatter([p[0] for p in points], [p[1] for p in points], s=10, c=[p[1] for p in points], cmap=cmap,
                         norm=norm)
        side.set_title(f"narrowest narrowing of each ({len(points)} with one)", fontsize=8)
    axes[-1, 0].set_xlabel("x (m)")
    axes[-1, 1].set_xlabel("its length (m)")
    fig.tight_layout()
    fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap), ax=axes.ravel().tolist(), shrink=0.8,
                 label="narrowest radius (mm)")
    fig.savefig(out / "draws.png", dpi=110)
    plt.close(fig)


def pairs(rows, summary, out):
    params = summary["job"]["parameters"]
    n = len(params)
    if n < 2:
        return False
    feasible = [is_feasible(r) for r in rows]
    value = [float(r["objective"]) for r in rows]
    lo, hi = colour_scale(rows)
    best = (summary.get("best") or {}).get("parameters", {})
    size = min(2.2, 15.0 / (n - 1))
    fig, axes = plt.subplots(n - 1, n - 1, figsize=(size * (n - 1) + 0.8, size * (n - 1) + 0.8), squeeze=False)
    fig.subplots_adjust(left=0.09, right=0.97, bottom=0.08, top=0.93, wspace=0.08, hspace=0.08)
    sc = None
    for row in range(1, n):
        for col in range(n - 1):
            ax = axes[row - 1, col]
            if col >= row:
                ax.set_visible(False)
                continue
            px, py = params[col], params[row]
            xs = [float(r[px["key"]]) for r in rows]
            ys = [float(r[py["key"]]) for r in rows]
            other = [(x, y) for x, y, f in zip(xs, ys, feasible) if not f]
            if other:
                ax.scatter(*zip(*other), s=4, color="0.8")
            pts = sorted(((o, x, y) for x, y, o, f in zip(xs, ys, value, feasible) if f), reverse=True)
            if pts:  # the best drawn last, on top
                sc = ax.scatter([x for _, x, _ in pts], [y for _, _, y in pts], c=[o for o, _, _ in pts], s=6,
                                cmap="viridis_r", vmin=lo, vmax=hi)
            ax.add_patch(plt.Rectangle((px["lower"], py["lower"]), px["upper"] - px["lower"],
                                       py["upper"] - py["lower"], fill=False, ec="black", lw=0.8))
            if px["key"] in best and py["key"] in best:
                ax.scatter([best[px["key"]]], [best[py["key"]]], marker="*", s=60, color="red", zorder=5)
            for p, which, lim in ((px, "x", ax.set_xlim), (py, "y", ax.set_ylim)):
                parameter_axis(ax, p, which)
                span = (math.log10(p["upper"] / p["lower"]) if p["scale"] == "log" else p["upper"] - p["lower"])
                pad = 0.04 * span
                lim(*(p["lower"] / 10 ** pad, p["upper"] * 10 ** pad) if p["scale"] == "log"
                    else (p["lower"] - pad, p["upper"] + pad))
            ax.tick_params(labelsize=6)
            if col == 0:
                ax.set_ylabel(py["key"].split(".")[-1], fontsize=7)
            else:
                ax.set_yticklabels([])
            if row == n - 1:
                ax.set_xlabel(px["key"].split(".")[-1], fontsize=7)
            else:
                ax.set_xticklabels([])
    if sc is not None:
        # In the empty upper triangle.
        fig.colorbar(sc, cax=fig.add_axes([0.62, 0.6, 0.025, 0.3]), extend="max", label="objective (feasible points)")
    fig.suptitle("pairs of parameters (box: the bounds; red star: the best; grey: infeasible or failed)", fontsize=9)
    fig.savefig(out / "pairs.png", dpi=100)
    plt.close(fig)
    return True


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
    written = "convergence.png, parameters.png" + (", pairs.png" if pairs(rows, summary, out) else "")
    if (out / "draws" / "profiles.csv").is_file():
        draws(out / "draws" / "profiles.csv", out)
        written += ", draws.png"
    print(f"plots in {out}: {written}")


if __name__ == "__main__":
    main()
