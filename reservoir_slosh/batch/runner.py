"""Running a screen (``docs/screening.md``): :func:`run` in named steps, each in a module of its own job.

Read and check the inventory (every bad row, and every row whose spectrum reference cannot be
resolved, goes to ``errors.csv``; the others go on); screen the rows chunk by chunk, locally or
as Dask tasks, each chunk committed to the SQLite store as it finishes (:mod:`.execution`);
escalate (:mod:`.escalation`); run the Tier 2 stage (:mod:`.tier2_stage`, :mod:`.tier2`); write
``results.csv``, ``tier2_queue.csv`` and ``summary.json`` (:mod:`.outputs`). It returns a
:class:`~.outputs.ScreenResult` (the CLI draws the plots).
"""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path

from .. import config
from ..errors import InputError, InputErrors
from ..jsonio import dumps
from ..runfolder import RunFolder, write_text_atomic
from ..textio import detected_encoding
from . import references
from .escalation import escalate, tier2_cost_hours
from .execution import collect, dask_client, execute, from_store, todo_positions
from .inventory import Inventory, RowError, read_inventory, write_errors
from .keys import tier1_keys
from .options import ScreenOptions
from .pond_configs import FOLDER as CONFIGS
from .pond_configs import write_configs
from .outputs import OUTPUTS, ScreenResult, summary, write_queue, write_results
from .screen import Settings
from .store import Store
from .tier2 import record_block
from .tier2_stage import merge_tier2, record_blocks, retire_stale_tier2, tier2_stage

__all__ = ["ScreenOptions", "ScreenResult", "dask_client", "run", "tier2_cost_hours"]


def run(inventory: str | Path, out: str | Path, options: ScreenOptions | None = None, *, scheduler=None, resume: bool = False,
        force: bool = False, progress=None, tier2_task=None, tier2_progress=None, worker_init=None, tier2_start=None, **overrides) -> ScreenResult:  # fmt: skip
    """Screen an inventory into ``out`` (see module docstring). ``options`` (or keyword overrides
    of its fields) say what to do; ``scheduler`` may be an address, a scheduler file, a
    ``distributed.Client``, or ``"local"`` (a ``LocalCluster`` of ``options.workers``).
    ``tier2_task(job) -> Outcome`` runs one pond's Tier 2 (default :func:`~.tier2.pond_task`, the
    workflow of ``assess --tier 2``); without a record, escalated ponds are queued only.
    ``worker_init`` runs first in each local worker process (the CLI's sets one thread);
    ``tier2_start(Tier2Start)`` is told the Tier 2 runs and their estimate before they start."""
    o = replace(options or ScreenOptions(), **overrides)
    o.check()
    t0 = time.perf_counter()
    out = Path(out)
    folder = RunFolder(out, "screen", resume=resume, force=force)
    if o.records is not None and (o.record is not None or o.record_config is not None):
        raise InputError("--records", o.records, "given alone: a suite for every pond, or one record (--record / --record-config), not both")
    site_record = config.suite_block(o.records) if o.records is not None else record_block(o.record, o.record_config)
    settings = Settings(damping=o.damping, marginal=o.marginal, base=str(Path(inventory).resolve().parent))
    _check_default_reference(o.spectrum, settings)
    if site_record is not None and o.tier2 != "never":
        _check_site_motion(site_record)
    inv, errors, inv_warnings = read_inventory(inventory, o.spectrum, o.encoding)
    ids = dict(zip(inv.row.tolist(), inv.id))  # the good rows' pond ids (a bad row's error has its own)
    inv, ref_errors = _check_references(inv, settings)
    errors = sorted(errors + ref_errors, key=lambda e: e.row)
    # connect before anything is written: an unreachable scheduler leaves the folder as it was
    client, owned = dask_client(scheduler, o.workers)
    store = None
    try:
        folder.claim()  # without --resume the previous screen's own files (its store included) are removed
        folder.record(*OUTPUTS)
        store = Store(out / "results.sqlite")
        hashes = tier1_keys(inv, settings)
        todo = todo_positions(inv, hashes, store, resume)
        mem, failed = execute(inv, settings, todo, o.chunk_size, hashes, store, client, progress, o.chunk_delay_s)
        errors = sorted(errors + failed, key=lambda e: e.row)
        skipped = len(inv) - len(todo)
        res = collect(mem) if skipped == 0 else from_store(store, inv)
        records, durations, record_errors = record_blocks(inv, site_record, settings)
        queue = escalate(res, o.tier2, o.tier2_threshold, o.tier2_max, o.tier2_budget_hours, inv, durations, o.tier2_fields, o.marginal)
        if o.write_configs:
            write_configs(inv, queue["rows"], settings, records, out / CONFIGS, o.tier2_fields)
        retire_stale_tier2(inv, records, settings, o, store)
        t2 = tier2_stage(inv, queue, records, record_errors, settings, o, out, store, client, resume, tier2_task, tier2_progress, worker_init,
                         tier2_start)  # fmt: skip
        errors = sorted(errors + t2.errors, key=lambda e: e.row)
        write_errors([e if e.id else replace(e, id=ids.get(e.row, "")) for e in errors], out / "errors.csv")
        u2 = merge_tier2(res, store)
        excel = o.excel if o.excel is not None else detected_encoding(inventory, o.encoding) in ("cp932", "shift_jis", "sjis")
        write_results(res, out / "results.csv", excel)
        write_queue(queue, out / "tier2_queue.csv")
        result = summary(res, queue, inv, errors, skipped, o.worst_n, out, time.perf_counter() - t0, settings, inv_warnings, t2, u2)
        write_text_atomic(out / "summary.json", dumps(result.to_dict()))
        folder.record(status="complete")
        return result
    finally:
        if store is not None:
            store.close()
        folder.release()
        if owned:
            client.close()


def _check_default_reference(ref: str | None, settings: Settings) -> None:
    """The default spectrum reference (``--spectrum``) resolved before anything is read or
    written: it is one input of the command, not of a row, so a bad one is refused with its
    reason (exit 2) instead of being recorded against every row that lacks its own."""
    if ref is None:
        return
    try:
        references.demand(ref, settings.base, settings.damping)
    except InputError as e:
        raise InputError("--spectrum", ref, e.expected, source=e.source) from None


def _check_site_motion(block: dict) -> None:
    """The inventory-wide record (``--record`` / ``--record-config``) or suite (``--records``) read
    as a pond's Tier 2 will read it (``api.load_record``: its window inside the record, at most
    ``MAX_PGA_G``, its columns), once, before anything is written: it is an input of the command,
    so one that cannot be read is refused (exit 2) instead of failing every pond that has no
    record of its own (before, the screen ran and wrote its results with each such pond failed)."""
    from .. import api

    errors: list = []
    for rec in block["records"] if config.is_suite(block) else [block]:
        try:
            api.load_record(rec, None, 0.0)
        except (InputError, InputErrors) as e:
            errors += list(e.errors) if isinstance(e, InputErrors) else [e]
    if len(errors) == 1:
        raise errors[0]
    if errors:
        raise InputErrors(errors)


def _check_references(inv: Inventory, settings: Settings) -> tuple[Inventory, list[RowError]]:
    """Resolve each distinct spectrum reference once; the rows of one that fails become row errors."""
    bad_refs = {}
    for ref in sorted(set(inv.spectrum)):
        try:
            references.demand(ref, settings.base, settings.damping)
        except InputError as e:
            bad_refs[ref] = e.expected
        except InputErrors as e:  # a reference with two bad parts (level and ground): its rows' error, not the screen's
            bad_refs[ref] = "; ".join(str(x) for x in e.errors)
    if not bad_refs:
        return inv, []
    errors = [RowError(int(inv.row[k]), "spectrum", ref, bad_refs[ref]) for k, ref in enumerate(inv.spectrum) if ref in bad_refs]
    return inv.take([k for k, ref in enumerate(inv.spectrum) if ref not in bad_refs]), errors
