"""The long-wave Tier 1 solver against the 2D finite elements on very wide, shallow sections
(rom.longwave, docs/theory.md): wall time of each on the same section in one run, and their
difference in omega_1. Prints the machine's load beside the times.

    python benchmarks/long_wave.py
"""

from __future__ import annotations

import time

from reservoir_slosh.geometry import Section
from reservoir_slosh.rom import longwave
from reservoir_slosh.rom.modes import natural_modes


def timed(section, force_2d: bool):
    old = longwave.ASPECT
    longwave.ASPECT = 1e12 if force_2d else old
    try:
        t0 = time.perf_counter()
        r = natural_modes(section, "exact", 3)
        return time.perf_counter() - t0, r
    finally:
        longwave.ASPECT = old


def main() -> None:
    print("load", open("/proc/loadavg").read().split()[:3])
    natural_modes(Section.trapezoid(3000.0, 1.0, 0.0), "exact", 3)  # imports and the first call
    for L, h, th in ((2000.0, 1.0, 63.43), (10000.0, 1.0, 63.43), (40.0, 0.001, 0.0)):
        s = Section.trapezoid(L, h, th)
        t_lw, lw = timed(s, False)
        t_fe, fe = timed(s, True)
        d = lw.modes[0].omega_rad_s / fe.modes[0].omega_rad_s - 1
        print(f"{L:g} m x {h:g} m, banks {th:g} deg: long-wave {t_lw:.3f} s, 2D FE {t_fe:.2f} s ({t_fe / t_lw:.0f} x); omega_1 differs by {d:+.1e}")
    print("load", open("/proc/loadavg").read().split()[:3])


if __name__ == "__main__":
    main()
