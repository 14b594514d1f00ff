#!/usr/bin/python3
"""The plot of a `wormtune compare` table.

Usage: /usr/bin/python3 scripts/plot_compare.py DIR

Reads DIR/compare.json and writes DIR/compare.png: speed against slip loss per metre of
COM travel, a point per row, coloured by what wrote it (run, reproduction, tuning, fit,
gait, replay), marked by its pipe (narrowing or straight, from the row's name and its
"passed narrowing" count), with error bars of one sd over its seeds where it has them;
log axes where the values span decades (more than 30x in slip, 10x in speed); the rows'
names where there are few of them (else those of the gaits). A row without one of the two figures (n/a) is
listed under the plot, not drawn at 0; a gait, which cannot slip, sits at the left edge,
beside a dotted line marked "no slip". The rows' body and pipe are noted under the plot.
"""
import json
import sys

from plot_reproduce import directory_argument, plt

KIND_COLOURS = {"simulate": "tab:gray", "reproduce": "tab:blue", "tune": "tab:orange", "fit-sine": "tab:purple",
                "gait": "tab:green", "gait replay": "tab:red", "sweep": "tab:brown"}
KIND_LABELS = {"simulate": "run", "reproduce": "reproduction", "tune": "tuning", "fit-sine": "fit (its loop)",
               "gait": "no-slip gait", "gait replay": "gait replay", "sweep": "design-map point"}


def pipe_of(row):
    """narrowing, straight, or None when the row does not say."""
    name = row["name"]
    if row.get("in_narrowing_pipe") or "narrowing" in name:
        return "narrowing"
    if "straight" in name or row["kind"] in ("gait", "gait replay"):
        return "straight"
    return None


def main():
    out = directory_argument(__doc__)
    if not (out / "compare.json").is_file():
        sys.exit(f"plot_compare.py: {out} has no compare.json (not a wormtune compare output)")
    rows = json.loads((out / "compare.json").read_text())["rows"]
    drawn = [r for r in rows if r["speed_mps"] is not None and r["slip_per_m_J_per_m"] is not None]
    missing = [r for r in rows if r not in drawn]
    slipping = [r["slip_per_m_J_per_m"] for r in drawn if r["slip_per_m_J_per_m"] > 0]
    floor = min(slipping) / 3 if slipping else 1e-3  # where a slip of 0 is drawn, on a log axis
    fig, ax = plt.subplots(figsize=(10, 6.5))
    seen = set()
    for r in drawn:
        kind, pipe = r["kind"], pipe_of(r)
        slip = r["slip_per_m_J_per_m"]
        x, y = (slip if slip > 0 else floor), r["speed_mps"] * 1e3
        xerr = r.get("slip_per_m_sd_J_per_m")
        yerr = r.get("speed_sd_mps")
        label = None if (kind, pipe) in seen else f"{KIND_LABELS.get(kind, kind)}, {pipe or 'pipe not named'}"
        seen.add((kind, pipe))
        ax.errorbar(x, y, xerr=xerr, yerr=None if yerr is None else yerr * 1e3,
                    fmt="o" if pipe == "narrowing" else ("s" if pipe == "straight" else "D"),
                    mfc=KIND_COLOURS.get(kind, "black") if pipe != "straight" else "white",
                    mec=KIND_COLOURS.get(kind, "black"), ecolor=KIND_COLOURS.get(kind, "black"),
                    ms=7, capsize=2, lw=0.8, alpha=0.85, label=label)
        if len(drawn) <= 15 or kind.startswith("gait"):  # names where they stay readable
            ax.annotate(r["name"], (x, y), fontsize=6, xytext=(4, 3), textcoords="offset points", color="0.3")
    xs = [max(r["slip_per_m_J_per_m"], floor) for r in drawn]
    ys = [r["speed_mps"] * 1e3 for r in drawn]
    if xs and max(xs) / min(xs) > 30:
        ax.set_xscale("log")
        if any(r["slip_per_m_J_per_m"] == 0 for r in drawn):
            ax.axvline(floor * 1.7, color="0.6", lw=0.6, ls=":")
            ax.text(floor, ax.get_ylim()[1], " no slip", fontsize=7, va="top", color="0.4")
    if ys and min(ys) > 0 and max(ys) / min(ys) > 10:
        ax.set_yscale("log")
    ax.set_xlabel("slip loss per metre of COM travel (J/m)" + (", log" if ax.get_xscale() == "log" else ""))
    ax.set_ylabel("speed after the ramp (mm/s)" + (", log" if ax.get_yscale() == "log" else ""))
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0,
              title="filled: narrowing pipe\nhollow: straight pipe", title_fontsize=7)
    notes = "error bars: one sd over the row's seeds (compare.md)"
    if missing:
        notes += "\nn/a, not drawn: " + "; ".join(r["name"] for r in missing)
    notes += ("\nbody: as each source ran it (the paper's 12 segments unless its config says otherwise); "
              "pipes: the paper's 1.6 m pipe, 38 mm, narrowing to 27 mm, or straight at 38 mm")
    fig.text(0.01, 0.01, notes, fontsize=7, va="bottom", wrap=True)
    ax.set_title("speed against slip loss: up and to the left is better", fontsize=10)
    fig.tight_layout(rect=(0, 0.08 + 0.02 * notes.count("\n"), 1, 1))
    fig.savefig(out / "compare.png", dpi=110)
    plt.close(fig)
    print(f"plot in {out / 'compare.png'}")


if __name__ == "__main__":
    main()
