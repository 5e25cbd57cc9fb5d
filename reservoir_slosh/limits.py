"""Cost guards: work whose estimated memory, time or disk is beyond a limit is refused up front.

Each engine estimates its own cost before it allocates anything (the exact FE solver in
:func:`reservoir_slosh.rom.fem.estimate_cost`, an SPH run in :func:`reservoir_slosh.tier2.plan.sph_cost`);
:func:`enforce` compares the estimate with the :class:`Limits` of the run (the config's ``limits``
block, ``docs/config.md``) and raises :class:`CostError` -- an :class:`~reservoir_slosh.errors.InputError`,
so the CLI prints one line and exits with code 2 -- naming the work, the estimate, the limit and
the option that raises it. ``reservoir-slosh check`` applies the same guards.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from .errors import InputError


@dataclass(frozen=True)
class Limits:
    """The most a run may use (``docs/config.md``, block ``limits``)."""

    max_memory_gb: float = 4.0  # peak memory of one solve (Tier 1 FE or an SPH run) [GB]
    max_tier1_time_s: float = 600.0  # estimated wall time of one exact FE solve [s]
    max_tier2_time_h: float = 24.0  # estimated wall time of one SPH run [h]
    max_disk_gb: float = 20.0  # estimated size of one SPH run's snapshots [GB]
    via: str = "config"  # how the user raises them: "config" (the limits block) or "cli" (options)

    def option(self, name: str) -> str:
        """The config field or command-line option that sets limit ``name``."""
        return "--" + name.replace("_", "-") if self.via == "cli" else f"limits.{name}"

    @staticmethod
    def from_block(block: dict | None) -> "Limits":
        """From a validated ``limits`` block (``None``: the defaults)."""
        if not block:
            return Limits()
        return Limits(**{k: float(v) for k, v in block.items() if v is not None})


def machine_memory_gb() -> float | None:
    """The machine's physical memory [GB] (``None`` where the system does not say: Windows)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 1e9
    except (AttributeError, ValueError, OSError):
        return None


def most_processes(per_process_gb: float) -> int | None:
    """How many processes of ``per_process_gb`` [GB] each the machine's memory holds (at least 1;
    ``None`` where the machine does not say its memory): the bound of a ``--workers`` option, since
    more processes than that exhaust the memory before their work starts."""
    mem = machine_memory_gb()
    return None if mem is None else max(1, int(mem // per_process_gb))


@dataclass(frozen=True)
class CostEstimate:
    """The estimated cost of one piece of work (``time_s`` on one core of the reference 2-core
    machine; a busy machine takes longer)."""

    work: str  # what it is, e.g. "the exact FE solve" or "the SPH run"
    size: str  # its size in words, e.g. "41,949 nodes (2,501 on the free surface)"
    memory_gb: float
    time_s: float
    disk_gb: float = 0.0

    def describe(self) -> str:
        disk = f", {self.disk_gb:.3g} GB of snapshots" if self.disk_gb else ""
        return f"{self.work}: {self.size}, about {self.memory_gb:.3g} GB of memory and {duration_text(self.time_s)}{disk}"


class CostError(InputError):
    """Work refused by a cost guard: the estimate, the limit and the option that raises it."""

    def __init__(self, estimate: CostEstimate, quantity: str, value: str, limit: str, option: str, source: str | None = None,
                 machine: bool = False):  # fmt: skip
        self.estimate = estimate
        super().__init__(option, value, f"<= {limit}", source=source)
        where = f"{source}: " if source else ""
        remedy = ("no limit lets it run on this machine (a coarser run, or a machine with more memory)" if machine
                  else f"raise {option} to run it anyway")  # fmt: skip
        msg = f"{where}{estimate.work} would need {value} of {quantity} ({estimate.size}), over the limit of {limit}; refused ({remedy})"
        self.args = (msg,)

    def __str__(self) -> str:
        return self.args[0]


def enforce(estimate: CostEstimate, limits: Limits, time_limit: str) -> None:
    """Raise :class:`CostError` if ``estimate`` is beyond ``limits`` or its memory beyond the
    machine's, whatever the limit says; ``time_limit`` is ``"tier1"`` or ``"tier2"`` (which time
    limit applies)."""
    L = limits
    if estimate.memory_gb > L.max_memory_gb:
        raise CostError(estimate, "memory", f"{estimate.memory_gb:.3g} GB", f"{L.max_memory_gb:g} GB", L.option("max_memory_gb"))
    mem = machine_memory_gb()
    if mem is not None and estimate.memory_gb > mem:  # a limit raised past the machine: the run would be killed, or the machine with it
        raise CostError(estimate, "memory", f"{estimate.memory_gb:.3g} GB", f"the machine's {mem:.1f} GB", L.option("max_memory_gb"), machine=True)
    if time_limit == "tier1":
        if estimate.time_s > L.max_tier1_time_s:
            raise CostError(estimate, "time", duration_text(estimate.time_s), f"{L.max_tier1_time_s:g} s", L.option("max_tier1_time_s"))
    elif estimate.time_s > 3600.0 * L.max_tier2_time_h:
        raise CostError(estimate, "time", duration_text(estimate.time_s), f"{L.max_tier2_time_h:g} h", L.option("max_tier2_time_h"))
    if estimate.disk_gb > L.max_disk_gb:
        raise CostError(estimate, "disk", f"{estimate.disk_gb:.3g} GB", f"{L.max_disk_gb:g} GB", L.option("max_disk_gb"))


def duration_text(s: float) -> str:
    """A duration [s] for a message: seconds, minutes, hours, days or years, to about 3 digits."""
    if s < 10:
        return f"{s:.2g} s"
    if s < 120:
        return f"{s:.0f} s"  # (.2g wrote 1.2e+02 from 99.5 s up)
    if s < 7200:
        return f"{s / 60:.3g} min"
    if s < 3 * 86400:
        return f"{s / 3600:.3g} h"
    if s < 3e7:
        return f"{s / 86400:.3g} days"
    return f"{s / 3.15e7:.3g} years"
