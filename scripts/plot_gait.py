#!/usr/bin/python3
"""Plots of one `wormtune gait` output directory.

Usage: /usr/bin/python3 scripts/plot_gait.py DIR

For a single gait (DIR/gait.json, gait.csv, replay/series.csv) writes DIR/plots/:
  gait.png      segment lengths over one period as a heatmap (segment by time, anchors
                marked), and the actuator, normal and friction forces coloured along the body
  schedule.png  the contact schedule: which segment touches the wall when, with the node
                paths of the optimised period beside those of the open-loop replay
For a sweep (DIR/pareto.json) it draws each speed's directory the same way and writes
DIR/plots/pareto.png: positive actuator work per metre and the integral of F^2 per metre
against the speed.
"""
import csv
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def segments(columns, prefix, suffix):
    i = 1
    out = []
    while f"{prefix}{i}{suffix}" in columns:
        out.append(columns[f"{prefix}{i}{suffix}"])
        i += 1
    return out


def plot_gait(out):
    gait = json.loads((out / "gait.json").read_text())
    g = read_csv(out / "gait.csv")
    t = g["t_s"]
    lengths = segments(g, "l", "_m")
    n = len(lengths)
    plots = out / "plots"
    plots.mkdir(exist_ok=True)

    # Lengths as a heatmap, segment by phase (a dozen overlapping lines were unreadable), the
    # forces as lines coloured along the body.
    fig, ax = plt.subplots(4, 1, figsize=(8, 11), sharex=True, gridspec_kw={"height_ratios": [1.4, 1, 1, 1]})
    mesh = ax[0].pcolormesh(t, range(1, n + 1), [[1e3 * v for v in row] for row in lengths], shading="nearest",
                            cmap="viridis")
    fig.colorbar(mesh, ax=ax[0], label="length (mm)", pad=0.01)
    for i in range(n):
        on = [t[r] for r in range(len(t)) if g[f"contact{i + 1}"][r] > 0]
        ax[0].scatter(on, [i + 1] * len(on), s=1, color="white", marker="s")
    ax[0].set_ylabel("segment (tail = 1)")
    colours = plt.cm.plasma([i / max(n - 1, 1) * 0.85 for i in range(n)])
    for i in range(n):
        ax[1].plot(t, g[f"F{i + 1}_N"], lw=1, color=colours[i])
        ax[2].plot(t, g[f"N{i + 1}_N"], lw=1, color=colours[i])
        ax[3].plot(t, g[f"T{i + 1}_N"], lw=1, color=colours[i])
    for a in ax[1:]:
        fig.colorbar(plt.cm.ScalarMappable(norm=plt.Normalize(1, n), cmap=plt.cm.colors.ListedColormap(colours)),
                     ax=a, label="segment", pad=0.01)
    ax[1].set_ylabel("actuator F (N)")
    ax[2].set_ylabel("normal N per wall (N)")
    ax[3].set_ylabel("friction T per wall (N)")
    ax[3].set_xlabel("t (s)")
    ax[0].set_title(f"{gait['objective']['name']}: {1e3 * gait['speed_mps']:.0f} mm/s, stride "
                    f"{1e3 * gait['stride_m']:.0f} mm, {gait['frequency_Hz']:.2f} Hz ({gait['ipopt']['status']})\n"
                    f"segment lengths (white: anchored at {1e3 * gait['contact_length_m']:.1f} mm)", fontsize=9)
    fig.savefig(plots / "gait.png", dpi=110, bbox_inches="tight")
    plt.close(fig)

    fig, ax = plt.subplots(1, 2, figsize=(11, 5))
    for i in range(n):
        on = [t[r] for r in range(len(t)) if g[f"contact{i + 1}"][r] > 0]
        ax[0].scatter(on, [i + 1] * len(on), s=2, color="C3")
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("segment (tail = 1)")
    ax[0].set_title("contact schedule (red: anchored)")
    period = gait["period_s"]
    series = read_csv(out / "replay" / "series.csv")
    for j in range(n + 1):
        ax[1].plot(series["t_s"], series[f"x{j}_m"], color="C0", lw=0.8)
        ax[1].plot(t, g[f"x{j}_m"], color="C1", lw=1.5, ls="--")
    periods = series["t_s"][-1] / period
    ax[1].set_xlim(0, series["t_s"][-1])  # the whole replay
    ax[1].set_xlabel("t (s)")
    ax[1].set_ylabel("node position (m)")
    ax[1].set_title(f"optimised period (dashed) and the whole open-loop replay ({periods:.1f} periods)",
                    fontsize=9)
    fig.tight_layout()
    fig.savefig(plots / "schedule.png", dpi=110)
    plt.close(fig)


def main(out):
    if (out / "pareto.json").exists():
        front = json.loads((out / "pareto.json").read_text())["front"]
        for entry in front:
            plot_gait(out / entry["dir"])
        ok = [e for e in front if e["status"] in ("Solve_Succeeded", "Solved_To_Acceptable_Level")]
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        ax[0].plot([e["speed_mps"] for e in ok], [e["actuator_positive_work_per_m_J"] for e in ok], "o-")
        ax[0].set_xlabel("speed (m/s)")
        ax[0].set_ylabel("positive actuator work (J/m)")
        ax[1].plot([e["speed_mps"] for e in ok], [e["force_squared_per_m_N2s_per_m"] for e in ok], "o-")
        ax[1].set_xlabel("speed (m/s)")
        ax[1].set_ylabel("integral of sum F^2 dt per metre (N^2 s/m)")
        fig.suptitle("no-slip gaits: speed against effort")
        fig.tight_layout()
        (out / "plots").mkdir(exist_ok=True)
        fig.savefig(out / "plots" / "pareto.png", dpi=110)
        plt.close(fig)
    elif (out / "gait.json").exists():
        plot_gait(out)
    else:
        sys.exit(f"{out}: not a wormtune gait output (no gait.json or pareto.json)")
    print(f"plots in {out / 'plots'}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(pathlib.Path(sys.argv[1]))
