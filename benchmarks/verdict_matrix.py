"""Benchmark: the verdict matrix of issue 22. Is a Tier 2 verdict under ``tier2.resolution: auto``
the verdict of a run twice as fine, and does its stated uncertainty cover that run's answer?

    python benchmarks/verdict_matrix.py [--ponds M01,M02] [--workers 2] [--factor 2] [--json FILE]

The shipped matrix ``configs/inventory_verdict_matrix.csv``: twelve small ponds (5-14 m wide,
0.8-1.8 m deep, banks 1:1.5-1:2.5, freeboards 0.15-0.32 m) whose freeboards put Tier 1's
utilisation at 0.49-1.56 under ``configs/records/kobe_matrix.yaml`` (Kobe JMA 000 as recorded,
PGA 0.83 g, its 10 s of strong motion); Tier 1 reaches half the freeboard in eleven, so their
crest platforms and sinks are built and the ponds above a utilisation of about one overflow.
Every pond runs ``assess --tier 2``'s code path (``api.run_tier2``, SPH only, one thread) twice:
under ``resolution: auto`` (the default: one run, refined while the verdict is inside its band)
and as a reference run of ``--factor`` times the finest ``auto`` resolution's particles per depth
(the same plan otherwise: the same overflow zone, record and tail). Per pond it prints both
verdicts, the utilisations, the ``auto`` band and whether it covers the reference's utilisation,
the overflow volumes (with ``auto``'s band where it refined), the resolutions and wall times;
then the totals with ``/proc/loadavg``. The ponds run ``--workers`` at a time (each pond's two
runs one after the other, the reference needs ``auto``'s finest resolution).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from _load import loadavg  # noqa: E402

INVENTORY = ROOT / "configs" / "inventory_verdict_matrix.csv"
RECORD_CONFIG = ROOT / "configs" / "records" / "kobe_matrix.yaml"
SEVERITY = {"PASS": 0, "MARGINAL": 1, "EXCEEDS": 2}


def ponds() -> dict:
    """The matrix's ponds, ``{id: reservoir block}``, read from the shipped inventory."""
    with INVENTORY.open(encoding="utf-8") as f:
        return {r["id"]: {"surface_width": float(r["surface_width"]), "depth": float(r["depth"]), "slope": r["slope"],
                          "freeboard": float(r["freeboard"]), "length": float(r["length"])} for r in csv.DictReader(f)}  # fmt: skip


def record() -> dict:
    import yaml

    rec = yaml.safe_load(RECORD_CONFIG.read_text(encoding="utf-8"))
    return dict(rec, file=str(RECORD_CONFIG.parent / rec["file"]))


def run(pond: str, reservoir: dict, tier2: dict, out: Path) -> dict:
    """One ``assess --tier 2`` of the pond with ``tier2`` (SPH, one thread) into ``out``."""
    import yaml

    from reservoir_slosh import api, config

    cfg_path = out.parent / f"{out.name}.yaml"
    cfg_path.write_text(yaml.safe_dump({"name": pond, "reservoir": reservoir, "ground_motion": {"record": record()},
                                        "analysis": {"modes": 3, "damping": 0.005},
                                        "tier2": dict(tier2, model="sph", threads=1, checkpoint_interval_s=1e6)}))  # fmt: skip
    cfg, base = config.load(cfg_path)
    t0 = time.perf_counter()
    s = api.run_tier2(cfg, base, out)
    wall = time.perf_counter() - t0
    u = s.uncertainty
    return {"verdict": s.verdict, "utilisation": s.utilisation, "runup_m": u.runup_m, "side": u.side, "uncertainty_m": u.uncertainty_m,
            "band": list(u.utilisation_band), "stable": u.verdict_stable, "reason": u.reason,
            "resolutions": [lv.particles_per_depth for lv in u.levels], "levels": [lv.to_json() for lv in u.levels],
            "overflow_m3_per_m": s.overflow_m3_per_m,
            "overflow_band_m3_per_m": list(u.overflow_band_m3_per_m) if u.overflow_band_m3_per_m else None,
            "particles": s.particles, "steps": s.steps, "wall_s": wall, "load": loadavg()}  # fmt: skip


def pond_pair(pond: str, reservoir: dict, factor: float, tmp: str) -> dict:
    """``auto``, then the reference at ``factor`` x its finest particles per depth. A run that
    fails (a blow-up) is reported as the row's ``failed``, never hidden."""
    from reservoir_slosh.errors import ReservoirSloshError

    try:
        auto = run(pond, reservoir, {"resolution": "auto"}, Path(tmp) / f"{pond}_auto")
    except ReservoirSloshError as e:
        row = {"pond": pond, "failed": f"auto: {str(e).splitlines()[0]}"}
        print(json.dumps(row), flush=True)
        return row
    ppd = factor * max(auto["resolutions"])
    try:
        ref = run(pond, reservoir, {"particles_per_depth": ppd, "max_particles_per_depth": 400}, Path(tmp) / f"{pond}_reference")
    except ReservoirSloshError as e:
        row = {"pond": pond, "auto": auto, "failed": f"reference at {ppd:.3g} per depth: {str(e).splitlines()[0]}"}
        print(json.dumps(row), flush=True)
        return row
    lo, hi = auto["band"]
    ob = auto["overflow_band_m3_per_m"]
    row = {"pond": pond, "auto": auto, "reference": ref, "verdict_equal": auto["verdict"] == ref["verdict"],
           "band_covers_reference": lo <= ref["utilisation"] <= hi,
           "overflow_band_covers_reference": None if ob is None else ob[0] <= ref["overflow_m3_per_m"] <= ob[1]}  # fmt: skip
    print(json.dumps(row), flush=True)
    return row


def main() -> None:
    ap = argparse.ArgumentParser()
    all_ponds = ponds()
    ap.add_argument("--ponds", default=",".join(all_ponds))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--factor", type=float, default=2.0, help="the reference's particles per depth over auto's finest")
    ap.add_argument("--json", type=Path, help="write the rows and totals to this file")
    a = ap.parse_args()
    names = a.ponds.split(",")
    print(f"load at start {loadavg()}", flush=True)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp, ProcessPoolExecutor(a.workers) as pool:
        rows = list(pool.map(pond_pair, names, [all_ponds[p] for p in names], [a.factor] * len(names), [tmp] * len(names)))
    wall = time.perf_counter() - t0
    print(f"\n{'pond':5} {'T2 auto (ppd)':>22} {'band':>11} {'reference (ppd)':>22} {'equal':>6} {'covers':>7} "
          f"{'overflow auto / ref [m3/m]':>27} {'time auto / ref [s]':>20}")  # fmt: skip
    for r in rows:
        if "failed" in r:
            print(f"{r['pond']:5} failed: {r['failed']}")
            continue
        au, rf = r["auto"], r["reference"]
        res = "/".join(f"{p:g}" for p in au["resolutions"])
        print(f"{r['pond']:5} {au['verdict']:>8} {au['utilisation']:5.2f} ({res:>7}) {au['band'][0]:5.2f}-{au['band'][1]:4.2f} "
              f"{rf['verdict']:>8} {rf['utilisation']:5.2f} ({rf['resolutions'][0]:6.3g}) {str(r['verdict_equal']):>6} "
              f"{str(r['band_covers_reference']):>7} {au['overflow_m3_per_m']:12.4f} / {rf['overflow_m3_per_m']:.4f} "
              f"{au['wall_s']:9.1f} / {rf['wall_s']:.1f}")  # fmt: skip
    done = [r for r in rows if "failed" not in r]
    totals = {"ponds": len(rows), "failed": [r["pond"] for r in rows if "failed" in r], "verdicts_equal": sum(r["verdict_equal"] for r in done),
              "safe_side": sum(SEVERITY[r["auto"]["verdict"]] > SEVERITY[r["reference"]["verdict"]] for r in done),
              "bands_cover": sum(r["band_covers_reference"] for r in done),
              "auto_s": sum(r["auto"]["wall_s"] for r in done), "reference_s": sum(r["reference"]["wall_s"] for r in done),
              "wall_s": wall, "workers": a.workers, "load_end": loadavg()}  # fmt: skip
    print(json.dumps(totals))
    if a.json:
        a.json.write_text(json.dumps({"rows": rows, "totals": totals}, indent=1))


if __name__ == "__main__":
    main()
