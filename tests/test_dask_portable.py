"""A screen's Tier 2 on a Dask cluster that shares no file system with the client (issue 24): a
scheduler and two workers started as separate processes, each worker under ``unshare -m`` with an
empty tmpfs mounted over the client's folder, so that any path of the client's that leaks into a
task fails it. Where a mount namespace is not permitted (an unprivileged container), each worker
runs under a Python audit hook that refuses every file operation inside the client's folder
instead (:data:`SANDBOX`): the test never skips. The tasks carry their input files and return
their run folders, which the client writes; the rows equal the local pool's."""

from __future__ import annotations

import csv
import json
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from reservoir_slosh import config
from reservoir_slosh.cli.main import app

ROOT = Path(__file__).resolve().parent.parent
runner = CliRunner()
pytestmark = pytest.mark.slow


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _can_unshare(folder: Path) -> bool:
    try:
        r = subprocess.run(["unshare", "-m", "--propagation", "private", "sh", "-c", f"mount -t tmpfs none {folder} && test ! -e {folder}/probe"],
                           capture_output=True, timeout=20)  # fmt: skip
        return r.returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


#: a Dask worker that cannot touch the client's folder (argv[1]): every audited file operation (open,
#: os.mkdir, os.listdir, os.scandir, os.rename, os.remove, shutil.*, ...) on a path inside it raises
#: PermissionError (PEP 578 audit hooks; a hook binds its own process only, so the worker runs without
#: a nanny); the rest of argv goes to ``dask worker``
SANDBOX = """
import os, sys
root = os.path.realpath(sys.argv.pop(1))
def inside(a):
    if isinstance(a, (str, bytes, os.PathLike)):
        try:
            p = os.path.realpath(os.fsdecode(a))
        except (TypeError, ValueError):
            return False
        return p == root or p.startswith(root + os.sep)
    return False
def hook(event, args):
    if (event == "open" or event.startswith(("os.", "shutil."))) and any(inside(a) for a in args):
        raise PermissionError(f"the client's folder is not visible to this worker ({event})")
sys.addaudithook(hook)
from distributed.cli.dask_worker import main
sys.argv[0] = "dask-worker"
main()
"""


def _worker_command(client_dir: Path, port: int, sandbox: str) -> list[str]:
    """A ``dask worker`` process that cannot see ``client_dir``: under ``unshare -m`` with a tmpfs
    over it (``sandbox`` "unshare"), or under :data:`SANDBOX` ("audit")."""
    args = [f"tcp://127.0.0.1:{port}", "--nworkers", "1", "--nthreads", "1", "--no-dashboard"]
    if sandbox == "unshare":
        dask = str(Path(sys.executable).with_name("dask"))
        return ["unshare", "-m", "--propagation", "private", "sh", "-c", f"mount -t tmpfs none {client_dir} && exec {dask} worker {' '.join(args)}"]
    # no nanny: the worker runs in this process, under its hook (a nanny's worker is a new process without it)
    return [sys.executable, "-c", SANDBOX, str(client_dir), f"tcp://127.0.0.1:{port}", "--no-nanny", "--nthreads", "1", "--no-dashboard"]


def _sandbox(client_dir: Path) -> str:
    """``unshare`` where a mount namespace is permitted, else ``audit``; the environment variable
    ``RESERVOIR_SLOSH_TEST_SANDBOX=audit`` forces the audit hook (to test it where unshare works)."""
    forced = os.environ.get("RESERVOIR_SLOSH_TEST_SANDBOX")
    if forced in ("unshare", "audit"):
        return forced
    return "unshare" if shutil.which("unshare") is not None and _can_unshare(client_dir) else "audit"


def _workers_cannot_read(client, probe: Path) -> None:
    """Every worker fails to read ``probe`` (a file in the client's folder): the sandbox works."""

    def read(p=str(probe)):
        try:
            with open(p, encoding="utf-8") as f:
                return f.read()
        except OSError as e:
            return f"refused: {type(e).__name__}"

    got = client.run(read)
    assert len(got) == 2 and all(v.startswith("refused") for v in got.values()), got


def test_a_file_is_keyed_by_its_content_not_its_place(tmp_path):
    rec = ROOT / "configs" / "records" / "RSN1106_KOBE_KJM000.AT2"
    cfg = {"reservoir": {"surface_width": 20.0, "depth": 2.0, "slope": "1:2", "freeboard": 0.5},
           "ground_motion": {"record": {"file": str(rec), "format": "at2"}}}  # fmt: skip
    a = config.key_of(config.validate(cfg), tmp_path)
    (tmp_path / "moved.at2").write_bytes(rec.read_bytes())
    cfg["ground_motion"]["record"]["file"] = "moved.at2"
    b = config.key_of(config.validate(cfg), tmp_path)
    assert a.digest == b.digest and not b.changes(a)
    (tmp_path / "edited.at2").write_bytes(rec.read_bytes() + b"\n")  # one more byte: another content
    cfg["ground_motion"]["record"]["file"] = "edited.at2"
    c = config.key_of(config.validate(cfg), tmp_path)
    assert c.digest != a.digest and f"the content of ground_motion.record.file ({tmp_path / 'edited.at2'})" in c.changes(a)


def test_dask_workers_without_the_clients_files_give_the_local_pools_rows(tmp_path):
    pytest.importorskip("distributed")
    client_dir = tmp_path / "client"
    client_dir.mkdir()
    (client_dir / "probe").write_text("the client's file")
    sandbox = _sandbox(client_dir)
    # the inputs live only in the client's folder: the inventory, the record and its options
    inv = client_dir / "inv.csv"
    # without S03 and S06 (the finest runs, by the freeboard rule): the two ponds of --tier2-max 2 are S01 and S02
    inv.write_text("\n".join(ln for ln in (ROOT / "configs" / "inventory_tier2.csv").read_text().splitlines() if not ln.startswith(("S03", "S06"))) + "\n")
    (client_dir / "kobe.at2").write_bytes((ROOT / "configs" / "records" / "RSN1106_KOBE_KJM000.AT2").read_bytes())
    rec = yaml.safe_load((ROOT / "configs" / "records" / "kobe_tier2.yaml").read_text())
    rec["file"] = "kobe.at2"
    (client_dir / "rec.yaml").write_text(yaml.safe_dump(rec))
    t2 = client_dir / "t2.yaml"
    t2.write_bytes((ROOT / "tests" / "data" / "tier2_ci.yaml").read_bytes())
    common = ["screen", str(inv), "--record-config", str(client_dir / "rec.yaml"), "--tier2-config", str(t2), "--json", "--no-plots",
              "--tier2-max", "2"]  # fmt: skip
    r = runner.invoke(app, [*common, "--out", str(client_dir / "local"), "--workers", "2"])
    assert r.exit_code == 0, r.output
    port = _free_port()
    dask = str(Path(sys.executable).with_name("dask"))
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]  # fmt: skip
    try:
        time.sleep(2.0)
        for _ in range(2):
            procs.append(subprocess.Popen(_worker_command(client_dir, port, sandbox), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        from distributed import Client

        with Client(f"tcp://127.0.0.1:{port}", timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
            _workers_cannot_read(c, client_dir / "probe")
        r = runner.invoke(app, [*common, "--out", str(client_dir / "dask"), "--scheduler", f"tcp://127.0.0.1:{port}"])
    finally:
        for p in procs:
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
    assert r.exit_code == 0, r.output
    s = json.loads(r.stdout)
    assert s["tier2_complete"] == 2 and s["tier2_failed"] == 0

    def rows(p):
        with open(p, newline="", encoding="utf-8") as f:
            return {x["id"]: {k: v for k, v in x.items() if k != "tier2_wall_time_s"} for x in csv.DictReader(f)}

    a, b = rows(client_dir / "local" / "results.csv"), rows(client_dir / "dask" / "results.csv")
    assert a.keys() == b.keys()
    for k in a:
        for c in a[k]:
            try:
                assert float(a[k][c]) == pytest.approx(float(b[k][c]), rel=1e-6), (k, c)
            except ValueError:
                assert a[k][c] == b[k][c], (k, c)
    ran = [k for k, x in b.items() if x["tier2_verdict"]]
    assert len(ran) == 2
    for k in ran:  # the client wrote each run folder the workers returned
        for f in ("tier2.json", "probes.csv", "report.html", "inputs.json"):
            assert (client_dir / "dask" / "tier2" / k / f).is_file(), (k, f)
        m = json.loads((client_dir / "dask" / "tier2" / k / ".reservoir-slosh.json").read_text())
        assert m["status"] == "complete"
