"""The contract with the user's files (issue 13): the tool writes only inside the --out it was
given, never deletes or overwrites what it did not write, leaves nothing half-written behind a
failure or Ctrl-C, and creates folders with the normal permissions."""

from __future__ import annotations

import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from reservoir_slosh.cli.main import app
from reservoir_slosh.errors import InputError
from reservoir_slosh.runfolder import MARKER, RunFolder

ROOT = Path(__file__).resolve().parent.parent
CFG = ROOT / "configs" / "tameike_jra_level2.yaml"
runner = CliRunner()


def _tree(folder: Path) -> dict:
    """Every file under ``folder`` with its bytes (to prove nothing was touched)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _user_folder(tmp_path: Path) -> Path:
    d = tmp_path / "mine"
    (d / "photos").mkdir(parents=True)
    (d / "notes.txt").write_text("survey notes, not reproducible")
    (d / "photos" / "crest.jpg").write_bytes(b"\xff\xd8 jpeg")
    (d / "tier1.json").write_text('{"mine": true}')  # a file of one of the tool's names, not the tool's
    return d


def test_assess_refuses_a_folder_of_the_users_and_touches_nothing(tmp_path):
    d = _user_folder(tmp_path)
    before = _tree(d)
    r = runner.invoke(app, ["assess", str(CFG), "--out", str(d)])
    assert r.exit_code == 2 and "--out" in r.output and "did not write" in r.output
    assert _tree(d) == before
    # --force writes beside the user's files, but never over one of them: the clash is refused
    r = runner.invoke(app, ["assess", str(CFG), "--out", str(d), "--force"])
    assert r.exit_code == 2 and "tier1.json" in r.output
    assert _tree(d) == before and not any(p.name.startswith(".partial") for p in d.iterdir())
    (d / "tier1.json").unlink()
    before = _tree(d)
    r = runner.invoke(app, ["assess", str(CFG), "--out", str(d), "--force"])
    assert r.exit_code == 0, r.output
    after = _tree(d)
    assert {k: after[k] for k in before} == before  # the user's files are unchanged
    assert {"tier1.json", "report.html", "spectrum.png", MARKER} <= set(after)


def test_assess_out_dot_in_the_config_folder_keeps_the_config_and_the_survey(tmp_path, monkeypatch):
    """The hostile tester's case: `--out .` from the folder holding the config and a survey CSV."""
    cfg = tmp_path / "pond.yaml"
    shutil.copy(CFG, cfg)
    (tmp_path / "survey.csv").write_text("x,z\n0,1\n10,-3\n20,1\n")
    before = _tree(tmp_path)
    monkeypatch.chdir(tmp_path)
    r = runner.invoke(app, ["assess", "pond.yaml", "--out", "."])
    assert r.exit_code == 2 and "--out" in r.output
    assert _tree(tmp_path) == before


def test_rerun_replaces_only_the_previous_runs_own_files_with_normal_permissions(tmp_path):
    out = tmp_path / "runs" / "pond"
    r = runner.invoke(app, ["assess", str(CFG), "--out", str(out)])
    assert r.exit_code == 0, r.output
    umask = os.umask(0)
    os.umask(umask)
    for p in (out, out.parent):
        assert (p.stat().st_mode & 0o777) == (0o777 & ~umask)  # not mkdtemp's 0o700
    (out / "my_markup.txt").write_text("the engineer's own note beside the report")
    r = runner.invoke(app, ["assess", str(CFG), "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert (out / "my_markup.txt").read_text() == "the engineer's own note beside the report"
    assert (out / "report.html").is_file() and not any(p.name.startswith(".partial") for p in out.iterdir())


def test_out_that_is_a_file_or_unwritable_is_one_clear_error(tmp_path):
    f = tmp_path / "afile"
    f.write_text("x")
    r = runner.invoke(app, ["assess", str(CFG), "--out", str(f)])
    assert r.exit_code == 2 and "is a file" in r.output and f.read_text() == "x"
    r = runner.invoke(app, ["assess", str(CFG), "--out", str(f / "sub")])
    assert r.exit_code == 2 and "is a file" in r.output
    if os.geteuid() != 0:  # root ignores permissions
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o555)
        try:
            r = runner.invoke(app, ["assess", str(CFG), "--out", str(ro / "x")])
            assert r.exit_code == 2 and "not writable" in r.output
        finally:
            ro.chmod(0o755)


def test_a_failure_while_writing_leaves_nothing_behind(tmp_path):
    out = tmp_path / "new" / "run"
    rf = RunFolder(out, "assess")
    with pytest.raises(RuntimeError):
        with rf.staging() as stage:
            (stage / "tier1.json").write_text("{}")
            raise RuntimeError("renderer crashed")
    assert not (tmp_path / "new").exists()  # the folders this run created are gone, nothing else was there
    keep = tmp_path / "keep"
    keep.mkdir()
    with pytest.raises(KeyboardInterrupt):
        with RunFolder(keep, "assess").staging() as stage:
            (stage / "tier1.json").write_text("{}")
            raise KeyboardInterrupt
    assert keep.is_dir() and list(keep.iterdir()) == []  # the user's empty folder stays, empty


def test_a_kill_while_publishing_leaves_a_folder_the_next_run_replaces(tmp_path, monkeypatch):
    """SIGKILL (or a power cut) runs no handler: publishing cut after its first move, and again
    while the marker's temporary file was being written, left the moved entries with no marker
    listing them, and every later run refused the folder as the user's (the suite resume of CI
    run 36). The marker now claims the entries before they move: the next run replaces them and
    leaves the user's file alone."""
    import reservoir_slosh.runfolder as RF

    out = tmp_path / "run"
    out.mkdir()
    (out / "mine.txt").write_text("the user's")
    rf = RunFolder(out, "assess", force=True)
    stage = rf.open_stage()
    for n in ("tier1.json", "tier2.json", "report.html"):
        (stage / n).write_text(n)
    real, moves = os.replace, []

    class Killed(BaseException):
        pass

    def cut(src, dst):
        if Path(src).parent == stage:
            if moves:
                raise Killed
            moves.append(src)
        real(src, dst)

    monkeypatch.setattr(RF.os, "replace", cut)
    with pytest.raises(Killed):
        rf.publish()
    monkeypatch.setattr(RF.os, "replace", real)
    rf.release()  # a killed process's lock ends with it
    (out / f".{MARKER}.0123abcd.tmp").write_text("{")  # the marker's own atomic write cut short
    assert sum((out / n).exists() for n in ("tier1.json", "tier2.json", "report.html")) == 1
    assert RF.read_marker(out)["status"] == "publishing"
    with pytest.raises(InputError, match="killed while its results were being moved"):  # --resume: nothing left to continue
        RunFolder(out, "assess", resume=True)
    import reservoir_slosh.workflow as W

    monkeypatch.setattr(W.tier2_run, "can_resume", lambda stage, key: True)  # even beside a checkpoint not yet moved
    monkeypatch.setattr(W.api, "input_key", lambda cfg, base: None)
    monkeypatch.setattr(W, "tier2", lambda cfg, base, folder, **kw: folder.resume)
    assert W.pond({}, tmp_path, out) is False  # a screen's pond runs again instead of failing on the refused resume
    with RunFolder(out, "assess").staging() as again:  # not refused as the user's folder
        (again / "tier1.json").write_text("new")
    assert (out / "tier1.json").read_text() == "new" and (out / "mine.txt").read_text() == "the user's"
    assert RF.read_marker(out)["status"] == "complete" and not (out / "tier2.json").exists()


def test_two_runs_into_one_folder_at_once_the_second_is_refused_with_exit_2(tmp_path):
    """Two screens into one folder at once replaced each other's store midway (an internal error,
    SQLite's "attempt to write a readonly database"). The folder is locked from staging (or a
    screen's claim) to publishing: the second run is refused, in this process as in another."""
    out = tmp_path / "o"
    first = RunFolder(out, "assess")
    stage = first.open_stage()
    with pytest.raises(InputError, match="no other run"):
        RunFolder(out, "assess", force=True).open_stage()
    code = "import sys; from reservoir_slosh.runfolder import RunFolder; RunFolder(sys.argv[1], 'assess', force=True).open_stage()"
    other = subprocess.run([sys.executable, "-c", code, str(out)], capture_output=True, text=True)
    assert other.returncode != 0 and "no other run" in other.stderr
    (stage / "tier1.json").write_text("{}")
    first.publish()
    with RunFolder(out, "assess").staging() as again:  # released by publishing
        (again / "tier1.json").write_text("{}")
    screen = RunFolder(tmp_path / "s", "screen")
    screen.claim()
    r = runner.invoke(app, ["screen", str(ROOT / "configs" / "inventory_tier2.csv"), "--out", str(tmp_path / "s"), "--force"])
    assert r.exit_code == 2 and "no other run" in r.output and "Traceback" not in r.output
    screen.release()
    r = runner.invoke(app, ["screen", str(ROOT / "configs" / "inventory_tier2.csv"), "--out", str(tmp_path / "s"), "--force"])
    assert r.exit_code == 0, r.output


def test_a_previous_run_of_another_kind_is_not_replaced(tmp_path):
    out = tmp_path / "o"
    with RunFolder(out, "screen").staging() as stage:
        (stage / "results.csv").write_text("id\n")
    with pytest.raises(InputError, match="previous 'screen' run"):
        RunFolder(out, "assess")


def test_screen_without_resume_starts_a_fresh_store(tmp_path):
    """Issue 13: screening into an existing --out without --resume kept the previous run's rows
    in results.sqlite while results.csv had the new ones."""
    inv = tmp_path / "inv.csv"
    src = (ROOT / "configs" / "inventory_example.csv").read_text().splitlines()
    inv.write_text("\n".join(src[:8]) + "\n")  # 7 good ponds
    out = tmp_path / "o"
    assert runner.invoke(app, ["screen", str(inv), "--out", str(out), "--no-plots"]).exit_code == 0
    inv.write_text("\n".join(src[:3]) + "\n")  # now 2 ponds
    r = runner.invoke(app, ["screen", str(inv), "--out", str(out), "--no-plots"])
    assert r.exit_code == 0, r.output
    n = sqlite3.connect(out / "results.sqlite").execute("SELECT COUNT(*) FROM results").fetchone()[0]
    assert n == 2
    assert len((out / "results.csv").read_text().strip().splitlines()) == 3


@pytest.mark.slow
def test_a_ctrl_c_inside_compiled_code_is_deferred_and_an_ignored_one_stays_ignored():
    """``sph.interrupt.uninterrupted``: with Python's handler, a SIGINT inside the block is raised as
    KeyboardInterrupt after it; with SIGINT ignored (a process started by ``cmd &`` or nohup) it
    stays ignored inside the block too (it was recorded and raised there, and lost between blocks:
    such a run finished as if never interrupted in 2 of 8 tries)."""
    from reservoir_slosh.sph.interrupt import uninterrupted

    before = signal.signal(signal.SIGINT, signal.default_int_handler)  # as in a terminal (this worker may have inherited SIG_IGN)
    try:
        with pytest.raises(KeyboardInterrupt):
            with uninterrupted():
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.01)  # delivered, and deferred to the end of the block
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        with uninterrupted():
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.01)
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, before)


def test_a_sigterm_handled_in_python_is_deferred_out_of_compiled_code():
    """With a Python handler for SIGTERM (the CLI's: cli.common.terminate_as_interrupt), a SIGTERM
    inside ``uninterrupted`` runs that handler after the block, in plain Python code, then raises
    KeyboardInterrupt (raised inside a kernel it was a SystemError and exit 1 under nohup, where
    SIGINT is ignored); the handler is restored after the block."""
    from reservoir_slosh.sph.interrupt import uninterrupted

    calls = []
    before = signal.signal(signal.SIGTERM, lambda s, f: calls.append(s))
    ign = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with pytest.raises(KeyboardInterrupt):
            with uninterrupted():
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(0.01)
                assert calls == []  # deferred
        assert calls == [signal.SIGTERM] and signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL
    finally:
        signal.signal(signal.SIGTERM, before)
        signal.signal(signal.SIGINT, ign)


def test_sigterm_during_tier2_under_nohup_keeps_a_checkpoint_exits_130_and_resumes(tmp_path):
    """SIGTERM (kill, timeout, a scheduler) to `assess --tier 2` started with SIGINT ignored (nohup,
    `cmd &`): the Ctrl-C path (one line, exit 130, the checkpoint kept), and `--resume` finishes;
    before, a SIGTERM ended the run on the spot and left no checkpoint of its last blocks."""
    rec, cfg, out, cmd, env = _interruptible_tier2(tmp_path)
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))  # fmt: skip
    t0 = time.time()
    while not (out / ".partial-assess" / "checkpoint.npz").is_file() and p.poll() is None and time.time() - t0 < 300:
        time.sleep(0.05)
    time.sleep(0.5)
    running = p.poll() is None
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    assert running, f"the run ended (exit {p.returncode}) before the SIGTERM: {err[-2000:]}"
    assert p.returncode == 130 and "Traceback" not in err and "--resume" in err, err
    assert (out / ".partial-assess" / "checkpoint.npz").is_file() and not (out / "tier2.json").exists()
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stderr
    assert (out / "tier2.json").is_file()


def _interruptible_tier2(tmp_path):
    """A small `assess --tier 2` whose 40 s record is long enough that an interrupt lands mid-run
    on a fast machine: (record, config, run folder, command, environment)."""
    from reservoir_slosh.motion.synthetic import write_harmonic_record

    rec = write_harmonic_record(tmp_path / "h.txt", 0.004, 1.8, 40.0)
    cfg = tmp_path / "c.yaml"
    cfg.write_text(
        "reservoir: {bottom_width: 1.0, depth: 0.5, slope: 0, freeboard: 0.3}\n"
        f"ground_motion: {{record: {{file: {rec.name}, format: columns, units: m/s2, time_column: 0, column: 1}}}}\n"
        "tier2: {particles_per_depth: 10, settle_s: 0.2, checkpoint_interval_s: 1000}\n"
    )
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "reservoir_slosh.cli.main", "assess", str(cfg), "--tier", "2", "--out", str(out)]
    return rec, cfg, out, cmd, dict(os.environ, NUMBA_NUM_THREADS="1")


def test_ctrl_c_during_tier2_keeps_a_checkpoint_exits_130_and_resumes(tmp_path):
    """Ctrl-C (SIGINT) in the middle of `assess --tier 2`: one line, exit 130, no traceback, no
    summary published; `--resume` after an edit of the config or of the record's content is
    refused in one line naming the change (exit 2, the checkpoint kept: issue 21); with the inputs
    as they were, `--resume` finishes the run; a damaged checkpoint is refused naming the file."""
    rec, cfg, out, cmd, env = _interruptible_tier2(tmp_path)

    def as_from_a_terminal():  # Ctrl-C reaches a foreground process: under `make test &` or nohup the shell passes SIGINT down ignored
        signal.signal(signal.SIGINT, signal.SIG_DFL)

    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, preexec_fn=as_from_a_terminal)
    t0 = time.time()
    while not (out / ".partial-assess" / "checkpoint.npz").is_file() and p.poll() is None and time.time() - t0 < 300:
        time.sleep(0.05)
    time.sleep(0.5)
    running = p.poll() is None  # a run that ended before the Ctrl-C says so, instead of failing on its exit code
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert running, f"the run ended (exit {p.returncode}) before the Ctrl-C, {time.time() - t0:.1f} s after it started: {err[-2000:]}"
    assert p.returncode == 130, err
    assert "Traceback" not in err and "--resume" in err
    assert not (out / "tier2.json").exists()
    # issue 21: a resume after an edit is refused with what changed, and the checkpoint is kept
    text = cfg.read_text()
    cfg.write_text(text.replace("freeboard: 0.3", "freeboard: 0.2"))
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 2 and "reservoir.freeboard 0.3 -> 0.2" in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert "run without --resume" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert (out / ".partial-assess" / "checkpoint.npz").is_file()
    cfg.write_text(text)
    original = rec.read_bytes()
    rec.write_bytes(original.replace(b"e-", b"E-", 1))  # the same file name, one character of its content changed
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 2 and "the content of ground_motion.record.file" in r.stderr, r.stderr
    rec.write_bytes(original)
    # a damaged checkpoint (cut short) is refused in one line naming the file (it was an internal error, exit 1)
    ckpt = out / ".partial-assess" / "checkpoint.npz"
    whole = ckpt.read_bytes()
    ckpt.write_bytes(whole[: len(whole) // 3])
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 2 and "checkpoint.npz: BadZipFile" in r.stderr and "without --resume" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    from reservoir_slosh import api, config
    from reservoir_slosh.tier2.run import can_resume

    key = api.input_key(*config.load(cfg))
    assert not can_resume(out / ".partial-assess", key)  # a screen's pond starts such a run again instead of failing
    # a checkpoint whose numbers are damaged (a NaN) is refused the same way: it ran on and was
    # reported as an SPH blow-up with advice to raise the speed of sound (exit 4)
    ckpt.write_bytes(whole)
    with np.load(ckpt) as d:
        state = dict(d)
    state["x"][3] = np.nan
    np.savez(ckpt, **state)
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 2 and "checkpoint.npz: ValueError: the state's x hold numbers that are not finite" in r.stderr, r.stderr
    assert not (out / "failure.json").exists()
    ckpt.write_bytes(whole)
    assert can_resume(out / ".partial-assess", key)
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, env=env, timeout=600)
    assert r.returncode == 0, r.stderr
    assert (out / "tier2.json").is_file() and not (out / ".partial-assess").exists()


def test_run_folders_made_at_once_by_several_processes_share_their_parent(tmp_path):
    """A screen's workers create DIR/tier2/<id>/ at the same moment: the one that finds DIR/tier2
    made by another goes on (it failed a pond with FileExistsError), and a failed run removes only
    what it created itself."""
    import threading

    from reservoir_slosh.runfolder import RunFolder

    parent = tmp_path / "screen" / "tier2"
    folders = [RunFolder(parent / f"P{k}", "assess") for k in range(8)]
    barrier = threading.Barrier(len(folders))
    errors = []

    def make(f):
        barrier.wait()
        try:
            f._mkdirs()
        except OSError as e:  # noqa: PERF203
            errors.append(e)

    threads = [threading.Thread(target=make, args=(f,)) for f in folders]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and all((parent / f"P{k}").is_dir() for k in range(8))
    assert sum(parent in f._created for f in folders) == 1  # exactly one of them made the shared parent
    lonely = next(f for f in folders if parent not in f._created)
    lonely.discard()
    assert parent.is_dir() and not lonely.out.exists()


def test_a_ctrl_c_during_a_snapshot_write_waits_for_it(tmp_path):
    """A SIGINT that lands while the run writes a snapshot (a zip) is raised after the write: the
    snapshot is whole and the run stops with its checkpoint. Before, the interrupt broke the zip
    mid-write and its close raised ValueError ("Can't close the ZIP file while there is an open
    writing handle"): `assess --tier 2` answered "internal error", exit 1, instead of 130 (seen in
    a clean-clone run of the Ctrl-C test above). Run in a subprocess: the signal goes to it, not to
    pytest."""
    script = tmp_path / "snap.py"
    script.write_text(f'''
import os, signal, sys
import numpy as np
from pathlib import Path
from reservoir_slosh import api, config
from reservoir_slosh.tier2 import run as R
from reservoir_slosh.motion.synthetic import write_harmonic_record

signal.signal(signal.SIGINT, signal.default_int_handler)
d = Path({str(tmp_path)!r})
write_harmonic_record(d / "h.txt", 0.004, 1.8, 4.0)
(d / "c.yaml").write_text("reservoir: {{bottom_width: 1.0, depth: 0.5, slope: 0, freeboard: 0.3}}\\n"
    "ground_motion: {{record: {{file: h.txt, format: columns, units: m/s2, time_column: 0, column: 1}}}}\\n"
    "tier2: {{particles_per_depth: 6, settle_s: 0.1, model: sph, resolution: fixed}}\\n")
real = np.savez_compressed
calls = []
def interrupted(f, **kw):  # the Ctrl-C arrives as the third snapshot starts
    calls.append(1)
    if len(calls) == 3:
        os.kill(os.getpid(), signal.SIGINT)
    return real(f, **kw)
R.np.savez_compressed = interrupted
cfg, base = config.load(d / "c.yaml")
try:
    api.run_tier2(cfg, base, d / "run")
    print("finished")
except KeyboardInterrupt:
    snaps = sorted((d / "run" / "snapshots").glob("*.npz"))
    ok = all(len(np.load(s).files) > 0 for s in snaps)
    print("interrupted", len(snaps), ok, (d / "run" / "checkpoint.npz").is_file())
''')
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stdout.split()[-4:] == ["interrupted", "3", "True", "True"], r.stdout + r.stderr[-2000:]
