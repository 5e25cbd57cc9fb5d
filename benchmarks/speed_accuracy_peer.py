"""Benchmark: speed against accuracy of omega_1 on the 40-degree tank, with PySPH beside our SPH in
the same run, from the same particles (issue 25: the validation report's chart with the peer).

    python benchmarks/speed_accuracy_peer.py --pysph-python PYSPH_VENV/bin/python [--ppds 6,10,16,24] [--json FILE] [--figure FILE]

The case is the validation report's frequency case (docs/validation.md, "Speed against
accuracy"): the 1 x 0.5 m tank with 40-degree banks, a free decay over 4 periods from the exact
first mode's surface at 2 % of the depth, omega_1 identified from the surface projected on the
mode's shape (``validation.cases.free_decay``), against the exact FE at resolution 10. Ours runs
every method of the report's chart (``validation.maps.speed_accuracy``, without its sine sweep);
then, for each resolution, PySPH 1.0b2 (its own virtual environment, never a dependency of this
project) runs the same initial particles (``benchmarks/peer/pysph_free_decay.py``: WCSPH as
PySPH's dam-break example sets it up, alpha 0.1; and with delta-SPH at alpha 0.02, the least
viscous set-up that ran; on 2 OpenMP threads) and its surface is identified by the same fit. PySPH's wall time is its steps' time (without its set-up and code
generation); ours is the whole free decay (particles built, run, probes). Prints a row per
method and resolution with ``/proc/loadavg``; ``--json`` and ``--figure`` keep them.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from _load import loadavg

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
PEER = Path(__file__).resolve().parent / "peer" / "pysph_free_decay.py"
#: PySPH's set-ups: its dam-break example's (artificial viscosity 0.1), and the least viscous that ran
#: (alpha 0.02 without delta-SPH blew up: a segmentation fault at 10 per depth; with delta-SPH it runs)
VARIANTS = {"PySPH 1.0b2 WCSPH, alpha 0.1 (its dam break)": ["--alpha", "0.1"],
            "PySPH 1.0b2 WCSPH + delta-SPH, alpha 0.02": ["--alpha", "0.02", "--delta-sph"]}  # fmt: skip


def pysph_row(pysph_python: str, sec, ppd: int, periods: float, ref: float, family: str) -> dict:
    """PySPH's free decay of our ``ppd`` start (validation.cases.free_decay_start), identified as ours."""
    from reservoir_slosh.sph.identify import fit_damped
    from reservoir_slosh.sph.settings import auto_c0
    from reservoir_slosh.validation.cases import free_decay_start, modal_amplitude
    from reservoir_slosh.validation.maps import row

    label = f"{family}, free decay, {ppd}/depth"
    m1, P, xs = free_decay_start(sec, ppd)
    w = P.is_wall
    T = 2 * math.pi / m1.omega_rad_s
    with tempfile.TemporaryDirectory() as d:
        case, res = Path(d) / "case.npz", Path(d) / "result.npz"
        np.savez(case, fluid_x=P.x[~w], fluid_z=P.z[~w], fluid_vol=P.vol[~w], fluid_p0=P.p0[~w], wall_x=P.x[w], wall_z=P.z[w],
                 wall_vol=P.vol[w], wall_p0=P.p0[w], dx=P.dx, c0=auto_c0(sec.depth, 0.0, 9.81), tf=periods * T, xs=xs, every_s=T / 100)  # fmt: skip
        run = subprocess.run([pysph_python, str(PEER), "--case", str(case), "--result", str(res), "-d", str(Path(d) / "pysph"), "--openmp",
                              *VARIANTS[family]], capture_output=True, text=True, cwd=d)  # fmt: skip
        if run.returncode != 0:
            why = (run.stderr.strip().splitlines() or [f"exit code {run.returncode}" + (" (a segmentation fault)" if run.returncode in (-11, 139) else "")])[-1]
            return row(label, family, f"{ppd}/depth", "free decay", None, omega_error_pct=None, failed=why[:300])
        r = np.load(res)
        wn, zeta, _ = fit_damped(r["t_s"], modal_amplitude(m1, xs, r["eta_m"]), m1.omega_rad_s)
        return row(label, family, f"{ppd}/depth", "free decay", float(r["run_s"]), omega_error_pct=100 * (wn / ref - 1), damping_ratio=zeta,
                   particles=int(r["particles"]), steps=int(r["steps"]), loadavg=loadavg())  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--pysph-python", required=True, help="the python of PySPH's own venv")
    ap.add_argument("--ppds", default="6,10,16,24", help="particles per depth of both SPH codes")
    ap.add_argument("--json", help="write the rows here")
    ap.add_argument("--figure", help="draw the omega_1 chart here (render.speed_accuracy)")
    ap.add_argument("--damping-figure", help="draw the identified damping (an inviscid free decay has none) against the wall time here")
    a = ap.parse_args()
    from reservoir_slosh.geometry import Section
    from reservoir_slosh.validation import maps

    ppds = tuple(int(p) for p in a.ppds.split(","))
    sec = Section.trapezoid(1.0, 0.5, 40.0)
    start = loadavg()
    ours = maps.speed_accuracy(ppds, sec, sweep=False)
    ref = ours["omega_reference_rad_s"]
    peer = [pysph_row(a.pysph_python, sec, ppd, 4, ref, fam) for fam in VARIANTS for ppd in ppds]
    rows = ours["rows"] + peer
    out = {"case": "free decay of the 40-degree tank's first mode (1 x 0.5 m, 4 periods, 2 % of the depth)", "omega_reference_rad_s": ref,
           "pysph_variants": VARIANTS, "rows": rows, "loadavg": {"start": start, "end": loadavg()}}  # fmt: skip
    for r in rows:
        t = "failed" if r.get("failed") else f"{r['wall_time_s']:.3g} s"
        e = r.get("failed") or f"{r['omega_error_pct']:+.3f} %" + (f", damping {100 * r['damping_ratio']:.2f} %" if r.get("damping_ratio") is not None else "")
        print(f"{r['method']:<62} {t:>10}  {e}")
    print(f"load average {start} at the start, {out['loadavg']['end']} at the end")
    if a.json:
        Path(a.json).write_text(json.dumps(out, indent=2, default=float), encoding="utf-8")
    if a.figure:
        from reservoir_slosh.render.speed_accuracy import chart

        chart(rows, "omega_error_pct", "|omega_1 error| [%]", "omega_1 of the 40-degree tank, free decay: this engine and PySPH from the same particles",
              Path(a.figure), ("modes", "free decay"))  # fmt: skip
    if a.damping_figure:
        from reservoir_slosh.render.speed_accuracy import chart

        timed = [{**r, "damping_pct": 100 * r["damping_ratio"]} for r in rows if r.get("damping_ratio") is not None]
        chart(timed, "damping_pct", "identified damping [% of critical]", "Numerical damping of the same free decays (the water is inviscid: none is right)",
              Path(a.damping_figure), ("free decay",), log_y=False)  # fmt: skip


if __name__ == "__main__":
    main()
