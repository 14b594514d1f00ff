#!/usr/bin/python3
"""Config fuzzer: mutates every shipped job file under configs/ and runs wormtune on each
mutant for a short simulated time.

Usage: /usr/bin/python3 tests/fuzz_configs.py --wormtune build/cli/wormtune
           [--configs configs] [--count 3000] [--seed 1] [--jobs 2] [--timeout 60]
           [--only I] [--keep DIR]
       /usr/bin/python3 tests/fuzz_configs.py --wormtune build/cli/wormtune --corpus tests/fuzz_corpus

A mutant is a shipped file with 1-3 of: a value scaled, negated, made NaN, .inf, -.inf,
huge, tiny, zero, a string, a list, a map or null; a key deleted or misspelt; a list
item dropped or repeated; then, for some, its YAML text broken (a key line repeated,
which makes a duplicate key, a character dropped or inserted, the text cut short, a tab
in the indentation). Mutant I of seed S is the same on every machine (splitmix64, no
library RNG), so `--seed S --only I` reruns one.

A mutant FAILS when wormtune
  * exits with a code other than 0, 2 or 3, is killed by a signal, or runs past --timeout;
  * prints a sanitizer report (the ASan build's suite runs the fuzzer too);
  * exits 2 with a message that does not name the mutant's file and a key or a line;
  * exits 0 or 3 without its result file, or writes NaN or an infinity into a result
    file (summary.json, comparison.json, the CSVs).
Failing mutants are written to --keep with the command that runs them.

Then --resumes resume mutants (default COUNT/250, at least 4) of the shipped tuning, plan
(reproduce) and sweep jobs, the kinds in turn, each run whole first (short, with runs of
RESUME_S): a job killed at a random moment (SIGKILL or SIGTERM), or its finished log
(evaluations.csv, sweep.csv, a plan run's series.csv or controller_trace.csv) with one
random byte below the header changed, then resumed. One FAILS unless the resume exits 0
or 3 with the uninterrupted run's result files (tune.json; comparison.json and every
run's summary.json; sweep.json and sweep.csv), to the byte.

Exit status: 0 if every mutant passed, 1 if one failed.

--corpus DIR replays the mutants kept under DIR instead (tests/fuzz_corpus/: every mutant
that once failed, in a folder named as its kind's files are, e.g. gait/), each as it is,
with the same checks: a fixed bug stays fixed.

Each kind of job file maps to its command in KINDS below (one line a kind); a kind whose
command the binary does not have is skipped with a note.
"""
import argparse
import concurrent.futures
import copy
import csv
import itertools
import json
import math
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import yaml

SHORT_S = 0.05  # simulated seconds a mutant runs at most


# ---- Keeping mutants short ---------------------------------------------------------------

def short_config(doc, most=SHORT_S):
    """Clamps sim.duration_s to `most` (adding it where absent); other values are left as
    the mutation made them, so that NaN, infinities and strings still reach validation."""
    if not isinstance(doc, dict):
        return
    sim = doc.setdefault("sim", {})
    if isinstance(sim, dict):
        d = sim.get("duration_s", math.inf)
        if d is math.inf or (isinstance(d, (int, float)) and not isinstance(d, bool)
                             and math.isfinite(d) and d > most):
            sim["duration_s"] = most


def short_plan(doc, most=SHORT_S):
    """A plan: its base as a config, and at most two seeds."""
    if not isinstance(doc, dict):
        return
    if isinstance(doc.get("base", {}), dict):
        short_config(doc.setdefault("base", {}), most)
    if isinstance(doc.get("seeds"), list):
        doc["seeds"] = doc["seeds"][:2]


def clamp(doc, key, most):
    """doc[key] at most `most` where it is a number (absent: set), as short_config does."""
    v = doc.get(key, math.inf) if isinstance(doc, dict) else None
    if v is math.inf or (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > most):
        doc[key] = most


def short_objective(doc, most=SHORT_S):
    """A tuning or sweep job's objective: its base and scenarios' configs short, at most two seeds."""
    short_plan(doc, most)
    for scenario in doc.get("scenarios", []) if isinstance(doc.get("scenarios"), list) else []:
        if isinstance(scenario, dict) and isinstance(scenario.get("set"), dict):
            short_config(scenario["set"], most)


def short_tune(doc, most=SHORT_S, evaluations=2):
    """A tuning job: its base and scenarios' configs short, at most two seeds, two
    evaluations, a one-evaluation polish and a robustness stage of one fresh seed and no
    finer step (a run of 0.05 s fails as stalled: the job then exits 3, no point succeeded)."""
    if not isinstance(doc, dict):
        return
    short_objective(doc, most)
    if isinstance(doc.setdefault("stop", {}), dict):
        clamp(doc["stop"], "evaluations", evaluations)
        doc["stop"].pop("time_s", None)
    if isinstance(doc.get("polish"), dict):
        clamp(doc["polish"], "evaluations", 1)
    if isinstance(doc.get("robustness"), dict):
        r = doc["robustness"]
        if isinstance(r.get("seeds"), list):
            r["seeds"] = r["seeds"][:1]
        if r.get("finer_step") is True:
            r["finer_step"] = False


def short_sweep(doc, most=SHORT_S):
    """A sweep job: a tuning job's base and scenarios short, at most two seeds, and a design
    of at most two levels per key or three points."""
    if not isinstance(doc, dict):
        return
    short_objective(doc, most)
    design = doc.get("design")
    if isinstance(design, dict):
        if "points" in design:
            clamp(design, "points", 3)
        levels = design.get("levels")
        if isinstance(levels, list):
            design["levels"] = [min(v, 2) if isinstance(v, int) and not isinstance(v, bool) else v for v in levels]
        elif "levels" in design:
            clamp(design, "levels", 2)


def short_gait(doc):
    """A gait job: a few Ipopt iterations, one replayed period, at most two sweep speeds."""
    if not isinstance(doc, dict):
        return
    if isinstance(doc.setdefault("ipopt", {}), dict):
        clamp(doc["ipopt"], "max_iterations", 3)
    if isinstance(doc.setdefault("replay", {}), dict):
        clamp(doc["replay"], "periods", 1)
    sweep = doc.get("sweep")
    if isinstance(sweep, dict) and isinstance(sweep.get("speeds_mps"), list):
        sweep["speeds_mps"] = sweep["speeds_mps"][:2]


# ---- Kinds of job files ------------------------------------------------------------------

class Kind:
    def __init__(self, name, args, recognises, shorten, result):
        self.name = name            # the wormtune command
        self.args = args            # its arguments; {job} the mutant, {out} its output dir
        self.recognises = recognises  # (path relative to configs/, top-level keys) -> bool
        self.shorten = shorten      # edits the parsed mutant so that it runs briefly
        self.result = result        # the file an exit 0 or 3 must leave in {out} (or one of a tuple), or None


def named(word):
    """Files in a directory `word` (configs/tune/...) or whose name starts with it (configs/ci/tune_small.yaml)."""
    return lambda rel, keys: word in rel.parts[:-1] or rel.name.startswith(word)


def keys_within(*allowed):
    return lambda rel, keys: bool(keys) and keys <= set(allowed)


# The first kind that recognises a file takes it; a file no kind recognises, or of a kind
# whose command the binary lacks, is skipped with a note. The optimisers' jobs are
# recognised by their directory or file name (configs/tune/, configs/ci/tune_*.yaml).
# fit-sine has no job file: its SOURCE is a config (simulated: a simulate kind's file).
KINDS = [
    Kind("tune", ["tune", "{job}", "--no-plots", "--quiet", "--jobs", "1", "--out", "{out}"], named("tune"),
         short_tune, "tune.json"),
    Kind("sweep", ["sweep", "{job}", "--no-plots", "--quiet", "--jobs", "1", "--out", "{out}"], named("sweep"),
         short_sweep, "sweep.json"),
    Kind("gait", ["gait", "{job}", "--no-plots", "--quiet", "--out", "{out}"], named("gait"), short_gait,
         ("gait.json", "pareto.json")),
    Kind("reproduce", ["reproduce", "{job}", "--no-plots", "--quiet", "--jobs", "1", "--out", "{out}"],
         keys_within("base", "seeds", "start_offset_m", "runs"), short_plan, "comparison.json"),
    Kind("simulate", ["simulate", "{job}", "--quiet", "--out", "{out}"],
         keys_within("seed", "body", "friction", "pipe", "contact", "controller", "sim", "output"),
         short_config, "summary.json"),
]


def with_absolute_paths(node, directory):
    """`node` with every relative controller file (a playback table, D's gait) that exists
    beside the job made absolute: the mutants run elsewhere, and would all end in exit 2
    for the missing file, never reaching the rest of their config."""
    if isinstance(node, list):
        return [with_absolute_paths(x, directory) for x in node]
    if not isinstance(node, dict):
        return node
    out = {}
    for key, value in node.items():
        if key in ("file", "start_file") and isinstance(value, str) and value and (directory / value).is_file():
            value = str((directory / value).resolve())
        out[key] = with_absolute_paths(value, directory)
    return out


def kind_of(rel, doc):
    keys = set(doc) if isinstance(doc, dict) else set()
    return next((k for k in KINDS if k.recognises(rel, keys)), None)


def commands_of(wormtune):
    """The subcommands `wormtune --help` lists."""
    text = subprocess.run([wormtune, "--help"], capture_output=True, text=True, check=True).stdout
    section = text.split("Subcommands:", 1)[1]
    return set(re.findall(r"^  (\S+)", section, re.M))


# ---- A portable RNG ----------------------------------------------------------------------

class Rng:
    """splitmix64: the same stream on every machine and Python version."""
    MASK = (1 << 64) - 1

    def __init__(self, seed):
        self.state = seed & self.MASK

    def next(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & self.MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & self.MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & self.MASK
        return z ^ (z >> 31)

    def below(self, n):
        return self.next() % n

    def pick(self, items):
        return items[self.below(len(items))]


# ---- Mutations ---------------------------------------------------------------------------

FACTORS = [10, 1000, 1e6, 0.1, 1e-3, 1e-6, -1, 2, 0.5, 1.0001]
HUGE = [1e308, -1e308, 1.7976931348623157e308, 1e20, -1e20, 1e9, 1e16, 2**63, 2**64, -2**63 - 1]
TINY = [5e-324, 1e-308, -1e-308, 1e-300, 1e-15, 1e-9, 0, 0.0, -0.0]
STRINGS = ["abc", "", "1e3x", "0x10", "yes", "~", "12 N", "nan", "inf", "ünïcode", "a" * 300, "-"]
LISTS = [[], [1], [1, 2], [[0, 0.03], [1, 0.03]], ["x"], [{"start_m": 0.5}], [[]]]
# The last is a playback controller whose table is not beside the mutant: a named exit 2.
MAPS = [{}, {"a": 1}, {"start_m": 0.5, "length_m": 0.2, "min_radius_m": 0.03}, {"type": "sine"},
        {"type": "playback", "playback": {"file": "forces.csv", "period_s": 1}}]


def is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def value_mutations(x):
    """(name, function of the rng giving the new value) for a value x."""
    out = [("nan", lambda r: math.nan), ("inf", lambda r: math.inf), ("-inf", lambda r: -math.inf),
           ("huge", lambda r: r.pick(HUGE)), ("tiny", lambda r: r.pick(TINY)),
           ("string", lambda r: r.pick(STRINGS)), ("list", lambda r: r.pick(LISTS)),
           ("map", lambda r: r.pick(MAPS)), ("null", lambda r: None), ("bool", lambda r: r.pick([True, False]))]
    if is_number(x):
        out += [("scaled", lambda r: x * r.pick(FACTORS)), ("negated", lambda r: -x),
                ("fraction", lambda r: x + 0.5)] * 3  # the likeliest to pass validation
    return out


def nodes(doc, path=()):
    """Every (path, value) below doc, containers included."""
    yield path, doc
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from nodes(v, path + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from nodes(v, path + (i,))


def misspell(key, r):
    if not key:
        return "x"
    i = r.below(len(key))
    op = r.below(3)
    if op == 0:
        return key[:i] + key[i + 1:]                     # a letter dropped
    if op == 1:
        return key[:i] + r.pick("aeiou_.-") + key[i:]    # one inserted
    return key[:i] + key[i].swapcase() + key[i + 1:]     # one in the wrong case


def mutate_structure(doc, r):
    """Applies one mutation to the parsed doc (in place when possible); returns (doc, what)."""
    path, value = r.pick(list(nodes(doc)))
    if not path:
        name, make = r.pick(value_mutations(value))
        return copy.deepcopy(make(r)), "the whole file -> " + name
    parent = doc
    for p in path[:-1]:
        parent = parent[p]
    last = path[-1]
    where = ".".join(str(p) for p in path)
    op = r.below(10)
    if isinstance(parent, dict) and op == 0:
        del parent[last]
        return doc, "deleted " + where
    if isinstance(parent, dict) and op == 1:
        new = misspell(str(last), r)
        parent[new] = parent.pop(last)
        return doc, "misspelt " + where + " as " + new
    if isinstance(parent, list) and op <= 1:
        if op == 0:
            del parent[last]
            return doc, "dropped " + where
        parent.insert(last, copy.deepcopy(parent[last]))
        return doc, "repeated " + where
    name, make = r.pick(value_mutations(value))
    parent[last] = copy.deepcopy(make(r))  # not the constant itself, which later mutations would edit
    return doc, where + " -> " + name + " " + repr(parent[last])[:40]


def break_text(text, r):
    """Breaks the YAML text (or makes a duplicate key); returns (text, what)."""
    lines = text.split("\n")
    op = r.below(6)
    if op == 0:
        keyed = [i for i, line in enumerate(lines) if re.match(r"\s*[\w-]+:", line)]
        if keyed:
            i = r.pick(keyed)
            indent = re.match(r"\s*", lines[i]).group()
            lines.insert(i + 1, indent + lines[i].strip())
            return "\n".join(lines), "repeated the key line " + str(i + 1)
    pos = r.below(len(text) + 1)
    if op == 1:
        return text[:pos] + text[pos + 1:], "dropped a character at " + str(pos)
    if op == 2:
        c = r.pick(list(":[]{}-,#&*!|>%@`'\"\t\\"))
        return text[:pos] + c + text[pos:], "inserted " + repr(c) + " at " + str(pos)
    if op == 3:
        return text[:pos], "cut at " + str(pos)
    if op == 4:
        indented = [i for i, line in enumerate(lines) if line.startswith(" ")]
        if indented:
            i = r.pick(indented)
            lines[i] = "\t" + lines[i].lstrip()
            return "\n".join(lines), "a tab indents line " + str(i + 1)
    return text + "\n---\n" + text, "two documents"


def dump(doc):
    return yaml.safe_dump(doc, sort_keys=False, allow_unicode=True, width=1000)


def make_mutant(source, kind, seed, index):
    """Mutant `index` of `source` (a parsed job file, left as it is): its YAML text and what
    was done to it."""
    r = Rng(seed * 0x100000001B3 + index)
    doc = copy.deepcopy(source)
    done = []
    for _ in range(1 + r.below(3)):
        doc, what = mutate_structure(doc, r)
        done.append(what)
    kind.shorten(doc)
    text = dump(doc)
    if r.below(4) == 0:
        text, what = break_text(text, r)
        done.append(what)
    return text, done


# ---- Checks ------------------------------------------------------------------------------

def non_finite_in(out):
    """The first result file under `out` holding NaN or an infinity, with where, or None."""
    for path in sorted(out.rglob("*")):
        if path.suffix == ".json":
            found = []

            def walk(x, at):
                if isinstance(x, float) and not math.isfinite(x):
                    found.append(at)
                elif isinstance(x, dict):
                    for k, v in x.items():
                        walk(v, at + "." + k)
                elif isinstance(x, list):
                    for i, v in enumerate(x):
                        walk(v, at + "[" + str(i) + "]")
            walk(json.loads(path.read_text()), "")
            if found:
                return f"{path.name}: {found[0]}"
        elif path.suffix == ".csv":
            with path.open() as f:
                for row_number, row in enumerate(csv.reader(f), 1):
                    for cell in row:
                        if cell.strip().lower().lstrip("+-") in ("nan", "inf", "infinity"):
                            return f"{path.name}: row {row_number}: {cell}"
    return None


def names_file_and_key(stderr, job):
    """Whether an exit-2 message names the file and a dotted key or a line of it: "file:3",
    "file: key: ", or "file (run A narrowing): key: " for a run of a plan."""
    at = re.escape(str(job))
    return bool(re.search(at + r":\d+", stderr) or
                re.search(at + r"(:\d+)?( \([^)\n]*\))?: [A-Za-z_][\w.\[\]-]*: ", stderr))


def problem(proc, kind, job, out, timed_out):
    """What is wrong with a finished mutant's run, or None."""
    if timed_out:
        return "no exit within the timeout (a hang?)"
    if proc.returncode < 0:
        return f"killed by signal {-proc.returncode}"
    if "Sanitizer" in proc.stderr or "runtime error:" in proc.stderr:
        return "sanitizer report"
    if proc.returncode not in (0, 2, 3):
        return f"exit code {proc.returncode}"
    if proc.returncode == 2:
        return None if names_file_and_key(proc.stderr, job) else "exit 2 without the file and a key or line"
    results = (kind.result,) if isinstance(kind.result, str) else kind.result or ()
    if results and not any((out / r).exists() for r in results):
        return f"exit {proc.returncode} without {' or '.join(results)}"
    bad = non_finite_in(out)
    return f"non-finite number in {bad}" if bad else None


def run_mutant(wormtune, kind, text, work, timeout):
    """Runs one mutant in its own directory; returns (exit code or None, problem, stderr)."""
    work.mkdir(parents=True)
    job, out = work / "job.yaml", work / "out"
    job.write_text(text)
    args = [wormtune] + [a.format(job=job, out=out) for a in kind.args]
    try:
        proc = subprocess.run(args, capture_output=True, text=True, errors="replace", timeout=timeout)
        return proc.returncode, problem(proc, kind, job, out, False), proc.stderr
    except subprocess.TimeoutExpired as e:
        stderr = e.stderr.decode(errors="replace") if isinstance(e.stderr, bytes) else (e.stderr or "")
        return None, problem(None, kind, job, out, True), stderr
    finally:
        shutil.rmtree(work, ignore_errors=True)


def replay_corpus(wormtune, root, timeout):
    """Runs every kept mutant under root as it is; returns the exit status (1 if one failed)."""
    kept = sorted(root.rglob("*.yaml"))
    if not kept:
        return f"error: no kept mutants under {root}"
    failed = 0
    with tempfile.TemporaryDirectory(prefix="wormtune_corpus_") as scratch:
        for n, path in enumerate(kept):
            rel = path.relative_to(root)
            try:
                doc = yaml.safe_load(path.read_text())
            except yaml.YAMLError:
                doc = None  # broken YAML is a mutant too; its kind is its folder's
            kind = kind_of(rel, doc) or next((k for k in KINDS if k.name == rel.parts[0]), None)
            if kind is None:
                return f"error: {rel}: no kind in KINDS recognises it (put it in a folder named as its kind)"
            code, bad, stderr = run_mutant(wormtune, kind, path.read_text(), pathlib.Path(scratch) / str(n), timeout)
            print(f"{'FAIL' if bad else 'ok'} {rel} ({kind.name}): exit {code}" + (f": {bad}" if bad else ""),
                  flush=True)
            if bad:
                failed += 1
                print(f"  stderr: {stderr.strip()[-600:]}", flush=True)
    print(f"{len(kept)} kept mutants replayed: {len(kept) - failed} passed, {failed} failed")
    return 1 if failed else 0


# ---- Kill-and-resume and corrupted-log mutants -------------------------------------------

RESUME_S = 1.0  # simulated seconds of a resume mutant's runs: long enough for points to count


class Resumable:
    def __init__(self, shorten, results, corrupted):
        self.shorten = shorten      # edits a job to run briefly, its runs RESUME_S long
        self.results = results      # out -> the files (under it) a resume must leave as the uninterrupted run did
        self.corrupted = corrupted  # out -> the files a corrupted-log mutant may change a byte of


def run_logs(out):
    """A plan's run files that its runs' summary.json checksum (a resume redoes a run whose
    files do not match)."""
    return sorted(p for p in out.glob("*/*.csv") if p.name in ("series.csv", "controller_trace.csv"))


def plan_results(out):
    """A plan's comparison and its runs' summaries: a run reused wrongly (its series edited,
    its fit's input changed) shows in its summary even where the comparison's means hide it."""
    return ["comparison.json"] + sorted(str(p.relative_to(out)) for p in out.glob("*/summary.json"))


RESUMABLE = {
    "tune": Resumable(lambda doc: short_tune(doc, RESUME_S, 6), lambda out: ["tune.json"],
                      lambda out: [out / "evaluations.csv"]),
    "reproduce": Resumable(lambda doc: short_plan(doc, RESUME_S), plan_results, run_logs),
    "sweep": Resumable(lambda doc: short_sweep(doc, RESUME_S), lambda out: ["sweep.json", "sweep.csv"],
                       lambda out: [out / "sweep.csv"]),
}


def job_args(wormtune, kind, job, out):
    return [wormtune] + [a.format(job=job, out=out) for a in kind.args]


def run_reference(wormtune, kind, doc, work, timeout):
    """A shipped job (tune, reproduce or sweep, shortened as RESUMABLE says) run whole into
    work/out: {kind, job, out, seconds, results (each result file's bytes)}, or the reason
    it cannot serve (e.g. a population method in a build without pagmo)."""
    work.mkdir(parents=True)
    job = work / "job.yaml"
    doc = copy.deepcopy(doc)
    RESUMABLE[kind.name].shorten(doc)
    job.write_text(dump(doc))
    started = time.monotonic()
    try:
        proc = subprocess.run(job_args(wormtune, kind, job, work / "out"), capture_output=True, text=True,
                              errors="replace", timeout=timeout)
    except subprocess.TimeoutExpired:
        return "no exit within the timeout"
    results = RESUMABLE[kind.name].results(work / "out")
    if proc.returncode not in (0, 3) or not all((work / "out" / f).exists() for f in results):
        last = proc.stderr.strip().splitlines()[-1:] or [""]
        return f"exit {proc.returncode}: {last[0][:300]}"
    return {"kind": kind, "job": job, "out": work / "out", "seconds": time.monotonic() - started,
            "results": {f: (work / "out" / f).read_bytes() for f in results}}


def corrupt_log(path, r):
    """Changes one random byte below the header of a log or a run's CSV; returns what."""
    data = bytearray(path.read_bytes())
    first = data.index(b"\n") + 1
    i = first + r.below(len(data) - first)
    new = r.pick(b"0123456789-+.,eEnaif x\n\r\"\x00")
    if new == data[i]:
        new = ord("7") if data[i] != ord("7") else ord("3")
    what = f"byte {i} of {path.parent.name + '/' if path.name != 'evaluations.csv' else ''}{path.name} " \
           f"{bytes([data[i]])!r} -> {bytes([new])!r}"
    data[i] = new
    path.write_bytes(bytes(data))
    return what


def run_resume_mutant(wormtune, ref, seed, index, work, timeout):
    """Resume mutant `index` of a reference: the job killed at a random moment of its run
    (SIGKILL or SIGTERM; even indices) or, finished, a random byte of its log (a tuning's
    evaluations.csv, a sweep's sweep.csv, a plan run's series) changed (odd), then run again
    into the same directory. It FAILS unless the kill ended it as a kill does and the
    resume exits 0 or 3 with the uninterrupted run's result files, to the byte. Returns
    (what was done, problem or None, the resume's stderr). A kill's moment depends on the
    machine's speed, so a failure is replayed by what it says, not by its index."""
    r = Rng(seed * 0x100000001B3 + index + (1 << 40))
    work.mkdir(parents=True)
    out = work / "out"
    args = job_args(wormtune, ref["kind"], ref["job"], out)
    try:
        if index % 2 == 0:
            sig = r.pick([signal.SIGKILL, signal.SIGTERM])
            delay = ref["seconds"] * r.below(1000) / 1000
            what = f"{sig.name} {delay:.3f} s after the start"
            proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            time.sleep(delay)
            proc.send_signal(sig)
            code = proc.wait(timeout)
            if code not in (0, 3, 130, -sig):
                return what, f"the killed {ref['kind'].name} exited {code}", ""
        else:
            shutil.copytree(ref["out"], out)
            logs = RESUMABLE[ref["kind"].name].corrupted(out)
            if not logs:
                return "no log to change a byte of", None, ""
            what = corrupt_log(r.pick(logs), r)
        proc = subprocess.run(args, capture_output=True, text=True, errors="replace", timeout=timeout)
        if "Sanitizer" in proc.stderr or "runtime error:" in proc.stderr:
            return what, "sanitizer report", proc.stderr
        if proc.returncode not in (0, 3):
            return what, f"the resume exited {proc.returncode}", proc.stderr
        for name, want in ref["results"].items():
            if not (out / name).exists() or (out / name).read_bytes() != want:
                return what, f"the resumed {name} differs from the uninterrupted run's", proc.stderr
        return what, None, proc.stderr
    except subprocess.TimeoutExpired as e:
        return what, "no exit within the timeout (a hang?)", str(e.stderr or "")
    finally:
        shutil.rmtree(work, ignore_errors=True)


def resume_mutants(wormtune, sources, count, seed, jobs, timeout, scratch):
    """`count` resume mutants over the tuning, plan and sweep jobs among `sources` (as many
    of them as there are mutants, the kinds taken in turn, each run whole once first);
    returns how many failed."""
    started = time.monotonic()
    # Each kind's small CI jobs first. A job that cannot serve (e.g. one whose gait or force
    # table, named by a relative path, is not found from the scratch directory) is passed over.
    by_kind = [sorted(((n, rel, doc, kind) for n, (rel, doc, kind) in enumerate(sources) if kind.name == name),
                      key=lambda t: t[1].parts[0] != "ci")
               for name in RESUMABLE]
    in_turn = [job for turn in itertools.zip_longest(*by_kind) for job in turn if job is not None]
    refs = []
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        # As many as there are mutants, those that cannot serve passed over, `jobs` at a time.
        for first in range(0, len(in_turn), jobs):
            if len(refs) >= count:
                break
            chunk = in_turn[first:first + jobs]
            runs = pool.map(lambda t: run_reference(wormtune, t[3], t[2], scratch / ("reference" + str(t[0])), timeout),
                            chunk)
            for (n, rel, doc, kind), ref in zip(chunk, runs):
                if isinstance(ref, str):
                    print(f"note: no resume mutants of {rel}: its run {ref}")
                elif len(refs) < count:
                    refs.append((rel, ref))
    if not refs:
        print("note: no tuning, plan or sweep job to make resume mutants of")
        return 0
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        def one(i):
            rel, ref = refs[i % len(refs)]
            return (i, rel) + run_resume_mutant(wormtune, ref, seed, i, scratch / ("resume" + str(i)), timeout)

        for i, rel, what, bad, stderr in pool.map(one, range(count)):
            if bad:
                failed += 1
                print(f"FAIL resume mutant {i} of {rel} ({what}): {bad}\n  stderr: {stderr.strip()[-600:]}", flush=True)
    kinds = sorted({ref["kind"].name for _, ref in refs})
    print(f"{count} resume mutants (kills and corrupted logs) of {len(refs)} jobs ({', '.join(kinds)}) in "
          f"{time.monotonic() - started:.0f} s: {failed} failed")
    return failed


# ---- Main --------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--wormtune", required=True, help="the wormtune binary")
    ap.add_argument("--configs", default=str(pathlib.Path(__file__).resolve().parent.parent / "configs"),
                    help="the directory of job files, searched recursively (default: the repository's configs/)")
    ap.add_argument("--count", type=int, default=3000, help="mutants to run (default 3000)")
    ap.add_argument("--seed", type=int, default=1, help="the mutants' seed (default 1)")
    ap.add_argument("--jobs", type=int, default=2, help="mutants run at once (default 2)")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds a mutant may run (default 60)")
    ap.add_argument("--only", type=int, help="run only mutant ONLY (print it and its output)")
    ap.add_argument("--resumes", type=int, help="kill-and-resume and corrupted-log mutants of the tuning, plan and sweep jobs, "
                    "run after the others (default: COUNT/250, at least 4)")
    ap.add_argument("--keep", default="fuzz_failures", help="where failing mutants go (default ./fuzz_failures; once its bug is fixed, add a mutant to tests/fuzz_corpus/<kind>/)")
    ap.add_argument("--corpus", help="replay the kept mutants under CORPUS (e.g. tests/fuzz_corpus) instead")
    args = ap.parse_args()
    if args.corpus:
        sys.exit(replay_corpus(args.wormtune, pathlib.Path(args.corpus), args.timeout))

    root = pathlib.Path(args.configs)
    have = commands_of(args.wormtune)
    sources = []
    for path in sorted(root.rglob("*.yaml")):
        rel = path.relative_to(root)
        doc = with_absolute_paths(yaml.safe_load(path.read_text()), path.parent)
        kind = kind_of(rel, doc)
        if kind is None:
            print(f"note: skipping {rel}: no kind in {pathlib.Path(__file__).name}'s KINDS recognises it")
        elif kind.name in have:
            sources.append((rel, doc, kind))
        else:
            print(f"note: skipping {rel}: no '{kind.name}' command in this wormtune")
    if not sources:
        sys.exit(f"error: no job files under {root}")

    indices = [args.only] if args.only is not None else range(args.count)
    tally, failures = {}, []
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="wormtune_fuzz_") as scratch, \
            concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        def one(i):
            rel, source, kind = sources[i % len(sources)]
            text, done = make_mutant(source, kind, args.seed, i)
            code, bad, stderr = run_mutant(args.wormtune, kind, text, pathlib.Path(scratch) / str(i), args.timeout)
            return i, rel, kind, text, done, code, bad, stderr

        for n, (i, rel, kind, text, done, code, bad, stderr) in enumerate(pool.map(one, indices), 1):
            tally[code] = tally.get(code, 0) + 1
            if args.only is not None:
                print(f"mutant {i} of {rel} ({kind.name}): {'; '.join(done)}\n{text}\nexit {code}\n{stderr}")
            if bad:
                failures.append(i)
                keep = pathlib.Path(args.keep)
                keep.mkdir(parents=True, exist_ok=True)
                saved = keep / f"seed{args.seed}_mutant{i}.yaml"
                saved.write_text(text)
                print(f"FAIL mutant {i} of {rel} ({'; '.join(done)}): {bad}\n"
                      f"  rerun: {sys.argv[0]} --wormtune {args.wormtune} --seed {args.seed} --only {i}\n"
                      f"  saved: {saved}\n  stderr: {stderr.strip()[-600:]}", flush=True)
            if n % 1000 == 0:
                rate = n / (time.monotonic() - started)
                print(f"[{n}/{len(indices)}] {rate:.0f} mutants/s, {len(failures)} failed", flush=True)

        elapsed = time.monotonic() - started
        codes = ", ".join(f"exit {c}: {k}" if c is not None else f"timeout: {k}" for c, k in sorted(
            tally.items(), key=lambda item: -1 if item[0] is None else item[0]))
        print(f"{len(indices)} mutants of {len(sources)} files (seed {args.seed}) in {elapsed:.0f} s "
              f"({len(indices) / max(elapsed, 1e-9):.0f}/s): {codes}; {len(failures)} failed")
        resumes = max(4, args.count // 250) if args.resumes is None else args.resumes
        failed_resumes = resume_mutants(args.wormtune, sources, resumes, args.seed, args.jobs, args.timeout,
                                        pathlib.Path(scratch)) if args.only is None and resumes > 0 else 0
    sys.exit(1 if failures or failed_resumes else 0)


if __name__ == "__main__":
    main()
