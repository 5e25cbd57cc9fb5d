"""What a screen does: the ``screen`` command's options (``docs/screening.md``)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError, InputErrors
from .. import limits
from ..tier2.plan import SPH_BASE_GB


@dataclass(frozen=True)
class ScreenOptions:
    """What a screen does (the ``screen`` command's options; ``docs/screening.md``)."""

    spectrum: str | None = None  # default spectrum reference for rows without one
    tier2: str = "auto"  # auto | all | never: which ponds are escalated
    tier2_threshold: float = 0.8
    tier2_max: int | None = None
    tier2_budget_hours: float | None = None
    record: str | None = None  # the inventory-wide accelerogram for Tier 2
    record_config: str | None = None  # a YAML file of record fields (format, units, window_s, ...)
    records: str | None = None  # a YAML record suite for every pond's Tier 2 (config.suite_block), instead of one record
    tier2_config: dict | None = None  # overrides of the ponds' tier2 block (e.g. particles_per_depth)
    tier2_model: str | None = None  # the ponds' tier2.model (None: tier2_config's, else auto: the cheapest valid model first, docs/swe.md)
    workers: int | None = None  # Tier 2 processes (local pool), or the LocalCluster's workers with scheduler "local"
    chunk_size: int = 20_000
    damping: float = 0.005
    marginal: float = 0.8
    worst_n: int = 10
    encoding: str | None = None
    excel: bool | None = None  # results.csv with a UTF-8 BOM for Excel (None: when the inventory is CP932 / Shift-JIS)
    write_configs: bool = False  # a config.yaml per escalated pond (DIR/configs/ID.yaml), to assess it alone
    chunk_delay_s: float = 0.0  # a pause after each local Tier 1 chunk [s]: a testing aid (the kill tests stop a screen between chunks)

    def check(self) -> None:
        """Every option in its range, before a screen reads or writes anything (one
        :class:`~reservoir_slosh.errors.InputError` per bad option, named by its flag; the damping
        and the marginal utilisation by the ranges a config's ``analysis`` block allows)."""
        from ..config.schema import SCHEMA
        from ..tier2.model_choice import MODELS

        analysis = SCHEMA["analysis"].sub
        errs = []

        def need(ok: bool, flag: str, value, expected: str) -> None:
            if not ok:
                errs.append(InputError(flag, value, expected))

        def finite(v) -> bool:
            return isinstance(v, (int, float)) and math.isfinite(v)

        need(self.tier2 in ("auto", "never", "all"), "--tier2", self.tier2, "auto, never or all")
        need(self.tier2_model is None or self.tier2_model in MODELS, "--tier2-model", self.tier2_model, " | ".join(MODELS))
        need(isinstance(self.chunk_size, int) and self.chunk_size >= 1, "--chunk-size", self.chunk_size, ">= 1")
        need(self.workers is None or (isinstance(self.workers, int) and self.workers >= 1), "--workers", self.workers, ">= 1")
        most = _most_workers()
        if isinstance(self.workers, int) and most is not None and self.workers > most:
            need(False, "--workers", self.workers, f"at most {most} on this machine: each worker process holds about {SPH_BASE_GB:g} GB before its "
                 f"run ({self.workers:,} would need {self.workers * SPH_BASE_GB:,.1f} GB; the machine has {limits.machine_memory_gb():.3g} GB)")  # fmt: skip
        for flag, field, v in (("--damping", "damping", self.damping), ("marginal", "marginal_utilisation", self.marginal)):
            why = analysis[field].check(v) if finite(v) else "a finite number"
            need(why is None, flag, v, why)
        need(finite(self.tier2_threshold) and self.tier2_threshold >= 0, "--tier2-threshold", self.tier2_threshold, "a utilisation >= 0")
        need(self.tier2_max is None or (isinstance(self.tier2_max, int) and self.tier2_max >= 0), "--tier2-max", self.tier2_max, "a count >= 0")
        need(self.tier2_budget_hours is None or (isinstance(self.tier2_budget_hours, (int, float)) and self.tier2_budget_hours >= 0),
             "--tier2-budget-hours", self.tier2_budget_hours, "hours >= 0")  # fmt: skip
        need(isinstance(self.worst_n, int) and self.worst_n >= 0, "--worst", self.worst_n, "a count >= 0")
        need(finite(self.chunk_delay_s) and self.chunk_delay_s >= 0, "chunk_delay_s", self.chunk_delay_s, "seconds >= 0")
        if len(errs) == 1:
            raise errs[0]
        if errs:
            raise InputErrors(errs)

    @property
    def tier2_fields(self) -> dict:
        """The fields every pond's tier2 block takes: ``tier2_config`` with the model (``tier2_model``,
        else the config's, else ``auto``)."""
        t2 = dict(self.tier2_config or {})
        t2["model"] = self.tier2_model or t2.get("model") or "auto"
        return t2


def _most_workers() -> int | None:
    """The most Tier 2 worker processes (a local pool's or a LocalCluster's) whose processes alone,
    ``SPH_BASE_GB`` each before their runs, fit in the machine's memory (``None``: unknown). More
    would exhaust it before any run starts (each run's own memory is its cost guard's)."""
    return limits.most_processes(SPH_BASE_GB)
