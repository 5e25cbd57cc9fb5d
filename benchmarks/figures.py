"""Benchmark: the figures of a run folder, each timed (a screen or a suite writes them for every pond
and record; under the shallow-water model they are most of a run's time).

    python benchmarks/figures.py [--config configs/tameike_sct1985.yaml] [--repeat 3] [--json]

Assesses the config at Tier 1 once, then draws each of its Tier 1 figures (those of
``render.report.write_tier1``, written into every run folder) ``--repeat`` times into
a temporary folder and prints the median seconds per figure and their sum, with ``/proc/loadavg``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

from _load import loadavg

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default=str(ROOT / "configs" / "tameike_sct1985.yaml"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    from reservoir_slosh import api, config
    from reservoir_slosh.render import plots

    cfg, base = config.load(a.config)
    r = api.assess(cfg, base)
    az = float(cfg["reservoir"].get("azimuth_deg") or 0.0)
    figures = {"dimensions.png": lambda r, p: plots.plot_section_dimensions(r.section, az, p), "spectrum.png": plots.plot_assessment_spectrum,
               "section.png": plots.plot_section_wave}  # the Tier 1 figures of render.report.write_tier1  # fmt: skip
    if r.time_history is not None:
        figures["time_history.png"] = plots.plot_time_history
    load0 = loadavg()
    out = {}
    with tempfile.TemporaryDirectory() as d:
        for name, f in figures.items():
            f(r, Path(d) / name)  # the first draw loads fonts and caches
            ts = []
            for _ in range(a.repeat):
                t0 = time.perf_counter()
                f(r, Path(d) / name)
                ts.append(time.perf_counter() - t0)
            out[name] = statistics.median(ts)
    res = {"config": Path(a.config).name, "seconds": out, "total_s": sum(out.values()), "loadavg": [load0, loadavg()]}
    if a.json:
        print(json.dumps(res, indent=2))
    else:
        for k, v in out.items():
            print(f"{k:20s} {v:.3f} s")
        print(f"{'total':20s} {res['total_s']:.3f} s   load {load0} -> {res['loadavg'][1]}")


if __name__ == "__main__":
    main()
