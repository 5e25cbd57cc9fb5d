"""Benchmark: this tree's SPH engine against another commit's, alternated in one run.

    python benchmarks/ab_engine.py --ref HEAD~1 [--rounds 4] -- [sph_throughput.py options]

The other commit is checked out into a temporary git worktree (its own numba cache, compiled on
the first round, which is not timed). Each round runs ``benchmarks/sph_throughput.py --json``
(this tree's script) once with that commit's package first on ``PYTHONPATH`` and once with this
tree's, in alternating order, so that both see the same machine load. Prints, per side, the best
and median particle-steps per second over the rounds, the ratio this / other (best of each), and
the load average before and after. The machines are shared: only the ratio means much.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from _load import loadavg

ROOT = Path(__file__).resolve().parent.parent


def _run(pkg_root: Path, args: list[str]) -> dict:
    env = dict(os.environ, PYTHONPATH=str(pkg_root))
    r = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "sph_throughput.py"), "--json", *args], capture_output=True, text=True, env=env)
    if r.returncode != 0:
        raise SystemExit(f"benchmark failed with {pkg_root}:\n{r.stderr[-2000:]}")
    return json.loads(r.stdout)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--ref", default="HEAD", help="the other commit")
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("rest", nargs=argparse.REMAINDER, help="-- then options of sph_throughput.py")
    a = ap.parse_args()
    rest = a.rest[1:] if a.rest[:1] == ["--"] else a.rest
    with tempfile.TemporaryDirectory() as d:
        wt = Path(d) / "other"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(wt), a.ref], check=True, capture_output=True)
        try:
            sides = {"other": wt, "this": ROOT}
            load0 = loadavg()
            for side in sides.values():  # compile both (not timed)
                _run(side, rest + ["--steps", "20", "--repeat", "1"])
            rates: dict = {k: [] for k in sides}
            info = {}
            for k in range(a.rounds):
                order = ("other", "this") if k % 2 == 0 else ("this", "other")
                for name in order:
                    res = _run(sides[name], rest)
                    rates[name].append(res["particle_steps_per_s"])
                    info[name] = res
            out = {
                "ref": a.ref, "options": rest, "rounds": a.rounds, "particles": info["this"]["particles"],
                "this": {"best": max(rates["this"]), "median": statistics.median(rates["this"])},
                "other": {"best": max(rates["other"]), "median": statistics.median(rates["other"])},
                "this_over_other": max(rates["this"]) / max(rates["other"]),
                "load_1min_before_after": [load0, loadavg()],
            }  # fmt: skip
            print(json.dumps(out, indent=2))
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(wt)], capture_output=True)


if __name__ == "__main__":
    main()
