"""Wall time of ``assess --tier 2`` on the example tameike (issue 5 goal: < 2 min on 2 cores
for a 60 s record).

    python benchmarks/tier2_tameike.py [--out DIR] [--json]

Runs the CLI exactly as a user would (a fresh process: numba's on-disk cache is warm after
the first run of the project) on ``configs/tameike_sct1985.yaml`` (60 s window of the
Mexico City SCT 1985 EW record, default resolution) and prints the wall time of the whole
command, the SPH part and its particle-steps per second.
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=None, help="run folder (default: a temporary one)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args()
    out = a.out or Path(tempfile.mkdtemp()) / "tameike"
    cmd = [sys.executable, "-m", "reservoir_slosh.cli.main", "assess", str(ROOT / "configs" / "tameike_sct1985.yaml"), "--tier", "2", "--out", str(out), "--json"]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    s = json.loads((out / "summary.json").read_text())
    res = {
        "command_wall_time_s": wall,
        "sph_wall_time_s": s["wall_time_s"],
        "particles": s["particles"],
        "steps": s["steps"],
        "settle_steps": s["settle_steps"],
        "simulated_s": s["plan"]["duration_s"],
        "record_s": s["plan"]["record_duration_s"],
        "particle_steps_per_s": s["particles"] * s["steps"] / s["wall_time_s"],
        "verdict": s["verdict"],
        "runup_max_m": s["runup_max_m"],
    }
    if a.json:
        print(json.dumps(res))
    else:
        print(f"assess --tier 2 (tameike, {res['record_s']:.0f} s record + tail = {res['simulated_s']:.0f} s simulated): "
              f"{wall:.1f} s wall ({res['sph_wall_time_s']:.1f} s SPH, {res['particles']} particles x {res['steps']} steps, "
              f"{res['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s); verdict {res['verdict']}")  # fmt: skip


if __name__ == "__main__":
    main()
