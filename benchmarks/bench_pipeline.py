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
code = C.main(["run", sys.argv[1], "--out", sys.argv[2], "--quiet"])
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


def run_tree(tree: Path, out: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=f"{tree}{os.pathsep}{tree / 'plugins'}")
    p = subprocess.run([sys.executable, "-c", DRIVER, str(tree / EXAMPLE), str(out)], cwd=tree, env=env,
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"the run in {tree} failed:\n{p.stderr[-3000:]}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default=DEFAULT_BASELINE, help="git revision to compare with")
    ap.add_argument("--no-baseline", action="store_true", help="time this tree only")
    ap.add_argument("--rounds", type=int, default=1)
    args = ap.parse_args(argv)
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
                r = run_tree(tree, tmp / f"out_{k}_{len(rows)}")
                rows.append((k + 1, label, r))
                print(f"round {k + 1} {label}: {r['wall']:.1f} s", file=sys.stderr)
    finally:
        if base is not None:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(base)], check=False)
        subprocess.run(["rm", "-rf", str(tmp)], check=False)
    print()
    print(f"{'swath-fe run ' + EXAMPLE:<34}{'round':>6}{'wall [s]':>10}{'analysis [s]':>14}{'run/analysis':>14}"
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
    print(f"load average at the end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print("targets (issue 21): wall < 10 s, run/analysis <= 1.3, peak RSS < 500 MB on the 2-core machine")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
