"""Benchmark: Tier 2 in a screen, ponds per hour per core, and how it scales from 1 to 2 workers.

    python benchmarks/screen_tier2.py [--ponds 4] [--workers 1,2] [--dask] [--json]

The inventory is ``--ponds`` copies of the example tameike (``configs/tameike_sct1985.yaml``:
80 m at the surface, 4 m deep, 1:2.5 banks, 1 m freeboard) under its record (60 s of SCT 1985
EW scaled to 0.4 g), screened with ``--tier2 all`` so that every pond runs Tier 2 at the default
plan, one thread per pond. For each worker count it prints the wall time of the whole screen,
ponds per hour, ponds per hour per worker (= per core: one thread each), and the speed-up over
one worker, with ``/proc/loadavg``. ``--dask`` runs the ponds on a Dask ``LocalCluster``
(``--scheduler local``) instead of the local process pool.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


from _load import loadavg as _loadavg  # noqa: E402 (the benchmarks' folder is on sys.path when run as a script)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--ponds", type=int, default=4)
    ap.add_argument("--workers", default="1,2")
    ap.add_argument("--dask", action="store_true")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    cfg = yaml.safe_load((ROOT / "configs" / "tameike_sct1985.yaml").read_text())
    rec = dict(cfg["ground_motion"]["record"], file=str(ROOT / "configs" / cfg["ground_motion"]["record"]["file"]))
    r = cfg["reservoir"]
    out = {"ponds": a.ponds, "runs": []}
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        (d / "rec.yaml").write_text(yaml.safe_dump(rec))
        rows = ["id,surface_width,depth,slope,freeboard,length,spectrum"]
        rows += [f"T{k:02d},{r['surface_width']},{r['depth']},{r['slope']},{r['freeboard']},{r['length']},jra:2-I:II:A" for k in range(a.ponds)]
        (d / "inv.csv").write_text("\n".join(rows) + "\n")
        base = None
        for w in (int(x) for x in a.workers.split(",")):
            cmd = [sys.executable, "-m", "reservoir_slosh.cli.main", "screen", str(d / "inv.csv"), "--out", str(d / f"o{w}"), "--tier2", "all",
                   "--record-config", str(d / "rec.yaml"), "--workers", str(w), "--no-plots", "--json"]  # fmt: skip
            if a.dask:
                cmd += ["--scheduler", "local"]
            t0 = time.perf_counter()
            s = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
            wall = time.perf_counter() - t0
            assert s["tier2_complete"] == a.ponds, s
            per_hour = a.ponds / wall * 3600
            base = base or per_hour
            out["runs"].append({"workers": w, "wall_time_s": wall, "ponds_per_hour": per_hour, "ponds_per_hour_per_core": per_hour / w,
                                "speedup_over_one_worker": per_hour / base, "pond_seconds": s["tier2_wall_time_s"] / a.ponds,
                                "estimate_s_per_pond": s["tier2_estimate_s"] / a.ponds, "loadavg": _loadavg()})  # fmt: skip
    if a.json:
        print(json.dumps(out))
        return
    for x in out["runs"]:
        print(f"{x['workers']} worker(s){' on Dask' if a.dask else ''}: {a.ponds} tameike ponds in {x['wall_time_s']:.1f} s = {x['ponds_per_hour']:.0f} ponds/h "
              f"({x['ponds_per_hour_per_core']:.0f} per core), {x['speedup_over_one_worker']:.2f} x one worker; "
              f"{x['pond_seconds']:.1f} s per pond (estimate {x['estimate_s_per_pond']:.1f} s); load {x['loadavg']}")  # fmt: skip


if __name__ == "__main__":
    main()
