#!/usr/bin/python3
"""Tests of the robust-tuning scripts (scripts/heldout.py, robust_claim.py, algorithm_table.py).

  robust_scripts.py synthetic WORK
      robust_claim.py and algorithm_table.py on small hand-made directories whose numbers are
      known: pass rates, the mean and CVaR 10% of the passing runs (alpha n = 1.9: the worst
      run and 0.9 of the next), the failing draw with its narrowing; the median and range over
      seeds, and the points each run needed to reach GN_ISRES's median final value.
  robust_scripts.py ci WORK --wormtune PATH --fixture DIR
      on the CI job configs/ci/tune_random.yaml, whose finished run is DIR: heldout.py with
      DIR/best_config.yaml gives every held-out run of DIR's answer again, to the bit;
      robust_claim.py reads the two; algorithm_table.py reads two small runs with validation.
  robust_scripts.py committed WORK
      the tables of the committed results/tune/robust_claim.md are robust_claim.py's output
      on the committed results/tune (WORK unused).
Prints "robust scripts: ... passed" or fails with what differed.
"""
import argparse
import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PYTHON = sys.executable


def script(name, *args):
    done = subprocess.run([PYTHON, str(ROOT / "scripts" / name), *map(str, args)], capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"FAIL: {name} {' '.join(map(str, args))} exited {done.returncode}:\n{done.stdout}{done.stderr}")
    return done.stdout


def expect(text, *lines):
    for line in lines:
        if line not in text:
            sys.exit(f"FAIL: expected the line\n  {line}\nin\n{text}")


def write_csv(path, header, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


RUNS_HEADER = ["evaluation", "point", "run", "scenario", "seed", "success", "status", "distance_m", "progress",
               "slip_loss_per_m", "cot_steady", "cot_max", "speed", "actuator_work_per_m",
               "actuator_positive_work_per_m", "failure"]
DRAWS_HEADER = ["set", "run", "file", "scenario", "seed", "length_m", "radius_m", "narrowings", "narrowest_radius_m",
                "narrowest_length_m", "widenings", "features", "mu_static", "mu_kinetic", "node_mass_kg", "spring_K_N",
                "torsion_k_Nm_per_rad", "start_m"]


def robust_dir(path, best_fails, seed=1, with_draws=True):
    """A robust job's files: 20 held-out draws whose slip loss is 1..20 J/m at 0.1 m/s; the
    start passes all, the best fails the draws in best_fails; draw 20 narrows to 24.5 mm.
    seed: the job's algorithm seed; with_draws: whether draws/ is there."""
    runs = []
    for index, point, fails in ((0, "best", best_fails), (1, "start", ())):
        for k in range(1, 21):
            failed = k in fails
            runs.append([index, point, f"d{k}", "pipes", k, 0 if failed else 1, "ok", 1.5, 0.75, k, "", "", 0.1, 1,
                         1, f"pipes seed {k}: did not pass the narrowing" if failed else ""])
    write_csv(path / "robustness_fresh_seeds_runs.csv", RUNS_HEADER, runs)
    draws = [["fresh_seeds", f"d{k}", f"fresh_seeds/d{k}.yaml", "pipes", k, 2.0, 0.038,
              1 if k == 20 else 0, 0.0245 if k == 20 else "", 0.3 if k == 20 else "", 0,
              "1+0.3@0.0245" if k == 20 else "", 0.12, 0.1, 0.1, 13, 1, 0] for k in range(1, 21)]
    if with_draws:
        write_csv(path / "draws" / "draws.csv", DRAWS_HEADER, draws)
    check = {"runs": "robustness_fresh_seeds_runs.csv", "best": {"parameters": {}}, "start": {"parameters": {}}}
    (path / "tune.json").write_text(json.dumps({"robustness": {"fresh_seeds": check}, "job": {"algorithm_seed": seed}}))


def algorithm_dir(path, algorithm, seed, objectives, best, validation):
    """A compare_algorithms.sh run: evaluations.csv's rows (None: an infeasible point)."""
    write_csv(path / "evaluations.csv", ["index", "stage", "status", "feasible", "objective"],
              [[i, "global", "ok", 0 if o is None else 1, 5.0 if o is None else o] for i, o in enumerate(objectives)])
    top = [{"tuning": {"objective": best, "feasible": True}, "validation": {"objective": validation + 1, "feasible": True}},
           {"tuning": {"objective": best + 0.1, "feasible": True}, "validation": {"objective": validation, "feasible": True}}]
    (path / "tune.json").write_text(json.dumps({
        "status": "finished", "evaluations": len(objectives), "validation": {"chosen": 1, "top": top},
        "job": {"algorithm": {"algorithm": algorithm}, "algorithm_seed": seed}}))


def synthetic(work):
    shutil.rmtree(work, ignore_errors=True)
    robust_dir(work / "robust_sine_a", best_fails=(20,))
    robust_dir(work / "heldout" / "sine_a", best_fails=())
    robust_dir(work / "robust_seeds" / "sine_a_seed2", best_fails=(19, 20), seed=2, with_draws=False)
    text = script("robust_claim.py", work)
    expect(text, "| A (sine) | paper's gains | 20/20 | 1.00 | 10.50 | 19.50 | 100 |",  # CVaR: (20 + 19) / 2
           "| A (sine) | tuned on the four pipes | 20/20 | 1.00 | 10.50 | 19.50 | 100 |",
           "| A (sine) | tuned robustly | 19/20 | 0.95 | 10.00 | 18.53 | 100 |",  # (19 + 0.9 x 18) / 1.9
           "| B (SHC) | paper's gains | not run | | | | |",
           "### The held-out draws some controller fails (1 of 20)",
           "| d20 | 2.00 m; 24.5 mm x 0.30 m at 1.00 m | 0.120, 0.100 | A robust: did not pass the narrowing |",
           "| A (sine) | tuned robustly | 19/19 | 0/0 | 0/0 | 0/0 | 0/1 |",
           "| A (sine) | 1 | 19/20 | 0.95 | 10.00 | 18.53 | 100 |",  # the optimiser seeds' table
           "| A (sine) | 2 | 18/20 | 0.90 | 9.50 | 17.56 | 100 |")  # (18 + 0.8 x 17) / 1.8
    # Other draws in one directory: refused.
    rows = (work / "heldout" / "sine_a" / "draws" / "draws.csv").read_text().replace("1+0.3@0.0245", "1+0.3@0.025")
    (work / "heldout" / "sine_a" / "draws" / "draws.csv").write_text(rows)
    done = subprocess.run([PYTHON, str(ROOT / "scripts/robust_claim.py"), str(work)], capture_output=True, text=True)
    if done.returncode == 0 or "ran other held-out draws" not in done.stderr:
        sys.exit(f"FAIL: robust_claim.py took directories of other draws:\n{done.stderr}")

    algorithms = work / "algorithms"
    for seed, best in ((1, 3.0), (2, 3.2), (3, 3.4)):
        algorithm_dir(algorithms / f"GN_ISRES_seed{seed}", "GN_ISRES", seed, [4.0, None, best], best, best + 0.2)
    # cmaes reaches ISRES's median final value (3.2) at its 3rd, 5th point, or never in 6.
    algorithm_dir(algorithms / "cmaes_seed1", "cmaes", 1, [4.0, 3.5, 3.1, 2.9, 2.9, 2.9], 2.9, 3.0)
    algorithm_dir(algorithms / "cmaes_seed2", "cmaes", 2, [4.0, None, 3.3, 3.3, 3.2, 2.8], 2.8, 3.1)
    algorithm_dir(algorithms / "cmaes_seed3", "cmaes", 3, [4.0, 3.9, 3.8, 3.7, 3.6, 3.5], 3.5, 3.6)
    text = script("algorithm_table.py", algorithms)
    expect(text, "points to reach GN_ISRES's final value (3.2)",
           "| cmaes | 1, 2, 3 | 6 (6-6) | 2.9 (2.8-3.5) | 3.1 (3-3.6) | 5 (3 to > 6) |",
           "| GN_ISRES | 1, 2, 3 | 3 (3-3) | 3.2 (3-3.4) | 3.4 (3.2-3.6) | 3 (3 to > 3) |",
           "| cmaes_seed3 | cmaes | 3 | 6 | 3.5 | 3.6 | 3.6 | > 6 |")
    print("robust scripts: synthetic robust_claim.py and algorithm_table.py passed")


def ci(work, wormtune, fixture):
    shutil.rmtree(work, ignore_errors=True)
    job = ROOT / "configs/ci/tune_random.yaml"
    script("heldout.py", job, "sine_a", "--config", fixture / "best_config.yaml", "--out", work / "heldout",
           "--wormtune", wormtune, "--no-plots")
    runs = lambda path, point: [r[2:] for r in csv.reader(open(path)) if r[1] == point]  # noqa: E731
    again = runs(work / "heldout" / "sine_a" / "robustness_fresh_seeds_runs.csv", "start")
    if again != runs(fixture / "robustness_fresh_seeds_runs.csv", "best") or not again:
        sys.exit("FAIL: heldout.py with the job's best_config.yaml did not give the job's held-out runs of its best")
    (work / "robust_sine_a").symlink_to(fixture)
    expect(script("robust_claim.py", work), f"### On the {len(again)} held-out draws (the robust jobs' robustness.seeds)")
    for algorithm in ("GN_ISRES", "GN_CRS2_LM"):
        subprocess.run([str(wormtune), "tune", str(job), "--quiet", "--no-plots", "--out",
                        str(work / "algorithms" / f"{algorithm}_seed1"), "--set", f"algorithm.name={algorithm}",
                        "--set", "stop.evaluations=6", "--set", "robustness=null",
                        "--set", "validation={seeds: [21], top: 2}"], check=True, stdout=subprocess.DEVNULL)
    expect(script("algorithm_table.py", work / "algorithms"), "| GN_CRS2_LM | 1 | 7 (7-7) |", "| GN_ISRES | 1 | 7 (7-7) |")
    print("robust scripts: heldout.py, robust_claim.py and algorithm_table.py on the CI job passed")


def committed():
    """Every table row robust_claim.py prints from the committed results/tune is in the
    committed results/tune/robust_claim.md: the claim's tables are the files' (its prose is
    hand-written)."""
    claim = (ROOT / "results/tune/robust_claim.md").read_text()
    rows = [line for line in script("robust_claim.py", ROOT / "results/tune").splitlines() if line.startswith("|")]
    missing = [line for line in rows if line not in claim]
    if not rows or missing:
        sys.exit("FAIL: results/tune/robust_claim.md lacks these rows of robust_claim.py's output "
                 "(regenerate its tables):\n" + "\n".join(missing))
    print(f"robust scripts: robust_claim.md holds all {len(rows)} rows of the committed results' tables")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("mode", choices=("synthetic", "ci", "committed"))
    parser.add_argument("work", type=Path)
    parser.add_argument("--wormtune", type=Path)
    parser.add_argument("--fixture", type=Path)
    args = parser.parse_args()
    if args.mode == "synthetic":
        synthetic(args.work)
    elif args.mode == "committed":
        committed()
    else:
        ci(args.work, args.wormtune, args.fixture)


if __name__ == "__main__":
    main()
