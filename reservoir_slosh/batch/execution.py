"""Executing a screen's Tier 1: chunks, locally or as Dask tasks, each committed to the store as
it finishes (a kill loses only the chunks in flight); the Dask client."""

from __future__ import annotations

import os
import time

import numpy as np

from ..errors import InputError
from .inventory import Inventory, RowError
from .screen import RESULT_COLUMNS, Chunk, Settings, screen
from .store import Store, pylist


def screen_chunk(inv: Inventory, settings: Settings) -> Chunk:
    """One task: Tier 1 screening of a chunk (picklable arguments, no I/O besides spectrum files)."""
    return screen(inv, settings)


def dask_client(scheduler, workers: int | None = None):
    """(a ``distributed.Client``, whether this run owns it): ``scheduler`` a client (used as it
    is), an address or a scheduler file, or ``"local"`` (a ``LocalCluster`` of ``workers``
    one-thread worker processes, closed with the client)."""
    if scheduler is None or not isinstance(scheduler, str):
        return scheduler, False
    from distributed import Client, LocalCluster  # lazy: only a Dask run needs it

    if scheduler == "local":
        # dashboard_address ":0": its HTTP server on a free port (None still binds 8787, and a second cluster on the machine warns)
        cluster = LocalCluster(n_workers=max(1, workers or os.cpu_count() or 1), threads_per_worker=1, processes=True, dashboard_address=":0",
                               env={"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"})  # one thread per worker  # fmt: skip
        client = Client(cluster)
        client.close = _closing(client, cluster)
        return client, True
    if not os.path.isfile(scheduler) and ("://" not in scheduler and (os.sep in scheduler or scheduler.endswith(".json"))):
        raise InputError("--scheduler", scheduler, "a reachable Dask scheduler address or scheduler file (no such file)")
    _refuse_a_closed_port(scheduler)
    try:
        if os.path.isfile(scheduler):
            return Client(scheduler_file=scheduler, timeout="10s"), True
        return Client(scheduler, timeout="10s"), True
    except Exception as e:  # noqa: BLE001 -- refused, timed out, a malformed address, or garbage from something that is not Dask
        raise InputError("--scheduler", scheduler, f"a reachable Dask scheduler address or scheduler file ({type(e).__name__}: {str(e)[:200]})") from None


def _refuse_a_closed_port(address: str) -> None:
    """A TCP address whose port refuses the connection is refused at once, with the reason
    (``distributed.Client`` retries it until its 10 s timeout); anything else (a listener that
    is not Dask, a host that does not answer, another protocol) is left to the client. A reachable
    scheduler logs the probe at INFO ("closed before handshake completed")."""
    import socket

    if not address.startswith("tcp://"):
        return
    host, _, port = address[len("tcp://") :].rpartition(":")
    host = host.strip("[]")
    if not host or not port.isdigit() or not 0 < int(port) < 65536:
        return
    try:
        socket.create_connection((host, int(port)), timeout=10.0).close()
    except ConnectionRefusedError:
        raise InputError("--scheduler", address, "a reachable Dask scheduler address or scheduler file (connection refused)") from None
    except (OSError, ValueError, OverflowError):
        return


def _closing(client, cluster):
    close = client.close

    def both(*a, **k):
        close(*a, **k)
        cluster.close()

    return both


def todo_positions(inv: Inventory, hashes: list[str], store: Store, resume: bool) -> np.ndarray:
    """Positions of the ponds to screen (with ``resume``, those whose stored hash differs)."""
    if not resume:
        return np.arange(len(inv))
    done = store.done()
    return np.array([k for k in range(len(inv)) if done.get(inv.id[k]) != hashes[k]], dtype=int)


def execute(inv, settings, todo, chunk_size, hashes, store, client, progress, chunk_delay_s: float = 0.0) -> tuple[list, list[RowError]]:
    """Screen ``todo`` in chunks, locally or on Dask, committing each chunk to the store as it
    finishes; returns the chunks' results ``[(positions, columns)]`` and the rows that failed."""
    chunks = [todo[i : i + chunk_size] for i in range(0, len(todo), chunk_size)]
    delay = chunk_delay_s
    mem: list = []
    failed: list[RowError] = []
    finished = 0

    def commit(c, chunk: Chunk):
        nonlocal finished
        pos = c[chunk.index]
        store.write(chunk.columns, inv.row[pos], [hashes[k] for k in pos])
        mem.append((pos, chunk.columns))
        failed.extend(RowError(int(inv.row[c[k]]), col, val, why) for k, col, val, why in chunk.failed)
        finished += len(c)
        if progress:
            progress(finished, len(todo))

    if client is None:
        for c in chunks:
            commit(c, screen_chunk(inv.take(c), settings))
            if delay:
                time.sleep(delay)
        return mem, failed
    from distributed import as_completed

    futs = {client.submit(screen_chunk, inv.take(c), settings, pure=False): c for c in chunks}
    for fut in as_completed(list(futs)):
        commit(futs[fut], fut.result())
    return mem, failed


def collect(mem: list) -> dict:
    """The result columns of this run's chunks, in inventory order."""
    order = np.argsort(np.concatenate([c for c, _ in mem])) if mem else np.array([], int)
    res = {}
    for col in RESULT_COLUMNS:
        vals = []
        for _, r in mem:
            vals.extend(pylist(r[col]))
        res[col] = [vals[k] for k in order]
    return res


def from_store(store: Store, inv: Inventory) -> dict:
    """The result columns of every pond of ``inv`` in the store (a resumed run)."""
    ids_now = set(inv.id)
    rows = [r for r in store.rows() if r[0] in ids_now]
    return {c: [r[i] for r in rows] for i, c in enumerate(RESULT_COLUMNS)}
