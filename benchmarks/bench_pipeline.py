"""Benchmark of the whole pipeline, `swath-fe run examples/swath4.toml`, against a baseline commit.

Each round runs the bundled example once per tree, back to back in fresh
processes (the baseline first, then this tree), so both see the same load on a
shared machine.  Per run it prints:

* wall time of the whole run (``swath_fe.cli.main``, as the command runs it), s;
* the strip analysis' share: the wall time of ``swath_fe.analysis.analyse``
  inside the same run (timed by wrapping it, in both trees), and the ratio
  run / analysis (issue 21's target: at most 1.3);
* CPU time, s: the main process, and its workers (section solutions, 3D);
* peak RSS of the main process, MB (and of the largest worker);
* the number of files written.

Usage::

    .venv/bin/python benchmarks/bench_pipeline.py                      # vs 0071909, 1 round
    .venv/bin/python benchmarks/bench_pipeline.py --baseline REV --rounds 3
    .venv/bin/python benchmarks/bench_pipeline.py --no-baseline        # this tree only
    .venv/bin/python benchmarks/bench_pipeline.py --stages             # + a table per stage
    .venv/bin/python benchmarks/bench_pipeline.py --stages --workers 1
    .venv/bin/python benchmarks/bench_pipeline.py --no-baseline --stages --config examples/swath4_oblique.toml

It then prints each run's CPU floor: its CPU time over the cores, the least
wall time that work allows however its stages overlap (with ``--stages``, the
3D check's part of it).

``--stages`` also times each stage of the run (the functions of
:data:`STAGES`, wrapped where the pipeline calls them; a stage inside another
is indented): its wall time, the CPU time of the main process and of the
workers it reaped (the section and 3D pools end inside their stage), the peak
RSS of the main process inside the stage (Linux: ``VmHWM``, reset at each
stage's start through ``/proc/self/clear_refs``), its RSS at the stage's end,
and the largest sum of the workers' RSS seen while it ran (sampled every
50 ms).  A stage a tree does not have is left out of its table.

The baseline is checked out with ``git worktree add --detach`` into a temporary
directory (removed afterwards) and run with this venv (its imports first on
``PYTHONPATH``).  0071909 is the commit issue 21 was measured on.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = "examples/swath4.toml"
DEFAULT_BASELINE = "0071909"

# Runs in a fresh process with the tree's code first on the path; prints one JSON line.
DRIVER = r"""
import json, resource, sys, time
t_start = time.perf_counter()
import swath_fe.cli as C
if hasattr(C, "single_thread_blas_by_default"):
    C.single_thread_blas_by_default()  # what the CLI does first (before numpy is imported)
import swath_fe.analysis as A
spent = {"analysis": 0.0}
inner = A.analyse
def timed(*a, **k):
    t = time.perf_counter()
    try:
        return inner(*a, **k)
    finally:
        spent["analysis"] += time.perf_counter() - t
A.analyse = timed
t_import = time.perf_counter() - t_start
code = C.main(["run", sys.argv[1], "--out", sys.argv[2], "--quiet"] + sys.argv[3:])
if code != 0:
    sys.exit(code)
wall = time.perf_counter() - t_start
me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
import pathlib
n = sum(1 for p in pathlib.Path(sys.argv[2]).rglob("*") if p.is_file())
print(json.dumps({"wall": wall, "imports": t_import, "analysis": spent["analysis"],
                  "cpu_main": me.ru_utime + me.ru_stime, "cpu_workers": kids.ru_utime + kids.ru_stime,
                  "rss_main_mb": me.ru_maxrss / 1024, "rss_worker_mb": kids.ru_maxrss / 1024, "files": n}))
"""


#: The stages ``--stages`` times: (module, function), called by the pipeline
#: through the module's attribute (so a wrapper placed there is seen).
STAGES = (
    ("swath_fe.pipeline", "check_inputs"),
    ("swath_fe.analysis", "analyse"),
    ("swath_fe.pipeline", "design_frequencies"),
    ("swath_fe.pipeline", "run_3d"),
    ("swath_fe.pipeline", "long_term_stage"),
    ("swath_fe.pipeline", "load_case_stage"),
    ("swath_fe.loadcases", "design_wave"),
    ("swath_fe.loadcases", "build_load_cases"),
    ("swath_fe.exporters", "export"),
    ("swath_fe.pipeline", "summary_statistics"),
    ("swath_fe.pipeline", "build_summary"),
    ("swath_fe.hydro3d.compare", "summary_block"),
    ("swath_fe.hydro3d.compare", "report_sections"),
    ("swath_fe.hydro3d.compare", "modelling_error_block"),
    ("swath_fe.heading_report", "heading_sections"),
    ("swath_fe.pipeline", "validate_summary"),
    ("swath_fe.results_file", "write_results_hdf5"),
    ("swath_fe.pipeline", "write_databases"),
    ("swath_fe.report", "write_report"),
)

# The same run with every stage of STAGES wrapped; prints one JSON line with a "stages" list.
STAGE_DRIVER = r"""
import importlib, json, os, re, resource, sys, threading, time
t_start = time.perf_counter()
STAGES = json.loads(sys.argv[3])

def status(pid="self"):
    # (VmRSS, VmHWM) of a process, MB; zeros for one that is gone (or a zombie)
    try:
        text = open(f"/proc/{pid}/status").read()
    except OSError:
        return 0.0, 0.0
    def get(key):
        m = re.search(key + r":\s+(\d+)", text)
        return int(m.group(1)) / 1024 if m else 0.0
    return get("VmRSS"), get("VmHWM")

def descendants(pid):
    out = []
    try:
        for t in os.listdir(f"/proc/{pid}/task"):
            out += [int(c) for c in open(f"/proc/{pid}/task/{t}/children").read().split()]
    except OSError:
        pass
    return out + [g for c in out for g in descendants(c)]

stack, rows = [], []

def sample():
    me = os.getpid()
    while True:
        total = sum(status(c)[0] for c in descendants(me))
        for e in list(stack):
            e["workers_peak"] = max(e["workers_peak"], total)
        time.sleep(0.05)

def reset_peak():
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")  # resets VmHWM (Linux >= 4.0)
    except OSError:
        pass

def wrap(fn, name):
    def inner(*a, **k):
        hwm = status()[1]
        for e in stack:
            e["peak"] = max(e["peak"], hwm)
        reset_peak()
        e = {"name": name, "depth": len(stack), "peak": 0.0, "workers_peak": 0.0, "t": time.perf_counter(),
             "cpu": time.process_time(), "kids": resource.getrusage(resource.RUSAGE_CHILDREN)}
        stack.append(e)
        rows.append(e)
        try:
            return fn(*a, **k)
        finally:
            stack.pop()
            e["peak"] = max(e["peak"], status()[1])
            for p in stack:
                p["peak"] = max(p["peak"], e["peak"])
            k2 = resource.getrusage(resource.RUSAGE_CHILDREN)
            e["wall"] = time.perf_counter() - e.pop("t")
            e["cpu"] = time.process_time() - e["cpu"]
            k1 = e.pop("kids")
            e["cpu_workers"] = (k2.ru_utime + k2.ru_stime) - (k1.ru_utime + k1.ru_stime)
            e["rss_end"] = status()[0]
    return inner

import swath_fe.cli as C
if hasattr(C, "single_thread_blas_by_default"):
    C.single_thread_blas_by_default()
for mod, name in STAGES:
    try:
        m = importlib.import_module(mod)
    except ImportError:
        continue
    if hasattr(m, name):
        setattr(m, name, wrap(getattr(m, name), f"{mod.split('.')[-1]}.{name}"))
threading.Thread(target=sample, daemon=True).start()
t_import = time.perf_counter() - t_start
code = C.main(["run", sys.argv[1], "--out", sys.argv[2], "--quiet"] + sys.argv[4:])
if code != 0:
    sys.exit(code)
wall = time.perf_counter() - t_start
me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
analysis = sum(e["wall"] for e in rows if e["name"] == "analysis.analyse")
import pathlib
n = sum(1 for p in pathlib.Path(sys.argv[2]).rglob("*") if p.is_file())
# clear_refs resets ru_maxrss with VmHWM: the run's peak is the largest of the stages'
peak = max([me.ru_maxrss / 1024, status()[1]] + [e["peak"] for e in rows])
print(json.dumps({"wall": wall, "imports": t_import, "analysis": analysis,
                  "cpu_main": me.ru_utime + me.ru_stime, "cpu_workers": kids.ru_utime + kids.ru_stime,
                  "rss_main_mb": peak, "rss_worker_mb": kids.ru_maxrss / 1024, "files": n,
                  "stages": rows}))
"""


def run_tree(tree: Path, out: Path, *, stages: bool = False, extra=(), config: str = EXAMPLE) -> dict:
    env = dict(os.environ, PYTHONPATH=f"{tree}{os.pathsep}{tree / 'plugins'}")
    cmd = [sys.executable, "-c", DRIVER, str(tree / config), str(out)]
    if stages:
        cmd = [sys.executable, "-c", STAGE_DRIVER, str(tree / config), str(out), json.dumps(STAGES)]
    p = subprocess.run(cmd + list(extra), cwd=tree, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"the run in {tree} failed:\n{p.stderr[-3000:]}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def print_stages(title: str, r: dict) -> None:
    """The per-stage table of one ``--stages`` run."""
    print()
    print(f"{title}: per stage (CPU workers: of the pools the stage ended; RSS main peak / at its end; "
          "workers: largest sum of their RSS)")
    print(f"{'stage':<40}{'wall [s]':>10}{'CPU main [s]':>14}{'CPU workers [s]':>17}{'RSS peak [MB]':>15}"
          f"{'RSS end [MB]':>14}{'workers [MB]':>14}")
    for e in r["stages"]:
        print(f"{'  ' * e['depth'] + e['name']:<40}{e['wall']:>10.2f}{e['cpu']:>14.2f}{e['cpu_workers']:>17.2f}"
              f"{e['peak']:>15.0f}{e['rss_end']:>14.0f}{e['workers_peak']:>14.0f}")
    top = sum(e["wall"] for e in r["stages"] if e["depth"] == 0)
    print(f"{'(outside the stages: imports, printing)':<40}{r['wall'] - top:>10.2f}")


def print_floor(rows) -> None:
    """The least wall time each run's work allows on this machine: its CPU
    time (main process and workers) over the cores, none of it idle; with
    ``--stages``, the 3D check's part of it (``run_3d``: its own and its
    workers' CPU time over the cores).  A schedule of the same work, however
    it overlaps the stages, is not shorter; a faster run needs less CPU time."""
    cores = os.cpu_count() or 1
    print()
    print(f"CPU floor on {cores} cores (CPU time / cores):")
    for k, label, r in rows:
        cpu = r["cpu_main"] + r["cpu_workers"]
        line = f"  {label}, round {k}: {cpu:.1f} CPU s -> at least {cpu / cores:.1f} s wall (ran {r['wall']:.1f} s)"
        three_d = [e for e in r.get("stages", ()) if e["name"] == "pipeline.run_3d"]
        if three_d:
            c3 = sum(e["cpu"] + e["cpu_workers"] for e in three_d)
            line += f"; the 3D check {c3:.1f} CPU s -> at least {c3 / cores:.1f} s of it"
        print(line)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default=DEFAULT_BASELINE, help="git revision to compare with")
    ap.add_argument("--no-baseline", action="store_true", help="time this tree only")
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--stages", action="store_true", help="also print wall, CPU and RSS per stage")
    ap.add_argument("--workers", type=int, help="passed to swath-fe run --workers")
    ap.add_argument("--config", default=EXAMPLE,
                    help=f"the run config, relative to the tree (default {EXAMPLE}; `make run` runs "
                         "examples/swath4_oblique.toml)")
    args = ap.parse_args(argv)
    extra = [] if args.workers is None else ["--workers", str(args.workers)]
    trees = [("this tree", ROOT)]
    tmp = Path(tempfile.mkdtemp(prefix="bench_pipeline_"))
    base = None
    if not args.no_baseline:
        base = tmp / "baseline"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(base), args.baseline],
                       check=True)
        trees.insert(0, (f"baseline {args.baseline}", base))
    rows = []
    try:
        for k in range(args.rounds):
            for label, tree in trees:
                r = run_tree(tree, tmp / f"out_{k}_{len(rows)}", stages=args.stages, extra=extra, config=args.config)
                rows.append((k + 1, label, r))
                print(f"round {k + 1} {label}: {r['wall']:.1f} s", file=sys.stderr)
    finally:
        if base is not None:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(base)], check=False)
        subprocess.run(["rm", "-rf", str(tmp)], check=False)
    print()
    print(f"{'swath-fe run ' + args.config:<34}{'round':>6}{'wall [s]':>10}{'analysis [s]':>14}{'run/analysis':>14}"
          f"{'imports [s]':>12}{'CPU main [s]':>14}{'CPU workers [s]':>17}{'RSS main [MB]':>15}"
          f"{'RSS worker [MB]':>17}{'files':>7}")
    for k, label, r in rows:
        ratio = r["wall"] / r["analysis"] if r["analysis"] > 0 else float("nan")
        print(f"{label:<34}{k:>6d}{r['wall']:>10.2f}{r['analysis']:>14.2f}{ratio:>14.2f}{r['imports']:>12.2f}"
              f"{r['cpu_main']:>14.2f}{r['cpu_workers']:>17.2f}{r['rss_main_mb']:>15.0f}{r['rss_worker_mb']:>17.0f}"
              f"{r['files']:>7d}")
    if base is not None:
        for k in range(1, args.rounds + 1):
            b = next(r for kk, lab, r in rows if kk == k and lab != "this tree")
            t = next(r for kk, lab, r in rows if kk == k and lab == "this tree")
            print(f"round {k}: this tree / baseline wall {t['wall'] / b['wall']:.2f}, "
                  f"peak RSS {t['rss_main_mb'] / b['rss_main_mb']:.2f}")
    print_floor(rows)
    if args.stages:
        for k, label, r in rows:
            print_stages(f"round {k} {label}", r)
    print(f"load average at the end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print("targets (issue 21): wall < 10 s, run/analysis <= 1.3, peak RSS < 500 MB on the 2-core machine")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
