"""Regenerate the two validation reports of the docs with the current code.

    python docs/scripts/validation_reports.py            # quick and full: 6 + 15 min on 2 cores at load 2 (this session)
    python docs/scripts/validation_reports.py --quick    # docs/validation.md only

The same suite and renderer as ``reservoir-slosh validate [--quick]`` (which writes a run folder of
its own and refuses docs/, a folder it did not write); here the report's files are written in
place: docs/validation.md, docs/validation.json and docs/figures/validation_*.png (quick), and
docs/full/ (full resolution).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))


def main() -> None:
    from reservoir_slosh.render.validation import write_validation
    from reservoir_slosh.validation.suite import run

    modes = [True] if "--quick" in sys.argv else [True, False]
    for quick in modes:
        out = ROOT / "docs" if quick else ROOT / "docs" / "full"
        print("load average at the start", os.getloadavg(), flush=True)
        res = run(quick=quick, progress=lambda k, n, name: print(f"[{k}/{n}] {name}", flush=True))
        write_validation(res, out)
        print(f"wrote {out}/validation.md in {res['wall_time_s']:.0f} s; load average at the end {res['load_average']}", flush=True)


if __name__ == "__main__":
    main()
