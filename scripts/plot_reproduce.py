#!/usr/bin/python3
"""Plots of a `wormtune reproduce` output directory, after the paper's figures.

Usage: /usr/bin/python3 scripts/plot_reproduce.py DIR

Reads only what wormtune wrote: DIR/comparison.json (the index of runs and controllers)
and each run's summary.json, series.csv and controller_trace.csv. Writes DIR/plots/:
  fig11_force_progress_slip.png  segment 6's actuator force, COM progress and slip loss
  fig12_kymograph_<name>.png     node positions over time, segments coloured by contact
  fig7_8_shc_<name>.png          SHC activations (SHC controllers only)
  fig10_energy_cot.png           energies, actuator work and 1 s cost of transport
  table3_spread.png              Table 3's quantities over the seeds, beside the paper's
Each controller is shown by its first run in the narrowing pipe (its first seed, which
for a deterministic controller is the run without a start offset).
"""
import csv
import json
import sys
from pathlib import Path

import numpy as np
import yaml

from pipe_profile import radius_profile

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Patch
except ImportError:
    sys.exit("plot_reproduce.py: matplotlib is missing (Debian: apt-get install "
             "python3-matplotlib); no plots written")

COT_WINDOW_S = 1.0         # the paper's Fig. 10: one wave period
MIN_PROGRESS_M = 1e-3      # as metrics.cc: below this a COT is noise
SEGMENT = 6                # the paper's Fig. 11 shows segment 6
# Contact states (ContactState, series.csv state columns) and their colours in Fig. 12.
STATES = {1: ("stick", "0.55"), 2: ("impact", "red"),
          3: ("slide backward", "royalblue"), 4: ("slide forward", "hotpink")}
# Free segments: light (short) to dark (long) green, the palest end left out.
FREE_CMAP = matplotlib.colors.LinearSegmentedColormap.from_list(
    "free", plt.get_cmap("YlGn")(np.linspace(0.05, 0.6, 256)))


def read_csv(path):
    """The columns of a CSV with a header row, by name, as float arrays."""
    with open(path, newline="") as f:
        header = next(csv.reader(f))
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}


class RunData:
    """One run's files and its entry in comparison.json."""

    def __init__(self, out, run, entry):
        self.run, self.entry = run, entry
        d = out / run["name"]
        config = d / "config.resolved.yaml"
        self.pipe = yaml.safe_load(config.read_text())["pipe"] if config.exists() else None
        self.summary = json.loads((d / "summary.json").read_text())
        self.series = read_csv(d / "series.csv")
        trace = d / "controller_trace.csv"
        self.trace = read_csv(trace) if trace.exists() else None
        self.n = sum(1 for k in self.series if k.startswith("state"))

    @property
    def label(self):
        # A deterministic controller's seed only numbers its start offset.
        seed = self.run["seed"] if self.entry["stochastic"] else None
        name = ": ".join(filter(None, (self.entry["name"], self.entry["label"])))
        status = self.run["status"]
        return (name + ("" if seed is None else f" (seed {seed})")
                + ("" if status == "ok" else f" [run failed: {status}]"))

    def columns(self, prefix, suffix, first, last):
        names = (f"{prefix}{i}{suffix}" for i in range(first, last + 1))
        return np.column_stack([self.series[name] for name in names])

    def shade_narrowing_time(self, ax):
        """Shades the times when the COM is inside a narrowing."""
        t, com = self.series["t_s"], self.series["com_m"]
        for a, b in self.run["narrowings_m"]:
            inside = (com >= a) & (com <= b)
            if inside.any():
                ax.axvspan(t[inside][0], t[inside][-1], color="0.9", zorder=0)


def shade_narrowing_x(ax, run, vertical=True, label=True):
    for a, b in run["narrowings_m"]:
        span = ax.axvspan if vertical else ax.axhspan
        span(a, b, color="0.9", zorder=0, label="narrowing" if label else None)


def fig11(runs, plots, title="Controllers in the paper's narrowing pipe", file="fig11_force_progress_slip.png"):
    """Fig. 11: segment 6's force per controller, COM against time, slip against COM."""
    k = len(runs)
    fig = plt.figure(figsize=(10, 2 * k + 7), constrained_layout=True)
    grid = fig.add_gridspec(k + 2, 1, height_ratios=[1] * k + [2.5, 2.5])
    seg = min(SEGMENT, runs[0].n)
    force_axes = []
    for i, r in enumerate(runs):
        ax = fig.add_subplot(grid[i], sharex=force_axes[0] if force_axes else None)
        r.shade_narrowing_time(ax)
        ax.plot(r.series["t_s"], r.series[f"F{seg}_N"], color=f"C{i}", lw=1)
        ax.set_ylabel("F (N)")
        ax.set_title(f"{r.label}: actuator force of segment {seg} (grey: COM in the narrowing)",
                     fontsize=9, loc="left")
        force_axes.append(ax)
    force_axes[-1].set_xlabel("time (s)")
    com_ax, slip_ax = fig.add_subplot(grid[k]), fig.add_subplot(grid[k + 1])
    shade_narrowing_x(com_ax, runs[0].run, vertical=False)
    shade_narrowing_x(slip_ax, runs[0].run)
    for i, r in enumerate(runs):
        com_ax.plot(r.series["t_s"], r.series["com_m"], color=f"C{i}", label=r.label)
        slip_ax.plot(r.series["com_m"], r.series["slip_loss_J"], color=f"C{i}", label=r.label)
    com_ax.set(xlabel="time (s)", ylabel="COM position (m)",
               title="COM progress (slope = speed)")
    slip_ax.set(xlabel="COM position (m)", ylabel="cumulative slip loss (J)",
                title="slip loss against progress (slope / M = cost of transport)")
    for ax in (com_ax, slip_ax):
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{title} (after Fig. 11)")
    fig.savefig(plots / file, dpi=120)
    plt.close(fig)


def fig12(r, plots, file=None):
    """Fig. 12: node positions over time, segments coloured by their contact state."""
    t, n = r.series["t_s"], r.n
    # One rectangle per segment and sample up to the last, which ends the picture:
    # [x_{i-1}, x_i] x [t_k, t_{k+1}].
    nodes = r.columns("x", "_m", 0, n)
    x = nodes[:-1]
    state = r.columns("state", "", 1, n).astype(int)[:-1]
    length = r.columns("l", "_m", 1, n)[:-1]
    left, right = x[:, :-1], x[:, 1:]
    lo, hi = np.repeat(t[:-1, None], n, 1), np.repeat(t[1:, None], n, 1)
    corners = ((left, lo), (right, lo), (right, hi), (left, hi))
    quads = np.stack([np.stack(c, -1) for c in corners], 2)
    shade = matplotlib.colors.Normalize(length.min() * 1e3, length.max() * 1e3)
    colours = FREE_CMAP(shade(length * 1e3))
    for code, (_, colour) in STATES.items():
        colours[state == code] = matplotlib.colors.to_rgba(colour)
    fig, (wall, ax) = plt.subplots(2, 1, figsize=(9, 11), sharex=True, constrained_layout=True,
                                   gridspec_kw={"height_ratios": [1, 9]})
    ax.add_collection(PolyCollection(quads.reshape(-1, 4, 2), facecolors=colours.reshape(-1, 4),
                                     edgecolors="none"))
    ax.plot(nodes, t, color="black", lw=0.4)
    ax.plot(r.series["com_m"], t, color="darkorange", lw=2, label="COM")
    for a, b in r.run["narrowings_m"]:
        for edge in (a, b):
            ax.axvline(edge, color="black", ls="--", lw=1)
    ax.set(xlim=(nodes.min() - 0.02, nodes.max() + 0.02), ylim=(t[0], t[-1]),
           xlabel="position along the pipe (m)", ylabel="time (s)")
    if r.pipe:  # the wall above the picture: the pipe's radius along it
        xs = np.linspace(max(0.0, nodes.min() - 0.02), min(r.pipe["length_m"], nodes.max() + 0.02), 400)
        radius = radius_profile(r.pipe)
        wall.fill_between(xs, [radius(x) * 1e3 for x in xs], r.pipe["radius_m"] * 1e3 * 1.05, color="0.6")
        wall.plot(xs, [radius(x) * 1e3 for x in xs], color="black", lw=1)
        wall.set_ylabel("pipe radius\n(mm)", fontsize=8)
        wall.tick_params(labelsize=7, labelbottom=False)
    else:
        wall.set_visible(False)
    handles = [Patch(color=c, label=name) for name, c in STATES.values()]
    handles += [Patch(color=FREE_CMAP(0.5), label="free (shade: segment length)"),
                plt.Line2D([], [], color="darkorange", lw=2, label="COM")]
    if r.run["narrowings_m"]:
        handles.append(plt.Line2D([], [], color="black", ls="--", label="narrowing ends"))
    ax.legend(handles=handles, loc="upper left", fontsize=8, framealpha=0.9)
    bar = fig.colorbar(matplotlib.cm.ScalarMappable(norm=shade, cmap=FREE_CMAP), ax=[wall, ax],
                       fraction=0.04, aspect=40)  # both, so that the wall lines up with the picture
    bar.set_label("free segment length (mm)")
    ax.set_title(f"{r.label}, {r.run['pipe']} pipe\nnode positions (black lines) and "
                 "segments coloured by contact state (after Fig. 12)", fontsize=10)
    fig.savefig(plots / (file or f"fig12_kymograph_{r.entry['name']}.png"), dpi=120)
    plt.close(fig)


def fig7_8(r, plots, file=None):
    """Figs. 7/8: each SHC node's activation over time, active above the threshold."""
    t = r.trace["t_s"]
    values = [f"a{i + 1}" for i in range(r.n)]
    threshold = r.entry["activation_threshold"]
    fig, axes = plt.subplots(r.n, 1, figsize=(12, 0.7 * r.n + 1.5), sharex=True,
                             constrained_layout=True)
    for i, ax in enumerate(axes[::-1]):  # segment 1 (tail) at the bottom
        a = r.trace[values[i]]
        r.shade_narrowing_time(ax)
        ax.fill_between(t, 0, 1, where=a > threshold, color="C1", alpha=0.3, lw=0)
        ax.plot(t, a, color="C0", lw=0.8)
        ax.axhline(threshold, color="C3", ls="--", lw=0.7)
        ax.set_ylim(-0.05, 1.05)
        ax.set_yticks([])
        ax.set_ylabel(f"a{i + 1}", rotation=0, ha="right", va="center")
    axes[-1].set_xlabel("time (s)")
    axes[0].legend(handles=[plt.Line2D([], [], color="C0", label="activation a_i (0 to 1)"),
                            plt.Line2D([], [], color="C3", ls="--",
                                       label=f"threshold {threshold}"),
                            Patch(color="C1", alpha=0.3, label="active"),
                            Patch(color="0.9", label="COM in the narrowing")],
                   loc="lower left", bbox_to_anchor=(0, 1.02), ncol=4, fontsize=8)
    fig.suptitle(f"{r.label}, {r.run['pipe']} pipe: SHC node activations, segment 1 (tail) "
                 "at the bottom (after Figs. 7, 8)", fontsize=10)
    fig.savefig(plots / (file or f"fig7_8_shc_{r.entry['name']}.png"), dpi=120)
    plt.close(fig)


def window_cot(r):
    """Eq. 17 over the trailing 1 s window at each sample: (1/M) dL / dCOM."""
    t, com, slip = r.series["t_s"], r.series["com_m"], r.series["slip_loss_J"]
    # The last sample at or before t - 1 s (sample times are rounded sums of ticks).
    start = np.maximum(np.searchsorted(t, t - COT_WINDOW_S + 1e-9, side="right") - 1, 0)
    full = t - t[start] >= COT_WINDOW_S - 1e-9
    progress = com - com[start]
    ok = full & (progress >= MIN_PROGRESS_M)
    cot = np.full_like(t, np.nan)
    cot[ok] = (slip - slip[start])[ok] / (r.run["total_mass_kg"] * progress[ok])
    return t, cot


def fig10(runs, plots, title="Energies and cost of transport in the paper's narrowing pipe",
          file="fig10_energy_cot.png"):
    """Fig. 10: energies, actuator work against losses, and the 1 s COT, per controller."""
    fig, axes = plt.subplots(len(runs), 3, figsize=(16, 3.2 * len(runs)), squeeze=False,
                             sharex=True, sharey="col", constrained_layout=True)
    for r, (e_ax, w_ax, c_ax) in zip(runs, axes):
        s, t = r.series, r.series["t_s"]
        for key in ("spring", "torsion", "kinetic"):
            e_ax.plot(t, s[f"{key}_J"], lw=0.8, label=key)
        stored = s["spring_J"] + s["torsion_J"] + s["kinetic_J"]
        w_ax.plot(t, s["actuator_work_J"], label="actuator work W")
        w_ax.plot(t, s["slip_loss_J"], label="slip loss L")
        w_ax.plot(t, s["slip_loss_J"] + stored - stored[0], ls="--",
                  label="L + stored energy change")
        tc, cot = window_cot(r)
        c_ax.plot(tc, cot, color="C0", label="eq. 17 over the last 1 s")
        estimates = (("cot_worst_case_estimate", "eq. 18 estimate (whole run)", "C3"),
                     ("cot_nonanchoring_estimate", "eq. 19 estimate (whole run)", "C2"))
        for key, name, colour in estimates:
            if r.summary.get(key) is not None:
                c_ax.axhline(r.summary[key], color=colour, ls="--", lw=1, label=name)
        for ax in (e_ax, w_ax, c_ax):
            r.shade_narrowing_time(ax)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, loc="upper left")
        e_ax.set(ylabel="energy (J)")
        e_ax.set_title(f"{r.label}: stored energy", fontsize=9)  # the labels are long
        w_ax.set(ylabel="energy (J)", title="work and losses (cumulative)")
        c_ax.set(ylabel="COT (J/(kg m))",
                 title="frictional cost of transport (grey: COM in the narrowing)")
        c_ax.set_yscale("log")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(f"{title} (after Fig. 10)")
    fig.savefig(plots / file, dpi=110)
    plt.close(fig)


def table3_spread(comparison, plots):
    """Table 3's quantities, one panel each: every run's value per controller, its mean with
    two standard errors, and the paper's A and C as dashed lines."""
    quantities = [q for q in comparison["quantities"] if q["paper"]["A"] is not None]
    names = [e["name"] for e in comparison["entries"]]
    fig, axes = plt.subplots(1, len(quantities), figsize=(3.2 * len(quantities), 4.2),
                             squeeze=False, constrained_layout=True)
    for ax, q in zip(axes[0], quantities):
        for i, name in enumerate(names):
            ours = q["ours"][name]
            values = np.asarray(ours["values"], dtype=float)
            if values.size == 0:
                continue
            # Spread the points sideways by their rank, so that equal values stay visible.
            offsets = np.linspace(-0.25, 0.25, values.size)[np.argsort(np.argsort(values))]
            ax.plot(i + offsets, values, "o", ms=3, alpha=0.5, color=f"C{i}")
            if ours["sd"] is not None:
                se = ours["sd"] / np.sqrt(ours["n"])
                ax.errorbar(i, ours["mean"], yerr=2 * se, fmt="_", ms=18, color="k", capsize=4)
        for column, colour in (("A", "C0"), ("C", "C3")):
            paper = q["paper"][column]
            ax.axhline(paper["value"], color=colour, ls="--", lw=1,
                       label=f"paper {column}: {paper['text']}")
        ax.set_xticks(range(len(names)), names, rotation=30, fontsize=8)
        ax.set_title(f"{q['label']} ({q['unit']})", fontsize=9)
        ax.grid(alpha=0.3, axis="y")
        ax.legend(fontsize=7)
    fig.suptitle("Table 3 over the seeds: each run (dots), mean +- 2 standard errors (black)")
    fig.savefig(plots / "table3_spread.png", dpi=110)
    plt.close(fig)


def shown_runs(out, comparison):
    """Per controller, its first run in the narrowing pipe (else its first run) with data."""
    shown = []
    for entry in comparison["entries"]:
        own = [r for r in comparison["runs"] if r["entry"] == entry["name"]]
        own.sort(key=lambda r: r["pipe"] != "paper_narrowing")  # stable: plan order within
        ready = (RunData(out, r, entry) for r in own if (out / r["name"] / "series.csv").exists())
        first = next((d for d in ready if len(d.series["t_s"]) >= 2), None)  # a time series, not a point
        if first:
            shown.append(first)
        else:
            print(f"plot_reproduce.py: {entry['name']}: no run with a time series",
                  file=sys.stderr)
    return shown


def directory_argument(doc):
    """The one command-line argument, a directory; --help prints `doc` and exits."""
    if len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help"):
        print(doc)
        sys.exit(0)
    if len(sys.argv) != 2:
        sys.exit(doc)
    return Path(sys.argv[1])


def main():
    out = directory_argument(__doc__)
    if not (out / "comparison.json").is_file():
        sys.exit(f"plot_reproduce.py: {out} has no comparison.json (not a wormtune reproduce output)")
    comparison = json.loads((out / "comparison.json").read_text())
    plots = out / "plots"
    plots.mkdir(exist_ok=True)
    runs = shown_runs(out, comparison)
    if not runs:
        sys.exit("plot_reproduce.py: no run to plot")
    fig11(runs, plots)
    fig10(runs, plots)
    table3_spread(comparison, plots)
    for r in runs:
        fig12(r, plots)
        if r.trace is not None and r.entry["activation_threshold"] is not None:
            fig7_8(r, plots)
    print(f"plots in {plots}: " + ", ".join(sorted(p.name for p in plots.glob("*.png"))))


if __name__ == "__main__":
    main()
