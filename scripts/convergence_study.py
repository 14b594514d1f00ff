#!/usr/bin/env python3
"""Step-size convergence, control-period and damping study (docs/measured.md).

Runs `wormtune simulate` on a config at several body steps (control periods, damper
values) and prints
Markdown tables: speed, slip loss, numerical dissipation as a share of the actuator work,
and the change against the finest step. Each row is a mean over runs whose start differs
by 0.1 um (body.start_m = k 1e-7 m): the gait's stick/slip choices are sensitive to
round-off (the more so the smaller the damper), so single runs scatter by up to a few per
cent and compare poorly. The step and period tables use the damper given by --damping
(the default body's 0.1 N s/m); the damper table varies it.
Standard library only.

usage: scripts/convergence_study.py [--wormtune build/cli/wormtune] [--config CONFIG]
                                    [--duration S] [--ensemble N] [--damping C]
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
        summary = json.loads((Path(out) / "summary.json").read_text())
        # The wall time is beside the results, in timing.json.
        summary["wall_time_s"] = json.loads((Path(out) / "timing.json").read_text())["wall_time_s"]
        return summary


def ensemble(wormtune, config, overrides, n):
    """n runs whose start differs by 0.1 um: the gait is sensitive to round-off (single
    runs scatter by up to a few per cent), so each figure is a mean over such runs."""
    return [run(wormtune, config, {**overrides, "body.start_m": k * 1e-7}) for k in range(n)]


def mean_sd(runs, key, scale=1.0):
    """Mean and sd of a metric over runs; None where a run has it null (e.g. the COM never
    reached the narrowing)."""
    if any(r[key] is None for r in runs):
        return None
    values = [r[key] * scale for r in runs]
    mean = sum(values) / len(values)
    sd = (sum((v - mean) ** 2 for v in values) / max(1, len(values) - 1)) ** 0.5
    return mean, sd


def vs(runs, ref, key):
    """Mean difference against the reference rows in per cent, +- its standard error."""
    if mean_sd(runs, key) is None or mean_sd(ref, key) is None or mean_sd(ref, key)[0] == 0:
        return "n/a"
    (m, sd), (mr, sdr) = mean_sd(runs, key), mean_sd(ref, key)
    se = (sd ** 2 / len(runs) + sdr ** 2 / len(ref)) ** 0.5
    return f"{100.0 * (m - mr) / mr:+.1f}% +- {100.0 * se / mr:.1f}%"


def fmt(runs, key, scale, digits):
    if mean_sd(runs, key, scale) is None:
        return "n/a"
    m, sd = mean_sd(runs, key, scale)
    return f"{m:.{digits}f} +- {sd:.{digits}f}"


def numerical_share(runs):
    """The worst run's numerical dissipation as a share of its actuator work."""
    return max(abs(r["numerical_dissipation_J"]) / r["actuator_work_J"] for r in runs)


def step_table(wormtune, config, duration, n, damping):
    steps = [1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5]
    rows = [ensemble(wormtune, config, {"sim.dt_max_s": dt, "sim.event_dt_s": dt, "sim.duration_s": duration,
                                        "body.damping_Ns_per_m": damping}, n)
            for dt in steps]
    ref = rows[-1]
    print(f"\nStep convergence ({config}, {duration} s, damper c = {damping:g}; mean +- sd over {n} starts 0.1 um apart):\n")
    print("| dt_max | speed mm/s | slip loss J | numerical / actuator work (worst) | speed vs finest | slip vs finest | steps | wall s |")
    print("|---|---|---|---|---|---|---|---|")
    for dt, runs in zip(steps, rows):
        print(f"| {dt * 1e3:g} ms | {fmt(runs, 'speed_mps', 1e3, 1)} | {fmt(runs, 'slip_loss_J', 1.0, 3)} "
              f"| {100 * numerical_share(runs):.3f}% | {vs(runs, ref, 'speed_mps')} | {vs(runs, ref, 'slip_loss_J')} "
              f"| {runs[0]['steps']} | {mean_sd(runs, 'wall_time_s')[0]:.2f} |")


def period_table(wormtune, config, duration, n, damping):
    """The control period with the step to match, against the default 1 ms: the faster
    settings an optimiser might use (the controller then also samples its forces less often;
    for the SHC ones that changes the network's own integration, so this is for the sine)."""
    print(f"\nControl period = step ({config}, {duration} s, damper c = {damping:g}; mean +- sd over {n} starts 0.1 um apart):\n")
    print("| period | speed mm/s | slip loss J | COM speed in the narrowing mm/s | speed vs 1 ms | slip vs 1 ms "
          "| narrowing speed vs 1 ms | numerical / actuator work (worst) |")
    print("|---|---|---|---|---|---|---|---|")
    ref = None
    for period in [1e-3, 2e-3, 4e-3, 8e-3, 1.6e-2]:
        runs = ensemble(wormtune, config, {"sim.control_dt_s": period, "sim.dt_max_s": period,
                                           "sim.event_dt_s": period, "output.every_s": period, "sim.duration_s": duration,
                                           "body.damping_Ns_per_m": damping}, n)
        ref = ref or runs  # the first row, the default 1 ms
        print(f"| {period * 1e3:g} ms | {fmt(runs, 'speed_mps', 1e3, 1)} | {fmt(runs, 'slip_loss_J', 1.0, 3)} "
              f"| {fmt(runs, 'speed_narrowing_mps', 1e3, 1)} | {vs(runs, ref, 'speed_mps')} "
              f"| {vs(runs, ref, 'slip_loss_J')} | {vs(runs, ref, 'speed_narrowing_mps')} "
              f"| {100 * numerical_share(runs):.4f}% |")


def damping_table(wormtune, config, duration, n):
    print(f"\nDamper study ({config}, {duration} s, dt_max 1 ms vs 0.25 ms; mean +- sd over {n} starts 0.1 um apart):\n")
    print("| c N s/m | speed mm/s | slip loss J | damper loss J | slip at 0.25 ms (vs 1 ms) | damper / actuator work |")
    print("|---|---|---|---|---|---|")
    for c in [0.0, 0.1, 0.3, 1.0, 3.0]:
        base = {"body.damping_Ns_per_m": c, "sim.duration_s": duration}
        coarse = ensemble(wormtune, config, base, n)
        fine = ensemble(wormtune, config, {**base, "sim.dt_max_s": 2.5e-4, "sim.event_dt_s": 2.5e-4}, n)
        share = mean_sd(coarse, "damper_loss_J")[0] / mean_sd(coarse, "actuator_work_J")[0]
        print(f"| {c:g} | {fmt(coarse, 'speed_mps', 1e3, 1)} | {fmt(coarse, 'slip_loss_J', 1.0, 3)} "
              f"| {mean_sd(coarse, 'damper_loss_J')[0]:.3f} | {fmt(fine, 'slip_loss_J', 1.0, 3)} "
              f"({vs(fine, coarse, 'slip_loss_J')}) | {100 * share:.1f}% |")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--wormtune", default="build/cli/wormtune")
    p.add_argument("--config", default="configs/paper_sine_narrowing.yaml")
    p.add_argument("--duration", type=float, default=8.0)
    p.add_argument("--ensemble", type=int, default=8, help="runs per row, starts 0.1 um apart (default 8)")
    p.add_argument("--damping", type=float, default=0.1, help="damper of the step and period tables, N s/m (default 0.1)")
    args = p.parse_args()
    step_table(args.wormtune, args.config, args.duration, args.ensemble, args.damping)
    period_table(args.wormtune, args.config, args.duration, args.ensemble, args.damping)
    damping_table(args.wormtune, args.config, args.duration, args.ensemble)


if __name__ == "__main__":
    main()
