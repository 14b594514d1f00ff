#!/usr/bin/python3
"""Bar charts of a `wormtune compare` table.

Usage: /usr/bin/python3 scripts/plot_compare.py DIR

Reads DIR/compare.json and writes DIR/compare.png: one panel per column (speed, slip loss
per metre, steady cost of transport, positive actuator work per metre, peak normal force),
a bar per result; a result without a figure gets no bar.
"""
import json
import sys

from plot_reproduce import directory_argument, plt

PANELS = (("speed_mps", "speed (mm/s)", 1e3),
          ("slip_per_m_J_per_m", "slip loss (J/m)", 1.0),
          ("cot_steady_J_per_kg_m", "steady COT (J/(kg m))", 1.0),
          ("positive_work_per_m_J_per_m", "positive actuator work (J/m)", 1.0),
          ("peak_normal_N", "peak normal force (N)", 1.0))


def main():
    out = directory_argument(__doc__)
    if not (out / "compare.json").is_file():
        sys.exit(f"plot_compare.py: {out} has no compare.json (not a wormtune compare output)")
    rows = json.loads((out / "compare.json").read_text())["rows"]
    names = [r["name"] for r in rows]
    fig, axes = plt.subplots(1, len(PANELS), figsize=(3.2 * len(PANELS), 0.9 + 0.35 * len(rows) + 1.5),
                             sharey=True, constrained_layout=True)
    for ax, (key, label, scale) in zip(axes, PANELS):
        values = [r[key] * scale if r[key] is not None else 0.0 for r in rows]
        bars = ax.barh(range(len(rows)), values, color="tab:blue")
        for bar, r in zip(bars, rows):
            if r[key] is None:
                bar.set_visible(False)
        ax.set_title(label, fontsize=10)
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(range(len(rows)), names, fontsize=8)
    axes[0].invert_yaxis()
    fig.savefig(out / "compare.png", dpi=110)
    plt.close(fig)
    print(f"plot in {out / 'compare.png'}")


if __name__ == "__main__":
    main()
