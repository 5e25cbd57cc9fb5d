"""How much a window cut mid-motion adds to the spectrum (docs/tier1.md, "Record processing").

Kobe JMA 000 (tests/data) windowed as the shipped configs/records/kobe_tier2.yaml does (2-12 s,
ending at 17.8 % of its PGA), against the same window tapered (``Record.tapered``, the config's
``taper_s``) over 0.5, 1 and 2 s at each end, and against a window that ends where the record is quieter (2-22 s); and the same for a
band-pass corner on the cut window (the filter's start-up on the abrupt end). PSa at 0.5 %
damping at the periods of the shipped small ponds and the example tameike. Accuracy only: prints
ratios, no timing.

    python benchmarks/window_cut.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from reservoir_slosh.motion.readers import read_record
from reservoir_slosh.motion.spectra import response_spectrum

ROOT = Path(__file__).resolve().parents[1]
PERIODS = (2.0, 4.0, 6.0, 10.0, 25.0)


def psa(rec) -> np.ndarray:
    return response_spectrum(rec, PERIODS, 0.005).psa_m_s2


def main() -> None:
    full = read_record(ROOT / "tests" / "data" / "RSN1106_KOBE_KJM000.AT2")
    cut = full.windowed(2.0, 12.0)
    base = psa(cut)
    print(f"window 2-12 s: ends at {abs(cut.acc[-1]):.3g} m/s2, {100 * abs(cut.acc[-1]) / cut.pga:.1f} % of its PGA")
    print("periods [s]:", " ".join(f"{t:g}" for t in PERIODS))
    print("PSa of the cut window [m/s2]:", " ".join(f"{v:.3g}" for v in base))
    for s in (0.5, 1.0, 2.0):
        print(f"  taper_s {s:g} (both ends) / cut:", " ".join(f"{v:.3f}" for v in psa(cut.tapered(s)) / base))
    longer = full.windowed(2.0, 22.0)
    print(f"  window 2-22 s (ends at {100 * abs(longer.acc[-1]) / longer.pga:.1f} % of PGA) / cut:", " ".join(f"{v:.3f}" for v in psa(longer) / base))
    for f in (0.2, 0.05, 0.001):
        print(f"  cut window high-passed at {f:g} Hz / cut:", " ".join(f"{v:.3f}" for v in psa(cut.bandpassed(f, None)) / base))
    whole = full.windowed(0.0, 40.0)
    wb = psa(whole)
    print(f"window 0-40 s (ends at {100 * abs(whole.acc[-1]) / whole.pga:.1f} % of PGA), high-passed at 0.001 Hz / unfiltered:",
          " ".join(f"{v:.3f}" for v in psa(whole.bandpassed(0.001, None)) / wb))  # fmt: skip


if __name__ == "__main__":
    main()
