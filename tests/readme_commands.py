#!/usr/bin/python3
"""Runs the README's command examples, at a small scale, so that the README cannot rot.

Every line of the README's ```sh blocks that starts with `wormtune` or `python3 scripts/`
is run in order, in a scratch directory that links the repository's configs/ and scripts/
and its committed results (read only), with `wormtune` the build's binary. Each command
gets the small-scale arguments of SCALE appended (a later --set wins over the README's);
a subcommand that SCALE does not know fails the test, so a new example needs an entry
here. An example that writes must say --out results/try/...: examples never write over
the committed results. Exit 0 when every command exits 0.

  tests/readme_commands.py --wormtune build/cli/wormtune --repo . --work DIR
"""
import argparse
import os
import re
import shlex
import shutil
import subprocess
import sys

# Appended to each subcommand's README line: the same command, a fraction of the work.
SCALE = {
    "--help": [],
    "--version": [],
    "simulate": ["--set", "sim.duration_s=0.3", "--quiet"],
    "reproduce": ["--no-plots", "--quiet"],
    "tune": ["--set", "stop.evaluations=2", "--set", "polish.evaluations=1",
             "--set", "seeds=[1]", "--set", "robustness.seeds=[101]",
             "--set", "robustness.finer_step=false", "--set", "validation.seeds=[201]",
             "--set", "validation.top=2", "--no-plots", "--quiet"],
    "fit-sine": ["--set", "sim.duration_s=7", "--quiet"],
    "gait": ["--set", "knots=30", "--set", "starts.perturbed=0",
             "--set", "starts.controller_A=false", "--quiet"],
    "compare": [],
    "sweep": ["--no-plots", "--quiet"],
    "shc-analyze": ["--sim-time", "3"],
    "config": [],
    "bench": ["--repeats", "1", "--sizes", "12", "--duration", "0.3", "--narrowings", "10", "--skip-objective"],
}
# Subcommands that write result directories: their examples must name a scratch --out.
WRITES = {"simulate", "reproduce", "tune", "fit-sine", "gait", "compare", "sweep"}


def readme_commands(path):
    """The README's example command lines, comments stripped, in order."""
    commands, in_sh = [], False
    for line in open(path, encoding="utf-8"):
        if line.startswith("```"):
            in_sh = line.strip() == "```sh" and not in_sh
            continue
        if in_sh:
            text = re.sub(r"\s+#.*$", "", line).strip()
            if text.startswith("wormtune") or text.startswith("python3 scripts/"):
                commands.append(text)
    return commands


def scratch(repo, work):
    """A working directory with the repository's inputs linked in and results/try/ empty."""
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "results", "try"))
    for name in ("configs", "scripts"):
        os.symlink(os.path.join(repo, name), os.path.join(work, name))
    for name in ("reproduce", "tune", "gait", "compare"):
        os.symlink(os.path.join(repo, "results", name), os.path.join(work, "results", name))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--wormtune", required=True)
    parser.add_argument("--repo", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--readme", help="the file to read the commands from (default: the repo's README.md)")
    parser.add_argument("--no-pagmo", action="store_true",
                        help="a build without pagmo2: tune examples run GN_ISRES in place of their population method")
    args = parser.parse_args()
    repo = os.path.abspath(args.repo)
    commands = readme_commands(args.readme or os.path.join(repo, "README.md"))
    if not commands:
        print("FAIL: no example commands found")
        return 1
    scratch(repo, args.work)
    failures = 0
    for text in commands:
        argv = shlex.split(text)
        if argv[0] == "wormtune":
            sub = argv[1] if len(argv) > 1 else ""
            if sub not in SCALE:
                print(f"FAIL: {text}\n  tests/readme_commands.py has no small scale for '{sub}'")
                failures += 1
                continue
            if sub in WRITES and "--out" not in argv:
                print(f"FAIL: {text}\n  an example that writes must name --out results/try/...")
                failures += 1
                continue
            if "--out" in argv and not argv[argv.index("--out") + 1].startswith("results/try/"):
                print(f"FAIL: {text}\n  its --out is not under results/try/")
                failures += 1
                continue
            argv = [os.path.abspath(args.wormtune)] + argv[1:] + SCALE[sub]
            if sub == "tune" and args.no_pagmo:
                argv += ["--set", "algorithm={name: GN_ISRES, seed: 1}"]
        else:
            argv = ["/usr/bin/python3"] + argv[1:]
        done = subprocess.run(argv, cwd=args.work, capture_output=True, text=True)
        status = "ok" if done.returncode == 0 else f"FAIL (exit {done.returncode})"
        print(f"{status}: {text}")
        if done.returncode != 0:
            failures += 1
            print("  ran: " + shlex.join(argv))
            print("  " + (done.stderr.strip() or done.stdout.strip())[-2000:].replace("\n", "\n  "))
    print(f"{len(commands) - failures} of {len(commands)} README commands passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
