"""Benchmark: what the time step costs in accuracy, on the validations whose answer it can move.

    python benchmarks/cfl_accuracy.py [--cfl 0.25 0.5] [--members 3] [--bore-members 1] [--workers 2] [--json docs/cfl_accuracy.json]

The engine's default CFL number is 0.25 (the validations' setting, ``sph.settings.Settings``);
Tier 2 runs at 0.5 (``tier2.cfl``, half the cost). The stability map shows both stable, and a
20-per-depth rectangle has the same omega_1 and damping at 0.25-0.8. This measures the cases
where the particle flow is less regular, each at every ``--cfl``:

* Table 5 of Ono et al. (2008): the 21 sloping tanks (L = 60 m, banks 0-60 deg, h = 10-30 m) at
  10 per depth (the test suite's resolution), omega_1 by free decay against the exact modes:
  the mean and the largest |error| over the 21 tanks, for each of ``--members`` runs whose
  initial particles differ by 1e-9 spacings (``cases.displace_fluid``; member 0 the lattice as
  built). The particle flow amplifies such a difference, so one run's error is one draw of a
  spread, which the members measure;
* Table 4's two rectangles at 10 per depth: omega_1 by free decay and by the sine sweep;
* Bouscasse et al. (2013) Series 5 at 6 per depth (the bore of the test suite): each bore's
  arrival phase [deg] and crest error [% of the largest measured elevation], ``--bore-members``
  members;
* Tier 2's own answer: the run-up on each bank of the example tameike under the SCT 1985 record
  (``configs/tameike_sct1985.yaml``, SPH, its default plan but for the CFL number), with the
  uncertainty Tier 2 states for it.

Every run is on one thread, ``--workers`` at a time. Prints a table, each run's wall time and
``/proc/loadavg``; ``--json`` writes all of it (docs/cfl_accuracy.json, quoted in docs/tier2.md).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from _load import loadavg

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def _settings(cfl: float, **over):
    from reservoir_slosh.sph import solver

    return solver.Settings(cfl=cfl, threads=1, **over)


def table5_run(cfl: float, member: int) -> dict:
    from reservoir_slosh.validation import cases as C

    t0 = time.perf_counter()
    rows = C.table5(10, settings=_settings(cfl), seed=member or None)
    err = [x["sph_error_pct"] for x in rows]
    failed = [x["failed"] for x in rows if x["failed"]]
    ok = [abs(e) for e in err if e is not None]
    return {"case": "table5", "cfl": cfl, "member": member, "error_pct": err, "failed": failed, "mean_abs_error_pct": float(np.mean(ok)),
            "max_abs_error_pct": float(np.max(ok)), "wall_time_s": time.perf_counter() - t0}  # fmt: skip


def table4_run(cfl: float, member: int) -> dict:
    from reservoir_slosh.validation import cases as C

    t0 = time.perf_counter()
    rows = C.table4(10, sweep=True, settings=_settings(cfl))
    return {"case": "table4", "cfl": cfl, "member": member, "free_decay_error_pct": [x["free_decay"]["error_pct"] for x in rows],
            "sine_sweep_error_pct": [x["sine_sweep"]["error_pct"] for x in rows], "wall_time_s": time.perf_counter() - t0}  # fmt: skip


def bore_run(cfl: float, member: int) -> dict:
    from reservoir_slosh.validation import experiments as E

    t0 = time.perf_counter()
    b = E.bouscasse(6, settings=_settings(cfl, c0=13.0, max_density_variation=0.15), seed=member or None)
    phases = [x["phase_error_deg"] for x in b["extrema"] if x["kind"] == "up-crossing"]
    crests = [100 * abs(x["error_m"]) / b["max_exp_m"] for x in b["extrema"] if x["kind"] == "crest"]
    return {"case": "bouscasse", "cfl": cfl, "member": member, "arrival_phase_deg": phases, "crest_error_pct": crests,
            "mean_abs_phase_deg": float(np.mean(np.abs(phases))), "mean_crest_error_pct": float(np.mean(crests)), "steps": b["steps"],
            "wall_time_s": time.perf_counter() - t0}  # fmt: skip


def tameike_run(cfl: float, member: int) -> dict:
    import tempfile

    from reservoir_slosh import api, config

    cfg, base = config.load(ROOT / "configs" / "tameike_sct1985.yaml")
    cfg["tier2"].update(cfl=cfl, model="sph", threads=1)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as d:
        r = api.run_tier2(cfg, base, Path(d) / "run").to_json()
    return {"case": "tameike", "cfl": cfl, "member": member, "runup_max_m": r["runup_max_m"], "runup_uncertainty_m": r.get("runup_uncertainty_m"),
            "verdict": r["verdict"], "steps": r["steps"], "wall_time_s": time.perf_counter() - t0}  # fmt: skip


def _call(job):
    fn, cfl, member = job
    return fn(cfl, member)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cfl", type=float, nargs="+", default=[0.25, 0.5])
    ap.add_argument("--members", type=int, default=3, help="Table 5 ensemble members per CFL")
    ap.add_argument("--bore-members", type=int, default=1, help="Bouscasse ensemble members per CFL")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", type=Path)
    a = ap.parse_args()
    jobs = [(bore_run, c, m) for c in a.cfl for m in range(a.bore_members)]  # the longest first
    jobs += [(table5_run, c, m) for c in a.cfl for m in range(a.members)] + [(table4_run, c, 0) for c in a.cfl]
    jobs += [(tameike_run, c, 0) for c in a.cfl]
    load0 = loadavg()
    t0 = time.perf_counter()
    with ProcessPoolExecutor(a.workers) as ex:
        runs = list(ex.map(_call, jobs))
    wall = time.perf_counter() - t0
    print(f"load {load0} -> {loadavg()}, {len(runs)} runs on {a.workers} workers in {wall:.0f} s")
    print("\nTable 5 (21 sloping tanks, 10 per depth): |omega_1 error| [%] over the tanks, mean / largest, per member")
    for c in a.cfl:
        rs = [r for r in runs if r["case"] == "table5" and r["cfl"] == c]
        if not rs:  # --members 0
            continue
        print(f"  CFL {c:<5g} " + "  ".join(f"{r['mean_abs_error_pct']:.2f} / {r['max_abs_error_pct']:.2f}" for r in rs)
              + f"   ({np.mean([r['wall_time_s'] for r in rs]):.0f} s a run)" + ("  FAILED: " + "; ".join(f for r in rs for f in r["failed"]) if any(r["failed"] for r in rs) else ""))
    print("Table 4 (rectangles, 10 per depth): omega_1 error [%] by free decay, by sine sweep")
    for r in (r for r in runs if r["case"] == "table4"):
        print(f"  CFL {r['cfl']:<5g} " + ", ".join(f"{e:+.2f}" for e in r["free_decay_error_pct"]) + " ; " + ", ".join(f"{e:+.2f}" for e in r["sine_sweep_error_pct"]))
    print("Bouscasse Series 5 (6 per depth): arrival phases [deg]; crests low by [% of the largest measured]")
    for r in (r for r in runs if r["case"] == "bouscasse"):
        print(f"  CFL {r['cfl']:<5g} member {r['member']}: " + ", ".join(f"{p:+.1f}" for p in r["arrival_phase_deg"]) + " ; "
              + ", ".join(f"{e:.1f}" for e in r["crest_error_pct"]) + f" (mean {r['mean_crest_error_pct']:.1f}; {r['steps']} steps, {r['wall_time_s']:.0f} s)")
    print("Tier 2, example tameike (SCT 1985, 8 per depth): run-up left / right [m], its stated uncertainty, the verdict")
    for r in (r for r in runs if r["case"] == "tameike"):
        u = r["runup_uncertainty_m"]
        print(f"  CFL {r['cfl']:<5g} {r['runup_max_m']['left']:.3f} / {r['runup_max_m']['right']:.3f}" + (f" +- {u:.3f}" if u is not None else "")
              + f"  {r['verdict']} ({r['steps']} steps, {r['wall_time_s']:.0f} s)")
    if a.json:
        a.json.write_text(json.dumps({"benchmark": "benchmarks/cfl_accuracy.py", "date": time.strftime("%Y-%m-%d"), "load_before": load0,
                                      "load_after": loadavg(), "workers": a.workers, "wall_time_s": wall, "runs": runs}, indent=1) + "\n")  # fmt: skip
        print(f"wrote {a.json}")


if __name__ == "__main__":
    main()
