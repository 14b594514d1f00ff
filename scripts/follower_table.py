#!/usr/bin/python3
"""The table and plots of controller D's held-out evaluation (docs/follower.md): reads the
reproduce outputs of configs/follower_heldout*.yaml and writes OUT/table.md, table.json and
OUT/plots/ (bars per controller with the goal's lines; D against tuned C per pipe).

Usage: /usr/bin/python3 scripts/follower_table.py OUT REPRODUCE_DIR...

A run passes if it ended ok with the head out of the pipe's far end within the trial
(sim.duration_s); speeds and per-metre figures are means over the runs that ended ok.
"""
import json
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import yaml

ORDER = ["A", "B", "C", "C_tuned", "replay", "replay_follower", "D"]
GOAL_STRAIGHT, GOAL_MEAN = 0.162, 0.8 * 0.171


def runs(dirs):
    for d in dirs:
        for run in sorted(Path(d).iterdir()):
            summary = run / "summary.json"
            if not summary.is_file():
                continue
            s = json.loads(summary.read_text())
            config = yaml.safe_load((run / "config.resolved.yaml").read_text())
            entry, rest = run.name.split("_seed", 1)
            seed, pipe = rest.split("_", 1)
            ok = s["status"] == "ok"
            distance = s.get("distance_m") or 0.0
            yield {"entry": entry, "seed": int(seed), "pipe": f"{Path(d).name}/{pipe}", "ok": ok,
                   "version": s["wormtune_version"],
                   "passed": ok and s["sim_time_s"] < config["sim"]["duration_s"] - 1e-9,
                   "speed": s.get("speed_mps"), "straight": s.get("speed_straight_mps"),
                   "slip_per_m": s["slip_loss_J"] / distance if ok and distance > 0 else None,
                   "work_per_m": s["actuator_positive_work_J"] / distance if ok and distance > 0 else None}


def pipe_label(pipe):
    """"follower_heldout_mu_minus20/p01" -> "mu -20% p01": the three plans' pipes share names."""
    plan, name = pipe.split("/")
    return {"follower_heldout_mu_minus20": "mu -20% ", "follower_heldout_mu_plus20": "mu +20% "}.get(plan, "") + name


def mean(values):
    values = [v for v in values if v is not None]
    return sum(values) / len(values) if values else None


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    rows = list(runs(sys.argv[2:]))
    versions = sorted({r["version"] for r in rows})
    if len(versions) != 1:
        sys.exit(f"follower_table.py: the runs were made by wormtune {', '.join(versions) or 'none'}: one version per table")
    table = {}
    for e in ORDER:
        mine = [r for r in rows if r["entry"] == e]
        if not mine:
            continue
        table[e] = {"runs": len(mine), "pass_rate": sum(r["passed"] for r in mine) / len(mine),
                    "speed_mps": mean(r["speed"] for r in mine if r["ok"]),
                    "speed_straight_mps": mean(r["straight"] for r in mine if r["ok"]),
                    "slip_loss_per_m_J": mean(r["slip_per_m"] for r in mine),
                    "positive_work_per_m_J": mean(r["work_per_m"] for r in mine)}
    pipes = sorted({r["pipe"] for r in rows})
    per_pipe = {p: {e: mean(r["slip_per_m"] for r in rows if r["entry"] == e and r["pipe"] == p)
                    for e in ("C_tuned", "D")} for p in pipes}
    d_straight = {p: mean(r["straight"] for r in rows if r["entry"] == "D" and r["pipe"] == p and r["ok"]) for p in pipes}
    # The goal's straight-part speed is the runs' mean; this is how it spreads over the runs.
    by_run = sorted(r["straight"] for r in rows if r["entry"] == "D" and r["ok"] and r["straight"] is not None)
    spread = {"runs": len(by_run), "below_162": sum(v < GOAL_STRAIGHT for v in by_run),
              "lowest_mps": by_run[0], "median_mps": (by_run[(len(by_run) - 1) // 2] + by_run[len(by_run) // 2]) / 2} if by_run else None
    d, c = table.get("D"), table.get("C_tuned")
    goal = None
    if d and c:
        # The means over the runs, and whether every pipe (its runs' mean) holds them too.
        goal = {"passes_every_pipe": d["pass_rate"] == 1.0,
                "mean_straight_speed_at_least_162": (d["speed_straight_mps"] or 0) >= GOAL_STRAIGHT,
                "every_pipe_straight_speed_at_least_162": all((d_straight[p] or 0) >= GOAL_STRAIGHT for p in pipes),
                "mean_speed_at_least_137": (d["speed_mps"] or 0) >= GOAL_MEAN,
                "slip_at_most_quarter_of_tuned_C": d["slip_loss_per_m_J"] <= 0.25 * c["slip_loss_per_m_J"],
                "every_pipe_slip_at_most_quarter_of_tuned_C": all(v["D"] <= 0.25 * v["C_tuned"] for v in per_pipe.values())}
    out.mkdir(parents=True, exist_ok=True)
    (out / "table.json").write_text(json.dumps({"wormtune_version": versions[0], "controllers": table, "per_pipe_slip_per_m": per_pipe,
                                                "per_pipe_D_straight_speed_mps": d_straight, "D_straight_speed_by_run": spread,
                                                "goal": goal, "pipes": len(pipes)}, indent=1) + "\n")
    fmt = lambda v, k=1: "n/a" if v is None else f"{v:.{k}f}"
    lines = [f"Held-out evaluation of controller D: {len(pipes)} pipes x 2 seeds (301, 302), "
             f"configs/follower_heldout*.yaml (scripts/follower_table.py), wormtune {versions[0]}", "",
             "| controller | runs | pass rate | speed mm/s | straight-part speed mm/s | slip loss J/m | positive actuator work J/m |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for e, t in table.items():
        lines.append(f"| {e} | {t['runs']} | {t['pass_rate']:.2f} | {fmt(t['speed_mps'] and 1e3 * t['speed_mps'])} | "
                     f"{fmt(t['speed_straight_mps'] and 1e3 * t['speed_straight_mps'])} | {fmt(t['slip_loss_per_m_J'], 2)} | "
                     f"{fmt(t['positive_work_per_m_J'])} |")
    if goal:
        lines += ["", "Goal: " + ", ".join(f"{k} {'yes' if v else 'NO'}" for k, v in goal.items())]
    if spread:
        slow = sum((v or 0) < GOAL_STRAIGHT for v in d_straight.values())
        lines += ["", f"D's straight-part speed by run: median {1e3 * spread['median_mps']:.1f} mm/s, "
                      f"lowest {1e3 * spread['lowest_mps']:.1f}; {spread['below_162']} of {spread['runs']} runs "
                      f"and {slow} of {len(pipes)} pipes below 162"]
    if d and c:
        over = sum(v["D"] > 0.25 * v["C_tuned"] for v in per_pipe.values())
        lines += ["", f"D's slip by pipe: above a quarter of tuned C's in {over} of {len(pipes)} pipes, "
                      f"at most {max(v['D'] / v['C_tuned'] for v in per_pipe.values()):.2f} of it"]
    lines += ["", "| pipe | tuned C slip J/m | D slip J/m | D straight-part speed mm/s |", "| --- | --- | --- | --- |"]
    lines += [f"| {p} | {fmt(v['C_tuned'], 2)} | {fmt(v['D'], 2)} | {fmt(d_straight[p] and 1e3 * d_straight[p])} |"
              for p, v in per_pipe.items()]
    (out / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))

    plots = out / "plots"
    plots.mkdir(exist_ok=True)
    names = list(table)
    quarter = 0.25 * c["slip_loss_per_m_J"] if c else None
    fig, axes = plt.subplots(1, 5, figsize=(20, 4), constrained_layout=True)
    for ax, (key, label, scale, line) in zip(axes, [
            ("speed_mps", "speed (mm/s)", 1e3, (GOAL_MEAN * 1e3, "goal: 137")),
            ("speed_straight_mps", "straight-part speed (mm/s)", 1e3, (GOAL_STRAIGHT * 1e3, "goal: 162")),
            ("slip_loss_per_m_J", "slip loss (J/m)", 1, quarter and (quarter, "goal: a quarter of tuned C's")),
            ("positive_work_per_m_J", "positive actuator work (J/m)", 1, None),
            ("pass_rate", "pass rate", 1, (1.0, "goal: every pipe"))]):
        ax.bar(names, [(table[n][key] or 0) * scale for n in names], color=[f"C{i}" for i in range(len(names))])
        if key in ("speed_mps", "speed_straight_mps"):  # every run, not only the mean
            per_run = {"speed_mps": "speed", "speed_straight_mps": "straight"}[key]
            for i, n in enumerate(names):
                values = [scale * r[per_run] for r in rows if r["entry"] == n and r["ok"] and r[per_run] is not None]
                ax.plot([i] * len(values), values, "k.", markersize=3, alpha=0.5)
        if line:
            ax.axhline(line[0], color="k", linestyle="--", linewidth=1, label=line[1])
            ax.legend(loc="lower right", fontsize=8)
        ax.set_title(label)
        plt.setp(ax.get_xticklabels(), rotation=35, ha="right", rotation_mode="anchor")
    fig.suptitle("Held-out pipes: the paper's controllers, tuned C, the open-loop replay and D")
    fig.savefig(plots / "controllers.png", dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(12, 4), constrained_layout=True)
    x = range(len(pipes))
    ax.bar([i - 0.2 for i in x], [per_pipe[p]["C_tuned"] or 0 for p in pipes], 0.4, label="tuned C")
    ax.bar([i + 0.2 for i in x], [per_pipe[p]["D"] or 0 for p in pipes], 0.4, label="D")
    ax.set_xticks(list(x), [pipe_label(p) for p in pipes], rotation=90)
    ax.set_ylabel("slip loss (J/m)")
    ax.legend()
    fig.savefig(plots / "slip_per_pipe.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
