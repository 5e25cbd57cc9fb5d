"""``screen --write-configs``: an assessment config per escalated pond (``DIR/configs/<id>.yaml``),
so that a pond the screen sends to Tier 2 can be assessed alone (``reservoir-slosh assess``) and
gives the same Tier 1 row as the screen (``docs/screening.md``).

Each file holds the pond's geometry as the screen read it (angles in degrees from the vertical,
to the full precision of the inventory), its spectrum reference in the inventory's shorthand
(``jra:2-I:II:A``; a ``table:`` or ``record:`` file written as an absolute path) and the screen's
Tier 1 settings and its Tier 2 fields (``--tier2-config`` with ``--tier2-model``: the model and
the resolution policy the screen's Tier 2 used); the record the screen's Tier 2 used, if any, is
given as a comment to put in place of the spectrum for ``--tier 2``.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from ..runfolder import write_text_atomic
from ..config import is_suite
from .tier2 import safe_name

FOLDER = "configs"


def pond_assessment(inv, k: int, settings, tier2: dict | None = None) -> dict:
    """The raw assessment config of pond ``k`` of ``inv`` for its Tier 1 row, with ``tier2`` (the
    screen's Tier 2 fields, :attr:`~reservoir_slosh.batch.options.ScreenOptions.tier2_fields`) as its
    tier2 block."""
    ref = str(inv.spectrum[k])
    parts = ref.split(":")
    if parts[0].strip().lower() in ("table", "record") and len(parts) > 1:
        parts[1] = str((Path(settings.base) / parts[1].strip()).resolve())
        ref = ":".join(parts)
    res = {"bottom_width": float(inv.bottom_width[k]), "depth": float(inv.depth[k]), "slope": float(inv.theta_left[k]),
           "slope_right": float(inv.theta_right[k]), "freeboard": float(inv.freeboard[k]), "azimuth_deg": float(inv.azimuth_deg[k])}  # fmt: skip
    if inv.length[k] == inv.length[k]:  # not NaN
        res["length"] = float(inv.length[k])
    out = {
        "name": str(inv.name[k] or inv.id[k]),
        "project": {"pond_id": str(inv.id[k]), "notes": f"written by reservoir-slosh screen from {Path(inv.path).name}, row {int(inv.row[k])}"},
        "reservoir": res,
        "ground_motion": {"spectrum": ref},
        # the screen's modes: the shipped table where it applies, the exact FE (or long-wave) solve elsewhere
        "analysis": {"damping": settings.damping, "marginal_utilisation": settings.marginal, "g": settings.g, "mode_method": "table", "modes": 3},
    }
    if tier2:  # the screen's runs take one thread each (batch.tier2.pond_config); a pond assessed alone chooses its own
        out["tier2"] = {k_: v for k_, v in tier2.items() if k_ != "threads"}
    return out


def write_configs(inv, queue_rows, settings, records: dict, folder: Path, tier2: dict | None = None) -> list[Path]:
    """``folder/<id>.yaml`` for every queued pond (``records``: the Tier 2 record block of each
    pond that has one; ``tier2``: the screen's Tier 2 fields); returns the files written."""
    folder = Path(folder)
    folder.mkdir(exist_ok=True)
    pos = {pid: k for k, pid in enumerate(inv.id)}
    out = []
    for r in queue_rows:
        k = pos[r["id"]]
        text = "# reservoir-slosh assessment config of one pond of a screen (docs/screening.md, --write-configs)\n"
        text += yaml.safe_dump(pond_assessment(inv, k, settings, tier2), sort_keys=False, allow_unicode=True)
        rec = records.get(r["id"])
        if rec is not None:
            block = {k_: v for k_, v in rec.items() if v is not None}
            what = "record suite" if is_suite(rec) else "record"
            text += f"# Tier 2 in the screen ran under this {what}; for assess --tier 2, replace ground_motion above with:\n"
            gm = block if is_suite(rec) else {"record": block}
            text += "".join(f"# {line}\n" for line in yaml.safe_dump({"ground_motion": gm}, sort_keys=False).splitlines())
        p = folder / f"{safe_name(str(r['id']))}.yaml"
        write_text_atomic(p, text)
        out.append(p)
    return out
