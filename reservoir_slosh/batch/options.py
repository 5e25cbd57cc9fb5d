"""What a screen does: the ``screen`` command's options (``docs/screening.md``)."""

from __future__ import annotations

from dataclasses import dataclass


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

    @property
    def tier2_fields(self) -> dict:
        """The fields every pond's tier2 block takes: ``tier2_config`` with the model (``tier2_model``,
        else the config's, else ``auto``)."""
        t2 = dict(self.tier2_config or {})
        t2["model"] = self.tier2_model or t2.get("model") or "auto"
        return t2
