"""Benchmark: Tier 1 of a densely surveyed section (issue 21: 20,000 points in under 2 s and 0.5 GB).

A bowl 100 m wide and 4 m deep, surveyed every 5 mm with 2 cm of noise, written as a profile
file; ``reservoir-slosh assess`` runs on it in a fresh process (so the time includes start-up
and imports, as a user sees it) and the peak resident memory of that process is read back.
Also timed: the geometry checks alone (``Section.from_profile``) and the exact FE solve alone.

    python benchmarks/surveyed_profile.py [--points 20000] [--repeat 3]
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from _load import loadavg


def write_case(folder: Path, n: int) -> Path:
    x = np.linspace(-50, 50, n)
    z = 4 * (x / 45) ** 2 - 4 + 0.02 * np.sin(3.1 * x)
    np.savetxt(folder / "bed.csv", np.column_stack([x, z]), delimiter=",", header="x,z", comments="")
    cfg = folder / "bowl.yaml"
    cfg.write_text("name: surveyed bowl\nreservoir:\n  profile: bed.csv\n  water_level: 0.0\n  freeboard: 1.0\n"
                   "ground_motion:\n  spectrum: {type: jra, level: 2-I}\n")  # fmt: skip
    return cfg


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=20_000)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    from reservoir_slosh.geometry import Section
    from reservoir_slosh.rom.fem import solve_surface_modes

    with tempfile.TemporaryDirectory() as d:
        cfg = write_case(Path(d), a.points)
        exe = Path(sys.executable).with_name("reservoir-slosh")
        walls, rss = [], []
        for _ in range(a.repeat):
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            t0 = time.perf_counter()
            r = subprocess.run([str(exe), "assess", str(cfg), "--json"], capture_output=True, text=True)
            walls.append(time.perf_counter() - t0)
            if r.returncode != 0:
                raise SystemExit(r.stderr)
            rss.append(max(before, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss) / 1e6)  # kB -> GB
        res = json.loads(r.stdout)
        x, z = np.loadtxt(Path(d) / "bed.csv", delimiter=",", skiprows=1).T
        t0 = time.perf_counter()
        s = Section.from_profile(x, z, 0.0, 1.0)
        t_geom = time.perf_counter() - t0
        t0 = time.perf_counter()
        sm = solve_surface_modes(s, 3)
        t_fe = time.perf_counter() - t0
    print(json.dumps({
        "points": a.points, "load_1min": loadavg(),
        "assess_wall_s": {"best": min(walls), "all": [round(w, 3) for w in walls]},
        "assess_peak_rss_gb": max(rss),
        "geometry_checks_s": t_geom, "exact_fe_s": t_fe,
        "mesh": {"bed_points": sm.bed_points, "meshed": sm.bed_points_meshed, "deviation_mm": 1000 * sm.bed_deviation_m, "nodes": sm.n_nodes},
        "period_1_s": res["modes"][0]["period_s"] if "modes" in res else None,
    }, indent=2))  # fmt: skip


if __name__ == "__main__":
    main()
