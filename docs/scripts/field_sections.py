"""Field-sized sections in free decay (issue 16, the stress matrix's field rows): still-water drift
at the bank probes against the wave, and the identified omega_1 against the exact linear one.

Each section runs through ``reservoir-slosh simulate``'s own path (``api.simulate`` of a scene,
packed as Tier 2 packs), first-mode initial surface of ``--amplitude`` x depth, 6 periods. Prints
a markdown table and writes ``docs/field_sections.json``; the table in docs/sph.md is this
script's output (with the load average it prints; rows of sections not run keep their previous values).

    python docs/scripts/field_sections.py [--ppd 16] [--amplitude 0.02] [--only N]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from reservoir_slosh import api, config  # noqa: E402

# bed [m], depth [m], bank (deg from the vertical, or 1:n): beds 8-60 m, depths 2-20 m, banks 1:1.5 to 1:3 and 30 deg
SECTIONS = [
    (8.0, 3.0, "1:1.5"),
    (12.0, 4.0, "1:2"),
    (20.0, 10.0, 30),
    (30.0, 20.0, "1:2"),
    (40.0, 6.0, "1:2.5"),
    (60.0, 2.0, "1:3"),
]


def run(bed: float, depth: float, bank, ppd: int, amp_frac: float, folder: Path) -> dict:
    slope = f"'{bank}'" if isinstance(bank, str) else bank
    p = folder / f"s_{bed:g}_{depth:g}.yaml"
    amp = amp_frac * depth
    p.write_text(f"section: {{bottom_width: {bed}, depth: {depth}, slope: {slope}, freeboard: {0.3 * depth}}}\n"
                 f"resolution: {{particles_per_depth: {ppd}, pack: true}}\n"
                 f"excitation: {{type: free_decay, amplitude_m: {amp}, mode: 1}}\n")  # fmt: skip
    scene, base = config.load_scene(p)
    t0 = time.perf_counter()
    r = api.simulate(scene, base)
    wall = time.perf_counter() - t0
    w = r.first_mode.omega_rad_s
    drift = float(np.abs(r.eta_m.mean(axis=0)).max())  # the probes' mean over the run: still-water drift [m]
    return {"bed_m": bed, "depth_m": depth, "bank": str(bank), "surface_width_m": r.section.surface_width, "particles": r.particles,
            "amplitude_m": amp, "wave_over_dx": amp / (depth / ppd), "drift_m": drift, "drift_over_wave": drift / amp,
            "omega_exact_rad_s": r.omega_exact_rad_s, "omega_rad_s": w,
            "error_pct": None if w is None else 100 * (w / r.omega_exact_rad_s - 1), "damping_ratio": r.first_mode.damping_ratio,
            "flags": list(r.flags), "wall_time_s": wall, "wall": r.wall}  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ppd", type=int, default=16)
    ap.add_argument("--amplitude", type=float, default=0.02, help="initial wave / depth")
    ap.add_argument("--only", type=int, nargs="*", help="indices into SECTIONS")
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for k, (bed, depth, bank) in enumerate(SECTIONS):
            if a.only and k not in a.only:
                continue
            r = run(bed, depth, bank, a.ppd, a.amplitude, Path(d))
            rows.append(r)
            err = "not identified" if r["error_pct"] is None else f"{r['error_pct']:+.2f} %"
            damp = "-" if r["damping_ratio"] is None else f"{100 * r['damping_ratio']:.2f} %"
            print(f"| {bed:g} m | {depth:g} m | {bank} | {r['particles']} | {r['wave_over_dx']:.2f} | {r['drift_over_wave']:.2f} | {err} | {damp} | "
                  f"{r['wall_time_s']:.0f} s | {'; '.join(r['flags']) or '-'} |", flush=True)  # fmt: skip
    load = os.getloadavg()
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    out = ROOT / "docs" / "field_sections.json"
    # rows of sections not run now (--only) are kept from the previous output of the same resolution
    old = json.loads(out.read_text()) if out.is_file() else {}
    if old.get("ppd") == a.ppd and old.get("amplitude_over_depth") == a.amplitude:
        done = {(r["bed_m"], r["depth_m"], r["bank"]) for r in rows}
        rows = [r for r in old["rows"] if (r["bed_m"], r["depth_m"], r["bank"]) not in done] + rows
    rows.sort(key=lambda r: [(b, d, str(k)) for b, d, k in SECTIONS].index((r["bed_m"], r["depth_m"], r["bank"])))
    out.write_text(json.dumps({"ppd": a.ppd, "amplitude_over_depth": a.amplitude, "load_average": list(load), "rows": rows}, indent=1, default=float))


if __name__ == "__main__":
    main()
