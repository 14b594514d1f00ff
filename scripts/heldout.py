#!/usr/bin/python3
"""A controller on a robust job's held-out draws: the runs the job's robustness stage makes
(its `robustness.seeds`, e.g. the 100 draws of configs/tune/robust_*.yaml), made for any
controller, so that the paper's and the four-pipe-tuned controllers are checked on the same
pipes as the robustly tuned ones.

Usage: /usr/bin/python3 scripts/heldout.py JOB NAME [--config CONFIG] [--jobs N] [--no-plots]
                                           [--out DIR] [--wormtune PATH] [--set KEY=VALUE ...]

  JOB     a tuning job with a random: scenario and robustness.seeds (configs/tune/robust_shc_c.yaml)
  NAME    the output's name: DIR/NAME/ (DIR default results/tune/heldout)
  CONFIG  a config (e.g. results/tune/shc_c/best_config.yaml) whose controller section
          replaces the job base's controller; everything else (body, sim, the draws) is the
          job's. Without it: the job's own start (for the shipped robust jobs, the paper's gains).
  --set   more job keys, as `wormtune tune --set` takes them

It runs `wormtune tune JOB --set stop.evaluations=0 --set validation=null` with the
controller's keys set one by one (`--set base.controller.<key>=<value>`) and the job's
parameters starting at the config's values (`--set parameters=[...]`): the start alone is
evaluated on the job's tuning draws, then the robustness stage runs it on the held-out draws.
DIR/NAME/ is then a tune directory: robustness_fresh_seeds_runs.csv holds every held-out
run (its rows under point "start"; "best" is the same point), draws/ every draw, tune.json
the summary. It is checked that the controller tune ran is CONFIG's, and DIR/NAME/heldout.json
records the job, the config and the command. Resumable like any tune (run it again). The
job's parameters must hold CONFIG's values within their bounds (a tuned config of the same
controller does).
"""
import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent


def flattened(section, prefix, files_from):
    """`key=value` for every scalar of a config section, in the config's own spelling; a
    file key's relative path (it counts from the config's directory, `files_from`) made to
    count from the current directory, as tune reads a --set value."""
    out = []
    for key, value in section.items():
        name = f"{prefix}.{key}"
        if isinstance(value, dict):
            out += flattened(value, name, files_from)
        elif key in ("file", "start_file") and value and not os.path.isabs(value):
            out.append(f"{name}={os.path.relpath(files_from / value)}")
        elif isinstance(value, bool):
            out.append(f"{name}={'true' if value else 'false'}")
        elif isinstance(value, float):
            out.append(f"{name}={value!r}")
        elif isinstance(value, (list, str)) and not value or isinstance(value, list):
            out.append(f"{name}={json.dumps(value)}")  # "" and [] as YAML reads them
        else:
            out.append(f"{name}={value}")
    return out


def parameters(job, config):
    """The job's parameters, each starting at the config's value (a job may give a start of
    its own, which would otherwise win over the base's value)."""
    out = []
    for p in yaml.safe_load(job.read_text())["parameters"]:
        value = config
        for part in p["key"].split("."):
            value = value.get(part) if isinstance(value, dict) else None
        if p["key"].startswith("controller.") and isinstance(value, (int, float)):
            p = dict(p, start=value)
        out.append(p)
    return out


def differences(wanted, ran, prefix):
    """The keys of `wanted` whose value `ran` does not hold (`ran` may have more: the
    sections of controllers newer than the config)."""
    if isinstance(wanted, dict) and isinstance(ran, dict):
        return [d for k, v in wanted.items() for d in differences(v, ran.get(k), f"{prefix}.{k}")]
    return [] if wanted == ran else [prefix]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("job", type=Path)
    parser.add_argument("name")
    parser.add_argument("--config", type=Path)
    parser.add_argument("--jobs", type=int, default=2)
    # Relative, so that the configs tune writes there name no absolute path.
    parser.add_argument("--out", type=Path, default=Path(os.path.relpath(ROOT / "results/tune/heldout")))
    parser.add_argument("--wormtune", type=Path, default=ROOT / "build/cli/wormtune")
    parser.add_argument("--set", dest="sets", action="append", default=[])
    parser.add_argument("--no-plots", action="store_true", help="no plots (tune's --no-plots)")
    args = parser.parse_args()
    if not args.wormtune.is_file():
        sys.exit(f"heldout.py: no {args.wormtune}; build it with scripts/build.sh wormtune")
    controller = None
    if args.config:
        config = yaml.safe_load(args.config.read_text())
        if not isinstance(config, dict) or not isinstance(config.get("controller"), dict):
            sys.exit(f"heldout.py: {args.config} has no controller section")
        controller = config["controller"]
    out = args.out / args.name
    command = [str(args.wormtune), "tune", str(args.job), "--out", str(out), "--jobs", str(args.jobs),
               "--set", "stop.evaluations=0", "--set", "validation=null"] + (["--no-plots"] if args.no_plots else [])
    sets = []
    if controller:
        sets = flattened(controller, "base.controller", args.config.parent) + [f"parameters={json.dumps(parameters(args.job, config))}"]
    for s in sets + args.sets:
        command += ["--set", s]
    print("heldout.py: " + " ".join(command), file=sys.stderr)
    done = subprocess.run(command)
    # Exit 3: the start missed the job's constraints on its tuning draws (it may fail one).
    if done.returncode not in (0, 3):
        sys.exit(done.returncode)
    summary = json.loads((out / "tune.json").read_text())
    if summary["status"] != "finished":
        sys.exit(f"heldout.py: {out} is {summary['status']}; run it again to resume")
    ran = yaml.safe_load(summary["job"]["base"])["controller"]
    if controller is not None and (differ := differences(controller, ran, "controller")):
        sys.exit(f"heldout.py: the controller tune ran is not {args.config}'s ({', '.join(differ)} differ)")
    (out / "heldout.json").write_text(json.dumps(
        {"job": str(args.job), "config": str(args.config) if args.config else None, "command": command[1:]},
        indent=2) + "\n")
    check = (summary["robustness"] or {}).get("fresh_seeds")
    if not check:
        sys.exit(f"heldout.py: {args.job} has no robustness.seeds: no held-out draws to run")
    start = check["start"]
    ok = sum(s["ok"] for s in start["scenarios"])
    runs = sum(s["runs"] for s in start["scenarios"])
    print(f"heldout.py: {args.name}: {ok}/{runs} held-out runs passed; every run in {out / check['runs']}")


if __name__ == "__main__":
    main()
