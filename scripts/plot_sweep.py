#!/usr/bin/python3
"""Plots of a `wormtune sweep` output directory.

Usage: /usr/bin/python3 scripts/plot_sweep.py DIR

Reads only DIR/sweep.json. Writes into DIR/plots/ the maps of the objective and, in every
scenario, of the slip loss per metre and the speed (means over the seeds), and of
shc-analyze's predicted onset interval for an SHC controller:
  two keys   map_<quantity>.png: a heatmap over a grid (a scatter coloured by value for
             LHS or Sobol points), failed points marked x
  one key    curves.png: each quantity against the key with its seed sd as a band, the
             points without a value (failed) marked x on the axis
  more keys  scatter_matrix.png: every pair of keys, points coloured by the objective (with
             its colour bar), failed points marked x
Log-scaled keys get log axes, integer keys integer ticks. Prints the files it wrote and how
many points it marked x.
"""
import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.cm import ScalarMappable  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from plot_reproduce import directory_argument  # noqa: E402


def quantities(summary):
    """(title, value(point), sd(point) or None) for each quantity to draw."""
    def metric(s, name):
        def get(p):
            return p["scenarios"][s]["metrics"][name]["mean"]

        def sd(p):
            return p["scenarios"][s]["metrics"][name]["sd"]
        return get, sd

    out = [("objective", lambda p: p["objective"] if p["status"] == "ok" else None, None)]
    for s, scenario in enumerate(summary["points"][0]["scenarios"]):
        for name, label in (("slip_loss_per_m", "slip loss per m (J/m)"), ("speed", "speed (m/s)")):
            get, sd = metric(s, name)
            out.append((f"{scenario['name']}: {label}", get, sd))
    if any(p.get("shc_predicted_interval_s") is not None for p in summary["points"]):
        out.append(("predicted onset interval (s), shc-analyze", lambda p: p.get("shc_predicted_interval_s"), None))
    return out


def style_axis(summary, ax, key, axis):
    """A log axis for a log-scaled key, integer ticks for an integer key."""
    parameter = next(p for p in summary["job"]["parameters"] if p["key"] == key)
    if parameter["scale"] == "log":
        (ax.set_xscale if axis == "x" else ax.set_yscale)("log")
    elif parameter.get("integer"):
        (ax.xaxis if axis == "x" else ax.yaxis).set_major_locator(MaxNLocator(integer=True))


def missing(v):
    return v is None or not math.isfinite(v)


def file_name(title):
    return "".join(c if c.isalnum() else "_" for c in title.split(" (")[0]).strip("_")


def two_keys(summary, points, out):
    kx, ky = summary["keys"]
    grid = summary["design"]["kind"] == "grid"
    files, marked = [], set()
    for title, get, _ in quantities(summary):
        fig, ax = plt.subplots(figsize=(6, 4.8))
        xs = [p["parameters"][kx] for p in points]
        ys = [p["parameters"][ky] for p in points]
        vs = [get(p) for p in points]
        good = [(x, y, v) for x, y, v in zip(xs, ys, vs) if not missing(v)]
        if grid and good:
            ux, uy = sorted(set(xs)), sorted(set(ys))
            z = [[math.nan] * len(ux) for _ in uy]
            for x, y, v in good:
                z[uy.index(y)][ux.index(x)] = v
            mesh = ax.pcolormesh(ux, uy, z, shading="nearest", cmap="viridis")
        elif good:
            mesh = ax.scatter([g[0] for g in good], [g[1] for g in good], c=[g[2] for g in good], cmap="viridis", s=30)
        bad = [(x, y) for x, y, v in zip(xs, ys, vs) if missing(v)]
        marked |= {p["index"] for p, v in zip(points, vs) if missing(v)}
        if bad:
            ax.scatter([b[0] for b in bad], [b[1] for b in bad], marker="x", color="tab:red", label="failed")
            ax.legend(loc="upper right", fontsize=8)
        if good:
            fig.colorbar(mesh, ax=ax, label=title)
        ax.set_xlabel(kx)
        ax.set_ylabel(ky)
        style_axis(summary, ax, kx, "x")
        style_axis(summary, ax, ky, "y")
        ax.set_title(title, fontsize=10)
        fig.tight_layout()
        files.append(f"map_{file_name(title)}.png")
        fig.savefig(out / files[-1], dpi=110)
        plt.close(fig)
    return files, marked


def one_key(summary, points, out):
    (key,) = summary["keys"]
    qs = quantities(summary)
    fig, axes = plt.subplots(len(qs), 1, figsize=(6.5, 2.4 * len(qs)), sharex=True, squeeze=False)
    ordered = sorted(points, key=lambda p: p["parameters"][key])
    x = [p["parameters"][key] for p in ordered]
    marked = set()
    for ax, (title, get, sd) in zip(axes[:, 0], qs):
        v = [math.nan if missing(get(p)) else get(p) for p in ordered]
        ax.plot(x, v, marker="o", ms=3)
        if sd is not None:
            s = [sd(p) if sd(p) is not None else 0.0 for p in ordered]
            ax.fill_between(x, [a - b for a, b in zip(v, s)], [a + b for a, b in zip(v, s)], alpha=0.25,
                            label="seed sd")
        failed = [xi for xi, vi in zip(x, v) if math.isnan(vi)]
        marked |= {p["index"] for p, vi in zip(ordered, v) if math.isnan(vi)}
        if failed:  # on the axis (x in data, y in axes units): a failed point has no value to plot
            ax.plot(failed, [0.0] * len(failed), "x", color="tab:red", ms=8, mew=2, clip_on=False,
                    transform=ax.get_xaxis_transform(), label="failed")
        if sd is not None or failed:
            ax.legend(fontsize=8)
        ax.set_ylabel(title, fontsize=8)
        style_axis(summary, ax, key, "x")
    axes[-1, 0].set_xlabel(key)
    fig.tight_layout()
    fig.savefig(out / "curves.png", dpi=110)
    plt.close(fig)
    return ["curves.png"], marked


def scatter_matrix(summary, points, out):
    keys = summary["keys"]
    n = len(keys)
    fig, axes = plt.subplots(n, n, figsize=(2.2 * n + 1, 2.2 * n), squeeze=False, layout="constrained")
    ok = [p for p in points if p["status"] == "ok"]
    colour = [p["objective"] for p in ok]
    norm = Normalize(min(colour), max(colour)) if ok else None
    failed = [p for p in points if p["status"] != "ok"]
    for i, ki in enumerate(keys):
        for j, kj in enumerate(keys):
            ax = axes[i, j]
            if i == j:
                ax.hist([p["parameters"][ki] for p in points], bins=20, color="grey")
            else:
                ax.scatter([p["parameters"][kj] for p in ok], [p["parameters"][ki] for p in ok], c=colour, s=6,
                           cmap="viridis", norm=norm)
                ax.scatter([p["parameters"][kj] for p in failed], [p["parameters"][ki] for p in failed], marker="x",
                           s=6, color="tab:red")
            style_axis(summary, ax, kj, "x")
            if i != j:
                style_axis(summary, ax, ki, "y")
            if i == n - 1:
                ax.set_xlabel(kj.split(".")[-1], fontsize=8)
            if j == 0:
                ax.set_ylabel(ki.split(".")[-1], fontsize=8)
            ax.tick_params(which="both", labelsize=6)
    if ok:
        fig.colorbar(ScalarMappable(norm=norm, cmap="viridis"), ax=axes, shrink=0.8,
                     label="objective (lower is better)")
    fig.suptitle("points coloured by the objective; x: failed", fontsize=9)
    fig.savefig(out / "scatter_matrix.png", dpi=110)
    plt.close(fig)
    return ["scatter_matrix.png"], {p["index"] for p in failed}


def main():
    out = directory_argument(__doc__)
    if not (out / "sweep.json").is_file():
        raise SystemExit(f"{out}: not a wormtune sweep output (no sweep.json)")
    summary = json.loads((out / "sweep.json").read_text())
    points = summary["points"]
    if not points:
        raise SystemExit(f"{out}: sweep.json holds no points")
    plots = out / "plots"
    plots.mkdir(exist_ok=True)
    files, marked = {1: one_key, 2: two_keys}.get(len(summary["keys"]), scatter_matrix)(summary, points, plots)
    print(f"plots in {plots}: {', '.join(files)}; {len(marked)} of {len(points)} points marked x (failed)")


if __name__ == "__main__":
    main()
