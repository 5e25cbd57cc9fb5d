"""Regenerate the Tier 2 validation numbers and figures of docs/tier2.md.

    python docs/scripts/tier2_validation.py            # ~6 min on 2 cores
    python docs/scripts/tier2_validation.py tameike    # only the example (the other parts kept)
    python docs/scripts/tier2_validation.py resonance  # only the resonance (the other parts kept)

Writes docs/tier2_validation.json and docs/figures/tier2_*.png:
* resonance: rectangle 1 x 0.5 m, 16 particles per depth, forced at omega_1 (table motion 5 mm)
  for 10 periods: SPH vs the linear modal history, cycle by cycle, inviscid as the engine is (and
  Tier 1's history at the config's 0.5 % damping beside it, which the engine does not model);
* overflow: rectangle with 10 cm freeboard forced at resonance (15 mm, 4 periods) at 10, 14, 20,
  28, 40 and 56 particles per depth, and the convergence of the volume (successive ratios 1.4);
* the example tameike under the Mexico City SCT 1985 EW record (configs/tameike_sct1985.yaml).
"""

from __future__ import annotations

import json
import math
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
G = 9.81


def _record(path, A, T, duration, dt=0.002):
    from reservoir_slosh.motion.synthetic import write_harmonic_record

    write_harmonic_record(path, A, T, duration, dt)
    return path


def _cfg(d, rec, reservoir, tier2):
    p = d / "cfg.yaml"
    p.write_text(yaml.safe_dump({"name": "validation", "reservoir": reservoir,
                                 "ground_motion": {"record": {"file": str(rec), "format": "columns", "units": "m/s2", "time_column": 0, "column": 1}},
                                 "analysis": {"modes": 3, "damping": 0.005}, "tier2": tier2}))  # fmt: skip
    return p


def _convergence(ppd, vol) -> dict:
    """The overflow volume against resolution: each volume's difference from the finest two's mean
    (the reference), and Richardson's observed order and extrapolation from each consecutive
    triple (spacing ratio r; order p = ln(d1 / d2) / ln r where d1, d2 are the successive changes,
    defined only when they have the same sign and shrink)."""
    ref = 0.5 * (vol[-1] + vol[-2])
    triples = []
    for k in range(len(vol) - 2):
        r = ppd[k + 1] / ppd[k]
        d1, d2 = vol[k + 1] - vol[k], vol[k + 2] - vol[k + 1]
        p = math.log(d1 / d2) / math.log(r) if d1 * d2 > 0 and abs(d2) < abs(d1) else None
        ext = vol[k + 2] + d2 / (r**p - 1) if p else None
        triples.append({"particles_per_depth": ppd[k : k + 3], "observed_order": p, "richardson_m3_per_m": ext})
    return {"reference_m3_per_m": ref, "reference": f"mean of {ppd[-2]} and {ppd[-1]} per depth",
            "error_vs_reference_pct": [100 * (v / ref - 1) for v in vol], "finest_change_pct": 100 * (vol[-1] / vol[-2] - 1),
            "triples": triples}  # fmt: skip


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from reservoir_slosh import api, config
    from reservoir_slosh.jsonio import to_jsonable
    from reservoir_slosh.render.tier2 import plot_peak_snapshots, plot_runup
    from reservoir_slosh.tier2 import probes as PR

    only_tameike = sys.argv[1:] == ["tameike"]
    only_resonance = sys.argv[1:] == ["resonance"]

    figs = ROOT / "docs" / "figures"
    out: dict = {}
    w1 = math.sqrt(G * math.pi * math.tanh(math.pi * 0.5))
    T1 = 2 * math.pi / w1
    rect = {"bottom_width": 1.0, "depth": 0.5, "slope": 0.0, "freeboard": 0.3}
    path = ROOT / "docs" / "tier2_validation.json"
    if only_tameike or only_resonance:
        out = json.loads(path.read_text())
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        if only_tameike:
            return _tameike(out, figs, path, plot_runup, plot_peak_snapshots, to_jsonable, api, config)
        _resonance(out, d, figs, plt, api, config, PR, T1, rect)
        if only_resonance:
            path.write_text(json.dumps(to_jsonable(out), indent=2, default=float))
            return
        # --- overflow convergence
        rec = _record(d / "ovf.txt", 0.015, T1, 4 * T1)
        ov = []
        for ppd in (10, 14, 20, 28, 40, 56):
            cfg, base = config.load(_cfg(d, rec, dict(rect, freeboard=0.1, crest_width=0.1),
                                         {"particles_per_depth": ppd, "tail_s": 0.5, "overflow_zone": "both", "max_particles_per_depth": 100}))  # fmt: skip
            t0 = time.perf_counter()
            s = api.run_tier2(cfg, base, d / f"ovf{ppd}")
            ov.append({"particles_per_depth": ppd, "particles_over_freeboard": ppd * 0.1 / 0.5, "overflow_m3_per_m": s.overflow_m3_per_m,
                       "by_side": s.overflow_m3_per_m_by_side, "wall_constraint": s.wall,
                       "mass_balance_relative_error": s.mass_balance["relative_error"], "particles": s.particles,
                       "wall_time_s": time.perf_counter() - t0, "events": len(s.exceedance_events)})  # fmt: skip
            print(ov[-1], flush=True)
        out["overflow"] = ov
        out["overflow_convergence"] = _convergence([o["particles_per_depth"] for o in ov], [o["overflow_m3_per_m"] for o in ov])
    _tameike(out, figs, path, plot_runup, plot_peak_snapshots, to_jsonable, api, config)


def _resonance(out, d, figs, plt, api, config, PR, T1, rect) -> None:
    """Growth, then departure: the rectangle forced at omega_1 (5 mm, 10 periods, 16 per depth)
    against the inviscid linear modal history (the fluid the engine models) and, beside it, Tier
    1's history at the config's damping (0.5 %), which damps the resonant build-up (by 14 % after
    10 periods) where the inviscid engine has only its numerical damping."""
    from reservoir_slosh.tier2.run import linear_history
    from reservoir_slosh.validation.experiments import cycle_peak_ratios

    rec = _record(d / "res.txt", 0.005, T1, 10 * T1)
    cfg, base = config.load(_cfg(d, rec, rect, {"particles_per_depth": 16, "tail_s": 0.0}))
    t0 = time.perf_counter()
    s = api.run_tier2(cfg, base, d / "res")
    rows, damped = s.rows, s.linear
    lin = linear_history(s.tier1, s.plan, damping=0.0)
    t = rows[:, 0]
    y = rows[:, PR.col("runup_particle_right_m")]  # a vertical wall: the particle run-up (docs/tier2.md, Limits)
    out["resonance"] = {"cycle_peak_ratio_sph_to_linear": cycle_peak_ratios(t, y, lin.time_s, lin.eta_right_m, T1, range(10)),
                        "cycle_peak_ratio_sph_to_linear_damped": cycle_peak_ratios(t, y, damped.time_s, damped.eta_right_m, T1, range(10)),
                        "cycle_peak_ratio_gauge_to_linear": cycle_peak_ratios(t, rows[:, PR.col("runup_right_m")], lin.time_s, lin.eta_right_m, T1, range(10)),
                        "linear_reference": "inviscid (damping 0); _damped: Tier 1's analysis.damping 0.005",
                        "linear_peak_m": float(lin.eta_right_m.max()), "linear_damped_peak_m": float(damped.eta_right_m.max()),
                        "sph_peak_m": float(y.max()), "wall_time_s": time.perf_counter() - t0}  # fmt: skip
    print(out["resonance"], flush=True)
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(t, y, label="SPH run-up (particle), right wall (16 per depth)")
    ax.plot(lin.time_s, lin.eta_right_m, "--", label="linear modal history, inviscid")
    ax.plot(damped.time_s, damped.eta_right_m, ":", color="0.5", label="linear, 0.5 % damping (Tier 1's default)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("wall elevation [m]")
    ax.set_title("rectangle 1 x 0.5 m forced at omega_1 (table motion 5 mm)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.savefig(figs / "tier2_resonance.png", dpi=110)
    plt.close(fig)


def _tameike(out, figs, path, plot_runup, plot_peak_snapshots, to_jsonable, api, config):
    """The example tameike end to end (the default plan: resolution auto) into ``out`` and ``path``."""
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "tameike_sct1985"
        cfg, base = config.load(ROOT / "configs" / "tameike_sct1985.yaml")
        t0 = time.perf_counter()
        s = api.run_tier2(cfg, base, run_dir)
        wall = time.perf_counter() - t0
        plot_runup(s, figs / "tier2_tameike_runup.png")
        plot_peak_snapshots(s, run_dir, figs / "tier2_tameike_snapshots.png")
    pub = {k: v for k, v in to_jsonable(s).items() if k not in ("plan", "section")}
    pub["run_wall_time_s"] = wall
    out["tameike_sct1985"] = pub
    path.write_text(json.dumps(to_jsonable(out), indent=2, default=float))
    print(json.dumps(out["resonance"]), json.dumps(pub["tier_discrepancy"]), sep="\n")


if __name__ == "__main__":
    main()
