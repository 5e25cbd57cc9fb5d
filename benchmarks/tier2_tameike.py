"""Time to solution of ``assess --tier 2`` on the example tameike, idle and beside busy processes.

    python benchmarks/tier2_tameike.py [--load N] [--threads auto|1|2] [--json]

Runs the CLI exactly as a user would (a fresh process; numba's on-disk cache is warm after the
first run of the project) on ``configs/tameike_sct1985.yaml`` (60 s window of the Mexico City
SCT 1985 EW record, default plan) and prints the wall time of the whole command, the Tier 2
part against the plan's estimate, where it went (start-up and packing, settling, the SPH loop)
and the SPH loop's particle-steps per second. ``--load N`` runs it a second time beside N
CPU-bound processes and reports ``loaded_over_idle`` (the speed ratio, measured in this one
run: the machine's absolute speed varies 2-5x from hour to hour). ``/proc/loadavg`` is printed
beside every figure.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


from _load import loadavg as _loadavg  # noqa: E402 (the benchmarks' folder is on sys.path when run as a script)


def once(threads: str) -> dict:
    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "tameike"
        cmd = [sys.executable, "-m", "reservoir_slosh.cli.main", "assess", str(ROOT / "configs" / "tameike_sct1985.yaml"), "--tier", "2",
               "--out", str(out), "--json", "--threads", threads]  # fmt: skip
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        s = json.loads((out / "tier2.json").read_text())
    t = s["timing"]
    return {
        "command_wall_time_s": wall, "tier2_total_s": t["total_s"], "tier2_estimate_s": t["estimate_s"],
        "measured_over_estimate": t["measured_over_estimate"], "build_s": t["build_s"], "settle_s": t["settle_s"], "sph_loop_s": t["run_s"],
        "first_step_after_start_s": t["first_step_after_start_s"], "threads": t["threads"], "particles": s["particles"], "steps": s["steps"],
        "particle_steps_per_s": s["particles"] * s["steps"] / s["wall_time_s"], "verdict": s["verdict"], "runup_max_m": s["runup_max_m"],
        "loadavg": _loadavg(),
    }  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--load", type=int, default=0, help="also run beside N busy processes")
    ap.add_argument("--threads", default="auto")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args()
    res = {"idle": once(a.threads)}
    if a.load:
        busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(a.load)]
        try:
            time.sleep(1.0)
            res["loaded"] = once(a.threads)
        finally:
            for b in busy:
                b.kill()
        res["load"] = a.load
        res["loaded_over_idle"] = res["idle"]["command_wall_time_s"] / res["loaded"]["command_wall_time_s"]
    if a.json:
        print(json.dumps(res))
        return
    for k in ("idle", "loaded"):
        if k in res:
            r = res[k]
            print(f"{k}: assess --tier 2 {r['command_wall_time_s']:.1f} s wall (Tier 2 {r['tier2_total_s']:.1f} s against the estimate "
                  f"{r['tier2_estimate_s']:.0f} s: start-up {r['build_s']:.1f}, settling {r['settle_s']:.1f}, SPH loop {r['sph_loop_s']:.1f} s at "
                  f"{r['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s, threads {r['threads']}); verdict {r['verdict']}; load {r['loadavg']}")  # fmt: skip
    if a.load:
        print(f"speed beside {a.load} busy process(es): {res['loaded_over_idle']:.2f} x idle")


if __name__ == "__main__":
    main()
