"""What a screen writes and returns: ``results.csv``, ``tier2_queue.csv``, the
:class:`ScreenResult` (``summary.json``; the CLI draws the plots from it)."""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..runfolder import atomic_writer
from . import references
from . import tier2 as T2
from .screen import RESULT_COLUMNS, Settings
from .store import INT_COLUMNS, TEXT_COLUMNS
from .tier2_stage import CSV_TIER2, Tier2Stage


OUTPUTS = ("errors.csv", "results.sqlite", "results.csv", "tier2_queue.csv", "summary.json", "utilisation_hist.png", "period_vs_utilisation.png",
           "map.png", "tier1_vs_tier2.png", T2.FOLDER, "configs", "report.html", "report.pdf")  # fmt: skip


CSV_COLUMNS = RESULT_COLUMNS + CSV_TIER2 + ("final_verdict",)


VERDICTS = ("PASS", "MARGINAL", "EXCEEDS")


@dataclass
class ScreenResult:
    """What a screen did: counts, verdicts, the Tier 2 queue, the worst ponds, and the result
    columns (``columns``, ``RESULT_COLUMNS``) for the renderers (not in ``to_dict``)."""

    rows: int
    screened: int
    skipped_resume: int
    failed_rows: int
    verdicts: dict
    tier2_candidates: int
    tier2_queued: int
    tier2_queue_estimate_hours: float  # the queued ponds' estimated Tier 2 hours (from Tier 1; est_cost_h of tier2_queue.csv), summed
    tier2_budget_hours: float  # the budget the queue was cut by (--tier2-budget-hours, else escalation.DEFAULT_BUDGET_H)
    tier2_budget_given: bool  # whether --tier2-budget-hours set it
    tier2_over_budget: int  # the candidates the budget left out
    tier2_over_budget_hours: float  # their estimated Tier 2 hours, summed
    wall_time_s: float
    out: str
    worst: list = field(default_factory=list)
    inventory_warnings: list = field(default_factory=list)
    tier2_runs: int = 0  # Tier 2 runs in this screen (resumed ones not counted)
    tier2_complete: int = 0
    tier2_failed: int = 0
    tier2_skipped_resume: int = 0
    tier2_wall_time_s: float = 0.0  # measured, summed over this screen's Tier 2 runs
    tier2_estimate_s: float = 0.0  # their estimates, summed
    verdicts_by_tier: dict = field(default_factory=dict)
    tier2_utilisation: dict = field(default_factory=dict)  # {pond id: Tier 2 run-up utilisation} of the ponds Tier 2 ran
    common_spectrum: str | None = None  # the reference most ponds use
    common_peak_band_s: tuple | None = None  # its peak band [s] (shaded in the plots)
    spectra: dict = field(default_factory=dict)  # {spectrum reference: ponds screened with it}
    columns: dict = field(default_factory=dict, repr=False)
    settings: Settings = field(default_factory=Settings, repr=False)
    queue: list = field(default_factory=list, repr=False)  # the Tier 2 queue's rows (tier2_queue.csv), for the report

    def to_dict(self) -> dict:
        d = {k: v for k, v in self.__dict__.items() if k not in ("columns", "settings", "queue")}
        d["tier2_measured_over_estimate"] = self.tier2_wall_time_s / self.tier2_estimate_s if self.tier2_estimate_s > 0 else None
        return d


def summary(res, queue, inv, errors, skipped, worst_n, out, wall, settings, inv_warnings, t2: Tier2Stage, u2: dict) -> ScreenResult:
    ut = np.array([np.inf if v is None else v for v in res["utilisation"]], float)
    order = np.argsort(-ut)[:worst_n]
    worst = [{c: res[c][k] for c in ("id", "name", "period_s", "wave_height_m", "freeboard_m", "utilisation", "verdict")} for k in order]
    bad_rows = {e.row for e in errors}
    common = max(set(res["spectrum"]), key=res["spectrum"].count) if res["spectrum"] else None
    band = tuple(references.demand(common, settings.base, settings.damping).peak_band_s) if common else None
    return ScreenResult(
        rows=len(bad_rows | {int(r) for r in inv.row}), screened=len(res["id"]), skipped_resume=skipped, failed_rows=len(bad_rows),
        verdicts={v: res["verdict"].count(v) for v in VERDICTS}, tier2_candidates=queue["candidates"],
        tier2_queued=len(queue["rows"]), tier2_queue_estimate_hours=float(sum(r["est_cost_h"] for r in queue["rows"])),
        tier2_budget_hours=queue["budget_hours"], tier2_budget_given=queue["budget_given"], tier2_over_budget=queue["over_budget"],
        tier2_over_budget_hours=queue["over_budget_hours"], wall_time_s=wall,
        out=str(out), worst=worst, inventory_warnings=list(inv_warnings), common_spectrum=common, common_peak_band_s=band, columns=res,
        settings=settings, tier2_runs=t2.runs, tier2_complete=t2.complete, tier2_failed=t2.failed, tier2_skipped_resume=t2.skipped_resume,
        tier2_wall_time_s=t2.wall_time_s, tier2_estimate_s=t2.estimate_s, tier2_utilisation=u2, queue=list(queue["rows"]),
        spectra={ref: res["spectrum"].count(ref) for ref in sorted(set(res["spectrum"]))},
        verdicts_by_tier={"tier1": {v: res["verdict"].count(v) for v in VERDICTS},
                          "tier2": {v: res["tier2_verdict"].count(v) for v in VERDICTS},
                          "final": {v: res["final_verdict"].count(v) for v in VERDICTS}},
    )  # fmt: skip


def write_results(res: dict, path: Path, excel: bool = False) -> None:
    """results.csv, floats to 7 significant digits (formatting is most of the write time); with
    ``excel`` a UTF-8 byte-order mark first, so Excel (Japanese Windows included) reads the names
    as UTF-8 instead of the system's code page."""
    fmt = "{:.7g}".format
    cols = []
    for c in CSV_COLUMNS:
        v = res[c]
        if c in TEXT_COLUMNS or c in INT_COLUMNS or c == "final_verdict":
            cols.append(["" if x is None else x for x in v])
        else:
            cols.append([fmt(x) if x is not None else "" for x in v])
    with atomic_writer(path) as f:
        if excel:
            f.write("\ufeff")
        w = csv.writer(f)
        w.writerow(CSV_COLUMNS)
        w.writerows(zip(*cols))


def write_queue(queue: dict, path: Path) -> None:
    with atomic_writer(path) as f:
        w = csv.writer(f)
        w.writerow(["rank", "id", "utilisation", "verdict", "est_cost_h", "status", "reason"])
        for r in queue["rows"]:
            w.writerow([r["rank"], r["id"], f"{r['utilisation']:.4g}", r["verdict"], f"{r['est_cost_h']:.3g}", r["status"], r.get("reason", "")])
