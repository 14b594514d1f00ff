#!/usr/bin/python3
"""Tables for results/tune/claim.md from the tuning runs' tune.json files.

Usage: /usr/bin/python3 scripts/tune_claim.py [DIR]   (DIR default: results/tune)

Reads DIR/{sine_a,shc_c,shc_b}/tune.json (whichever exist) and prints Markdown: each
job's start and best per scenario (slip loss per metre and speed, mean +- sd over the
seeds), on the tuning scenarios, on fresh seeds and on the held-out scenarios, at a 4x
finer step; then the C/A and C/B slip-loss ratios of the tuned (and the untuned)
controllers per scenario, with a standard error propagated from the seed spreads
(sd / sqrt(n) of each mean). It reads only what wormtune wrote.
"""
import json
import math
import sys
from pathlib import Path

JOBS = {"sine_a": "A (sine)", "shc_c": "C (SHC + feedback)", "shc_b": "B (SHC)"}


def cell(metric, digits, scale=1.0):
    m, sd = metric["mean"], metric["sd"]
    if m is None:
        return "n/a"
    text = f"{m * scale:.{digits}f}"
    return text + (f" ± {sd * scale:.{digits}f}" if sd is not None else "")


def scenario_rows(label, evaluation):
    rows = []
    for s in evaluation["scenarios"]:
        m = s["metrics"]
        rows.append(f"| {label} | {s['name']} | {s['ok']}/{s['runs']} | {cell(m['slip_loss_per_m'], 2)} | "
                    f"{cell(m['speed'], 0, 1e3)} |")
    return rows


def job_table(name, t):
    out = [f"### {JOBS[name]}: `{name}` ({t['evaluations']} evaluations, {t['failed']} failed; " +
           ", ".join(f"{s['stage']} {s['algorithm']}{' in AUGLAG' if s['auglag'] else ''}: {s['result']}"
                     for s in t["stages"]) + ")", "",
           "| point | scenario | runs ok | slip loss per m (J/m) | speed (mm/s) |", "| --- | --- | --- | --- | --- |"]
    for which in ("start", "best"):
        out += scenario_rows(f"{which} (objective {t[which]['objective']:.4g})", t[which])
    rob = t.get("robustness") or {}
    for key, label in (("fresh_seeds", "fresh seeds"), ("held_out", "held out"), ("finer_step", "dt / 4")):
        if rob.get(key):
            for which in ("start", "best"):
                out += scenario_rows(f"{which}, {label} ({rob[key][which]['objective']:.4g})", rob[key][which])
    params = t["best"]["parameters"]
    out += ["", "Best parameters (start in brackets): " + ", ".join(
        f"`{k}` = {v:.4g} ({t['start']['parameters'][k]:.4g})" for k, v in params.items()), ""]
    return out


def ratio(num, den):
    """num/den of two scenario results' slip loss per metre, with its propagated standard error."""
    a, b = num["metrics"]["slip_loss_per_m"], den["metrics"]["slip_loss_per_m"]
    if a["mean"] is None or b["mean"] is None:
        return "n/a"
    r = a["mean"] / b["mean"]
    rel = 0.0
    for s, n in ((a, num["runs"]), (b, den["runs"])):
        if s["sd"] is not None and n > 1:
            rel += (s["sd"] / s["mean"]) ** 2 / n
    return f"{r:.2f} ± {r * math.sqrt(rel):.2f}"


def ratio_table(t, top, bottom):
    out = [f"| {top}/{bottom} slip loss per m | scenario | tuned (tuning seeds) | tuned (fresh seeds) | untuned (tuning seeds) |",
           "| --- | --- | --- | --- | --- |"]
    for i, s in enumerate(t[top]["best"]["scenarios"]):
        fresh = ""
        if t[top]["robustness"] and t[bottom]["robustness"] and t[top]["robustness"].get("fresh_seeds"):
            fresh = ratio(t[top]["robustness"]["fresh_seeds"]["best"]["scenarios"][i],
                          t[bottom]["robustness"]["fresh_seeds"]["best"]["scenarios"][i])
        out.append(f"| | {s['name']} | {ratio(s, t[bottom]['best']['scenarios'][i])} | {fresh} | "
                   f"{ratio(t[top]['start']['scenarios'][i], t[bottom]['start']['scenarios'][i])} |")
    held = [t[j]["robustness"]["held_out"] if t[j]["robustness"] else None for j in (top, bottom)]
    if all(held):
        for i, s in enumerate(held[0]["best"]["scenarios"]):
            out.append(f"| | {s['name']} (held out) | {ratio(s, held[1]['best']['scenarios'][i])} | | "
                       f"{ratio(held[0]['start']['scenarios'][i], held[1]['start']['scenarios'][i])} |")
    return out + [""]


def main():
    if len(sys.argv) > 1 and sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return
    root = Path(sys.argv[1] if len(sys.argv) > 1 else "results/tune")
    t = {n: json.loads((root / n / "tune.json").read_text()) for n in JOBS if (root / n / "tune.json").is_file()}
    lines = []
    for name in JOBS:
        if name in t:
            lines += job_table(name, t[name])
    for top, bottom in (("shc_c", "sine_a"), ("shc_c", "shc_b")):
        if top in t and bottom in t and t[top]["status"] == t[bottom]["status"] == "finished":
            lines += ratio_table(t, top, bottom)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
