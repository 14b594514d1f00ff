#!/usr/bin/python3
"""Plots of one `wormtune simulate` output directory, the figures of plot_reproduce.py for a
single run.

Usage: /usr/bin/python3 scripts/plot_run.py DIR

Reads DIR/summary.json, series.csv, config.resolved.yaml and, for the SHC controllers,
controller_trace.csv. Writes DIR/plots/:
  kymograph.png       node positions over time, segments coloured by contact state
  energy_cot.png      stored energies, actuator work against slip loss, 1 s cost of transport
  force_progress.png  segment 6's actuator force, COM progress, slip loss against progress
  shc.png             SHC activations (SHC controllers only)
The time series is as dense as output.every_s made it: a kymograph wants 0.01 s or less.
"""
import json
import sys
from pathlib import Path

import yaml

import plot_reproduce as figures

PIPES = {"paper_narrowing": "the paper's narrowing pipe", "straight": "a straight pipe"}


def run_data(out):
    """The run in `out` in the shape plot_reproduce.py draws (its comparison.json entries)."""
    config = yaml.safe_load((out / "config.resolved.yaml").read_text())
    summary = json.loads((out / "summary.json").read_text())
    controller = config["controller"]["type"]
    preset = config["pipe"]["preset"]  # "straight" also for pipes given by narrowings or a table
    run = {"name": out.name, "seed": config["seed"], "status": summary["status"],
           "pipe": "given" if preset == "straight" and summary["narrowings_m"] else preset,
           "narrowings_m": summary["narrowings_m"],
           "total_mass_kg": (config["body"]["segments"] + 1) * config["body"]["node_mass_kg"]}
    entry = {"name": out.name, "label": controller, "stochastic": controller != "sine",
             "activation_threshold": config["controller"]["shc"]["threshold"]
             if controller != "sine" else None}
    return figures.RunData(out.parent, run, entry)


def main():
    if len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = Path(sys.argv[1]).resolve()
    missing = [f for f in ("summary.json", "series.csv", "config.resolved.yaml") if not (out / f).is_file()]
    if missing:
        sys.exit(f"plot_run.py: {out} has no {', '.join(missing)} (not a wormtune simulate output)")
    r = run_data(out)
    if len(r.series["t_s"]) < 2:
        sys.exit(f"plot_run.py: {out}/series.csv has fewer than two samples")
    plots = out / "plots"
    plots.mkdir(exist_ok=True)
    pipe = PIPES.get(r.run["pipe"], "the given pipe")
    figures.fig12(r, plots, file="kymograph.png")
    figures.fig10([r], plots, title=f"Energies and cost of transport in {pipe}", file="energy_cot.png")
    figures.fig11([r], plots, title=f"{r.entry['label']} in {pipe}", file="force_progress.png")
    if r.trace is not None and r.entry["activation_threshold"] is not None:
        figures.fig7_8(r, plots, file="shc.png")
    print(f"plots in {plots}: " + ", ".join(sorted(p.name for p in plots.glob("*.png"))))


if __name__ == "__main__":
    main()
