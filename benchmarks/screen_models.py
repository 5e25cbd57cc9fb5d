"""Benchmark: a screen's Tier 2 by SPH alone against the cheapest valid model first (tier2.model auto).

    python benchmarks/screen_models.py [--inventory configs/inventory_realistic.csv]
        [--record-config configs/records/sct_realistic.yaml] [--workers 2] [--models sph,auto] [--json]

Screens the inventory with ``--tier2 all`` once per model (``--tier2-model``), every pond to Tier
2, on ``--workers`` processes of one thread each, in one run of this script; prints per model the
wall time of the whole screen and per pond the final verdict, the model that gave it and its
Tier 2 wall time; then whether the verdicts agree and the ratio of the wall times, with
``/proc/loadavg`` beside every figure (docs/swe.md, "Model selection", holds the numbers).
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

from _load import loadavg as _loadavg  # noqa: E402 (the benchmarks' folder is on sys.path when run as a script)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--inventory", default=str(ROOT / "configs" / "inventory_realistic.csv"))
    ap.add_argument("--record-config", default=str(ROOT / "configs" / "records" / "sct_realistic.yaml"))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--models", default="sph,auto")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    out = {"inventory": a.inventory, "workers": a.workers, "runs": {}}
    with tempfile.TemporaryDirectory() as d:
        for model in a.models.split(","):
            o = Path(d) / model
            cmd = [sys.executable, "-m", "reservoir_slosh.cli.main", "screen", a.inventory, "--out", str(o), "--tier2", "all", "--tier2-model", model,
                   "--record-config", a.record_config, "--workers", str(a.workers), "--no-plots", "--json"]  # fmt: skip
            load0 = _loadavg()
            t0 = time.perf_counter()
            s = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
            wall = time.perf_counter() - t0
            rows = {r["id"]: r for r in csv.DictReader((o / "results.csv").open(encoding="utf-8"))}
            out["runs"][model] = {"wall_time_s": wall, "loadavg_before": load0, "loadavg_after": _loadavg(), "tier2_complete": s["tier2_complete"],
                                  "ponds": {k: {"final_verdict": r["final_verdict"], "tier1_verdict": r["verdict"], "model": r["tier2_model"],
                                                "runup_max_m": r["runup_max_m"], "runup_uncertainty_m": r["runup_uncertainty_m"],
                                                "swe_runup_m": r["swe_runup_m"], "tier2_wall_time_s": r["tier2_wall_time_s"]} for k, r in rows.items()}}  # fmt: skip
    models = list(out["runs"])
    if len(models) == 2:
        p, q = (out["runs"][m]["ponds"] for m in models)
        out["same_verdicts"] = sum(p[k]["final_verdict"] == q[k]["final_verdict"] for k in p)
        out["wall_time_ratio"] = out["runs"][models[1]]["wall_time_s"] / out["runs"][models[0]]["wall_time_s"]
    if a.json:
        print(json.dumps(out))
        return
    for m, r in out["runs"].items():
        print(f"--tier2-model {m}: {len(r['ponds'])} ponds, Tier 2 for {r['tier2_complete']}, {r['wall_time_s']:.1f} s on {a.workers} worker(s) "
              f"(load {r['loadavg_before']} -> {r['loadavg_after']})")  # fmt: skip
        for k, x in r["ponds"].items():
            print(f"  {k}: Tier 1 {x['tier1_verdict']:8s} final {x['final_verdict']:8s} by {x['model']:3s} run-up {x['runup_max_m']} "
                  f"+- {x['runup_uncertainty_m'] or '?'} (shallow water {x['swe_runup_m'] or '-'}) {x['tier2_wall_time_s']} s")  # fmt: skip
    if "same_verdicts" in out:
        print(f"same final verdicts: {out['same_verdicts']} of {len(p)}; wall time {models[1]} / {models[0]} = {out['wall_time_ratio']:.3f}")


if __name__ == "__main__":
    main()
