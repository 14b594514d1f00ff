#!/usr/bin/env python3
"""Step-size convergence and damping study for the README.

Runs `wormtune simulate` on a config at several body steps (and damper values) and prints
Markdown tables: speed, slip loss, numerical dissipation as a share of the actuator work,
and the change against the finest step. Standard library only.

usage: scripts/convergence_study.py [--wormtune build/cli/wormtune] [--config CONFIG]
"""
import argparse
import json
import subprocess
import tempfile
from pathlib import Path


def run(wormtune, config, overrides):
    with tempfile.TemporaryDirectory() as out:
        cmd = [wormtune, "simulate", config, "--quiet", "--out", out]
        for key, value in overrides.items():
            cmd += ["--set", f"{key}={value}"]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        return json.loads((Path(out) / "summary.json").read_text())


def pct(a, b):
    return f"{100.0 * (a - b) / b:+.1f}%"


def step_table(wormtune, config, duration):
    steps = [1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5]
    rows = [run(wormtune, config, {"sim.dt_max_s": dt, "sim.event_dt_s": dt, "sim.duration_s": duration})
            for dt in steps]
    ref = rows[-1]
    print(f"\nStep convergence ({config}, {duration} s, damper c = 0):\n")
    print("| dt_max | speed mm/s | slip loss J | numerical / actuator work | speed vs finest | slip vs finest | steps | wall s |")
    print("|---|---|---|---|---|---|---|---|")
    for dt, s in zip(steps, rows):
        share = s["numerical_dissipation_J"] / s["actuator_work_J"]
        print(f"| {dt * 1e3:g} ms | {s['speed_mps'] * 1e3:.1f} | {s['slip_loss_J']:.3f} | {100 * share:.3f}% "
              f"| {pct(s['speed_mps'], ref['speed_mps'])} | {pct(s['slip_loss_J'], ref['slip_loss_J'])} "
              f"| {s['steps']} | {s['wall_time_s']:.2f} |")


def damping_table(wormtune, config, duration):
    print(f"\nDamper study ({config}, {duration} s, dt_max 1 ms vs 0.25 ms):\n")
    print("| c N s/m | speed mm/s | slip loss J | damper loss J | slip at 0.25 ms | damper / actuator work |")
    print("|---|---|---|---|---|---|")
    for c in [0.0, 0.1, 0.3, 1.0, 3.0]:
        base = {"body.damping_Ns_per_m": c, "sim.duration_s": duration}
        s = run(wormtune, config, base)
        fine = run(wormtune, config, {**base, "sim.dt_max_s": 2.5e-4, "sim.event_dt_s": 2.5e-4})
        print(f"| {c:g} | {s['speed_mps'] * 1e3:.1f} | {s['slip_loss_J']:.3f} | {s['damper_loss_J']:.3f} "
              f"| {fine['slip_loss_J']:.3f} ({pct(fine['slip_loss_J'], s['slip_loss_J'])}) "
              f"| {100 * s['damper_loss_J'] / s['actuator_work_J']:.1f}% |")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--wormtune", default="build/cli/wormtune")
    p.add_argument("--config", default="configs/paper_sine_narrowing.yaml")
    p.add_argument("--duration", type=float, default=8.0)
    args = p.parse_args()
    step_table(args.wormtune, args.config, args.duration)
    damping_table(args.wormtune, args.config, args.duration)


if __name__ == "__main__":
    main()
