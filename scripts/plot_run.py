#!/usr/bin/python3
"""Plots of one `wormtune simulate` output directory, the figures of plot_reproduce.py for a
single run.

Usage: /usr/bin/python3 scripts/plot_run.py DIR

Reads DIR/summary.json, series.csv, config.resolved.yaml and, for the SHC controllers,
controller_trace.csv. Writes DIR/plots/:
  kymograph.png       node positions over time, segments coloured by contact state
  energy_cot.png      stored energies, actuator work against slip loss, 1 s cost of transport
  force_progress.png  segment 6's actuator force (the last one's in a shorter body), COM
                      progress, slip loss against progress
  shc.png             SHC activations (SHC controllers only)
The time series is as dense as output.every_s made it: a kymograph wants 0.01 s or less.
"""
import json
import sys

import yaml

import plot_reproduce as figures

FILES = ("kymograph.png", "energy_cot.png", "force_progress.png", "shc.png")


def run_data(out):
    """The run in `out` in the shape plot_reproduce.py draws (its comparison.json entries)."""
    config = yaml.safe_load((out / "config.resolved.yaml").read_text())
    summary = json.loads((out / "summary.json").read_text())
    controller = config["controller"]["type"]
    # By what the run met, not by its preset: a table or narrowings replace a preset's profile.
    run = {"name": out.name, "seed": config["seed"], "status": summary["status"],
           "pipe": "narrowing" if summary["narrowings_m"] else "straight",
           "narrowings_m": summary["narrowings_m"],
           "total_mass_kg": (config["body"]["segments"] + 1) * config["body"]["node_mass_kg"]}
    entry = {"name": out.name, "label": controller, "stochastic": controller != "sine",
             "activation_threshold": config["controller"]["shc"]["threshold"]
             if controller in ("shc", "shc_feedback") else None}
    return figures.RunData(out.parent, run, entry)


def pipe_description(narrowings):
    if not narrowings:
        return "a straight pipe"
    return "a pipe narrower at " + ", ".join(f"{a:.2f}-{b:.2f} m" for a, b in narrowings)


def main():
    out = figures.directory_argument(__doc__).resolve()
    missing = [f for f in ("summary.json", "series.csv", "config.resolved.yaml") if not (out / f).is_file()]
    if missing:
        sys.exit(f"plot_run.py: {out} has no {', '.join(missing)} (not a wormtune simulate output)")
    r = run_data(out)
    if len(r.series["t_s"]) < 2:
        sys.exit(f"plot_run.py: {out}/series.csv has fewer than two samples")
    plots = out / "plots"
    plots.mkdir(exist_ok=True)
    for name in FILES:  # an earlier run's, e.g. an SHC run's activations
        (plots / name).unlink(missing_ok=True)
    pipe = pipe_description(r.run["narrowings_m"])
    figures.fig12(r, plots, file=FILES[0])
    figures.fig10([r], plots, title=f"Energies and cost of transport in {pipe}", file=FILES[1])
    figures.fig11([r], plots, title=f"{r.entry['label']} in {pipe}", file=FILES[2])
    if r.trace is not None and r.entry["activation_threshold"] is not None:
        figures.fig7_8(r, plots, file=FILES[3])
    print(f"plots in {plots}: " + ", ".join(sorted(name for name in FILES if (plots / name).exists())))


if __name__ == "__main__":
    main()
