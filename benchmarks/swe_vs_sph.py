"""Benchmark: where the shallow-water model agrees with SPH (issue 23's validity map).

    python benchmarks/swe_vs_sph.py [--ppd 16] [--ponds r05_s2.5,...] [--scale-g 0.4] [--workers 2] [--json]
                                    [--sph-from RUNS.jsonl]

Ponds 4 m deep with depth / surface width 0.03-0.3 and banks 1:2.5, 1:1 or vertical, freeboard
2 m (run-up, not overflow, is compared), under the 60 s strong-motion window of the Mexico City
SCT 1985 EW record (long-period content, ``configs/records``) scaled to ``--scale-g``. Each pond
runs ``assess --tier 2``'s code path (``api.run_tier2``) with ``tier2.model: both`` at a fixed
SPH resolution (``--ppd`` particles per depth, one thread per run, ``--workers`` runs at once).
Per pond it prints the peak run-up of SPH, of the shallow-water model (with its two-grid
uncertainty) and of Tier 1's linear history, the ratio shallow water / SPH, the first mode's kh
and the wall times of both models (their ratio measured in the same run); ``/proc/loadavg`` beside
every row. ``--sph-from`` takes the SPH side from an earlier run's ``--json`` lines (same ponds,
resolution and scale) and computes only Tier 1 and the shallow-water side again: the SPH runs are
the expensive part, and they do not depend on the shallow-water model or on Tier 1's mode count.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from _load import loadavg  # noqa: E402

DEPTH = 4.0
RATIOS = {"r03": 0.03, "r05": 0.05, "r10": 0.1, "r15": 0.15, "r20": 0.2, "r30": 0.3}
SLOPES = {"s2.5": "1:2.5", "s1": "1:1", "sv": 0.0}
DEFAULT = ["r03_s2.5", "r05_s2.5", "r10_s2.5", "r15_s2.5", "r05_s1", "r10_s1", "r20_s1", "r05_sv", "r10_sv", "r20_sv", "r30_sv"]
RECORD = {"file": str(ROOT / "configs" / "records" / "mexico1985_SCT_t_NS_EW_V_g.txt"), "format": "columns", "units": "g", "time_column": 0,
          "column": 2, "window_s": [25.0, 85.0], "baseline": 1}  # fmt: skip


FREEBOARD_M = 2.0  # run-up compared; --freeboard with --overflow compares the overflow too


def reservoir(pond: str, freeboard: float = FREEBOARD_M) -> dict:
    r, s = pond.split("_")
    return {"surface_width": DEPTH / RATIOS[r], "depth": DEPTH, "slope": SLOPES[s], "freeboard": freeboard, "crest_width": 3.0, "length": 100.0}


def swe_only(pond: str, scale_g: float, sph: dict) -> dict:
    """The shallow-water side of a pond again beside a stored SPH row (``--sph-from``)."""
    import math

    import yaml

    from reservoir_slosh import api, config
    from reservoir_slosh.swe import hybrid

    with tempfile.TemporaryDirectory() as tmp:
        cfg_path = Path(tmp) / f"{pond}.yaml"
        cfg_path.write_text(yaml.safe_dump({"name": pond, "reservoir": reservoir(pond), "ground_motion": {"record": dict(RECORD, scale_to_pga_g=scale_g)},
                                            "analysis": {"damping": 0.005}}))  # fmt: skip
        cfg, base = config.load(cfg_path)
        t1 = api.assess(cfg, base)
    tail = 2.0 * 2 * math.pi / float(t1.modal.omega_rad_s[0])
    t0 = time.perf_counter()
    w = hybrid.assess(t1.section, t1.modal, t1.record, tail, crest_width_m=3.0)
    wall = time.perf_counter() - t0
    top = max(sph["sph_runup_m"].values())
    lin = max(w.linear_peak_m.values())
    return dict(sph, swe_runup_m={k: round(v, 4) for k, v in w.runup_max_m.items()}, swe_uncertainty_m=round(w.uncertainty_m, 4),
                linear_m={k: round(v, 4) for k, v in w.linear_peak_m.items()}, swe_over_sph=round(w.runup_m_max / top, 4) if top > 0 else None,
                linear_over_sph=round(lin / top, 4) if top > 0 else None, first_mode_kh=round(w.first_mode_kh, 3), swe_wall_s=round(wall, 3),
                linear_modes=len(t1.modal.modes), sph_over_swe_time=round(sph["sph_wall_s"] / wall, 1), statement=None, load=loadavg(),
                sph_load=sph.get("load"))  # fmt: skip


def resonant_record(pond: str, folder: Path, amplitude_m: float, periods: float) -> dict:
    """A record block of a sinusoidal table motion ``amplitude_m sin(w_1 t)`` at the pond's first
    exact mode for ``periods`` periods (acceleration -A w^2 sin(w t), m/s2, a columns file)."""
    import math

    import numpy as np

    from reservoir_slosh import api

    from reservoir_slosh.geometry import Section

    r = reservoir(pond)
    n = float(str(r["slope"]).split(":")[1]) if isinstance(r["slope"], str) else 0.0  # 1:n banks, or vertical
    sec = Section.trapezoid(r["surface_width"] - 2 * r["depth"] * n, r["depth"], r["slope"], freeboard=r["freeboard"])
    w = float(api.frequency(sec, "exact", 1).omega_rad_s[0])
    dt = 0.01
    t = np.arange(0.0, periods * 2 * math.pi / w + dt / 2, dt)
    f = folder / "resonant.txt"
    np.savetxt(f, np.column_stack([t, -amplitude_m * w * w * np.sin(w * t)]), fmt="%.6f")
    return {"file": str(f), "format": "columns", "units": "m/s2", "time_column": 0, "column": 1}


def run(pond: str, ppd: float, scale_g: float, forcing: str = "sct", amplitude_m: float = 0.0, periods: float = 6.0,
        freeboard: float = FREEBOARD_M, overflow: bool = False) -> dict:  # fmt: skip
    import yaml

    from reservoir_slosh import api, config

    with tempfile.TemporaryDirectory() as tmp:
        cfg_path = Path(tmp) / f"{pond}.yaml"
        record = dict(RECORD, scale_to_pga_g=scale_g) if forcing == "sct" else resonant_record(pond, Path(tmp), amplitude_m, periods)
        cfg_path.write_text(yaml.safe_dump({"name": pond, "reservoir": reservoir(pond, freeboard), "ground_motion": {"record": record},
                                            "analysis": {"damping": 0.005},
                                            "tier2": {"model": "both", "resolution": "fixed", "particles_per_depth": ppd, "max_particles_per_depth": 400,
                                                      "overflow_zone": "both" if overflow else "none", "threads": 1,
                                                      "checkpoint_interval_s": 1e6}}))  # fmt: skip
        cfg, base = config.load(cfg_path)
        t0 = time.perf_counter()
        s = api.run_tier2(cfg, base, Path(tmp) / "run")
        wall = time.perf_counter() - t0
    w, d = s.shallow_water, s.discrepancy
    sph = max(s.runup_max_m.values())
    return {"pond": pond, "depth_over_width": RATIOS[pond.split("_")[0]], "slope": SLOPES[pond.split("_")[1]], "ppd": ppd, "scale_g": scale_g,
            "forcing": forcing if forcing == "sct" else f"resonant {amplitude_m:g} m x {periods:g} periods", "freeboard_m": freeboard,
            "sph_overflow_m3_per_m": s.overflow_m3_per_m, "swe_overflow_m3_per_m": w.overflow_m3_per_m, "sph_verdict": s.verdict,
            "swe_verdict": w.verdict,
            "sph_runup_m": {k: round(v, 4) for k, v in s.runup_max_m.items()}, "swe_runup_m": {k: round(v, 4) for k, v in w.runup_max_m.items()},
            "swe_uncertainty_m": round(w.uncertainty_m, 4), "linear_m": {k: round(v, 4) for k, v in w.linear_peak_m.items()},
            "swe_over_sph": round(w.runup_m_max / sph, 4) if sph > 0 else None, "linear_over_sph": round(d.height_tier1_linear_history / sph, 4),
            "first_mode_kh": round(w.first_mode_kh, 3), "sph_damping": s.first_mode.damping_ratio, "sph_density_variation": s.max_density_variation,
            "sph_wall_s": round(s.timing.total_s, 2), "swe_wall_s": round(w.wall_time_s, 3), "run_wall_s": round(wall, 1),
            "sph_over_swe_time": round(s.timing.total_s / w.wall_time_s, 1), "statement": d.swe_statement, "load": loadavg()}  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ppd", type=float, default=16.0)
    ap.add_argument("--ponds", default=",".join(DEFAULT))
    ap.add_argument("--scale-g", type=float, default=0.4)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--forcing", choices=("sct", "resonant"), default="sct",
                    help="resonant: a sinusoidal table motion at each pond's first mode (--amplitude-m, --periods) instead of the record")
    ap.add_argument("--amplitude-m", type=float, default=0.02)
    ap.add_argument("--periods", type=float, default=6.0)
    ap.add_argument("--freeboard", type=float, default=FREEBOARD_M, help="[m] (2 m: the run-up is compared, not the overflow)")
    ap.add_argument("--overflow", action="store_true", help="build the crest platforms and sinks (tier2.overflow_zone: both)")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--sph-from", help="reuse the SPH side of these --json lines; compute Tier 1 and the shallow-water side again")
    a = ap.parse_args()
    ponds = a.ponds.split(",")

    def results():
        if a.sph_from:
            stored = {}
            for line in Path(a.sph_from).read_text().splitlines():
                if line.startswith("{") and "sph_runup_m" in line:
                    d = json.loads(line)
                    if d["ppd"] == a.ppd and d["scale_g"] == a.scale_g:
                        stored[d["pond"]] = d
            yield from (swe_only(p, a.scale_g, stored[p]) for p in ponds if p in stored)
        else:
            with ProcessPoolExecutor(a.workers) as ex:
                n = len(ponds)
                yield from ex.map(run, ponds, [a.ppd] * n, [a.scale_g] * n, [a.forcing] * n, [a.amplitude_m] * n, [a.periods] * n,
                                  [a.freeboard] * n, [a.overflow] * n)

    for r in results():
        if a.json:
            print(json.dumps(r), flush=True)
        else:
            print(f"{r['pond']:9s} h/W {r['depth_over_width']:.2f} kh1 {r['first_mode_kh']:.2f}  SPH {r['sph_runup_m']['left']:.3f}/{r['sph_runup_m']['right']:.3f}"
                  f"  SWE {r['swe_runup_m']['left']:.3f}/{r['swe_runup_m']['right']:.3f} +- {r['swe_uncertainty_m']:.3f}"
                  f"  linear {r['linear_m']['left']:.3f}/{r['linear_m']['right']:.3f}  SWE/SPH {r['swe_over_sph']:.3f}  linear/SPH "
                  f"{r['linear_over_sph']:.3f}  time SPH {r['sph_wall_s']:.1f} s SWE {r['swe_wall_s']:.2f} s  load {r['load']}", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
