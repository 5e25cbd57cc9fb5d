"""The validation suite of ``reservoir-slosh validate`` (the report is drawn by
:mod:`reservoir_slosh.render.validation`). ``quick`` uses the coarser resolutions stated in the
report (a few minutes on 2 cores); the full run states its time."""

from __future__ import annotations

import os
import time

from . import cases as C
from . import experiments as E
from . import maps as M

QUICK = {"table2_ppd": 25, "mm_ppd": 20, "table4_ppd": 10, "table5_ppd": 10, "sa_ppds": (6, 10, 16), "wh_ppds": (6, 10), "wh_ref": 16, "nl_ppd": 10,
         "lobovsky_ppd": 20, "faltinsen_ppd": 24, "bouscasse_ppd": 6}  # fmt: skip
FULL = {"table2_ppd": 40, "mm_ppd": 40, "table4_ppd": 15, "table5_ppd": 12, "sa_ppds": (6, 10, 16, 24), "wh_ppds": (6, 10, 16), "wh_ref": 24, "nl_ppd": 16,
        "lobovsky_ppd": 40, "faltinsen_ppd": 40, "bouscasse_ppd": 10}  # fmt: skip

#: the surge-front series of the 2:1 column: Martin & Moyce (1952), two column sizes; Koshizuka & Oka (1996)
FRONT_SERIES = {"a1.125in": "MartinMoyce1952_surge_front_a1.125in", "a2.25in": "MartinMoyce1952_surge_front_a2.25in",
                "koshizuka_oka_1996": "KoshizukaOka1996_surge_front"}  # fmt: skip


def _mm_data() -> dict:
    return {n: E.experimental_data(f) for n, f in FRONT_SERIES.items()}


def run(quick: bool = True, progress=None) -> dict:
    """Run every case; returns the results (JSON-ready)."""
    cfg = QUICK if quick else FULL
    t_all = time.perf_counter()
    res: dict = {"mode": "quick" if quick else "full", "resolutions": {k: list(v) if isinstance(v, tuple) else v for k, v in cfg.items()}}
    steps = [
        ("hydrostatic", lambda: [C.hydrostatic(1), C.hydrostatic(2)]),
        ("table2", lambda: C.table2(cfg["table2_ppd"])),
        ("martin_moyce", lambda: C.martin_moyce(_mm_data(), cfg["mm_ppd"])),
        ("table4", lambda: C.table4(cfg["table4_ppd"], sweep=True) + C.table4(cfg["table4_ppd"], sweep=False, scheme="paper")),
        ("table5", lambda: C.table5(cfg["table5_ppd"])),
        ("speed_accuracy_frequency", lambda: M.speed_accuracy(cfg["sa_ppds"])),
        ("speed_accuracy_wave_height", lambda: M.wave_height_speed_accuracy(cfg["wh_ppds"], cfg["wh_ref"])),
        ("speed_accuracy_long_wave", M.long_wave_speed_accuracy),
        ("equivalent_error_map", M.equivalent_error_map),
        ("stability_map", M.stability_map),
        ("nonlinearity_map", lambda: M.nonlinearity_map(ppd=cfg["nl_ppd"])),
        ("lobovsky", lambda: E.lobovsky(cfg["lobovsky_ppd"])),
        ("faltinsen", lambda: E.faltinsen(cfg["faltinsen_ppd"])),
        ("bouscasse", lambda: E.bouscasse(cfg["bouscasse_ppd"])),
    ]
    for k, (name, fn) in enumerate(steps):
        if progress:
            progress(k, len(steps), name)
        res[name] = fn()
    res["wall_time_s"] = time.perf_counter() - t_all
    res["load_average"] = list(os.getloadavg()) if hasattr(os, "getloadavg") else None  # 1, 5, 15 min, at the end
    if progress:
        progress(len(steps), len(steps), "done")
    return res


