"""Tier 2 figures and exports: run-up histories, snapshots at peak run-up, animation, VTK."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..runfolder import TIER2_RESULT
from ..tier2 import probes as PR
from .plots import pyplot, save


def _snapshots(out: Path) -> list[Path]:
    return sorted((Path(out) / "snapshots").glob("*.npz"))


def plot_runup(result, path: Path) -> None:
    """Run-up on both banks with the freeboard line, Tier 1's linear time history and, beside SPH,
    the shallow-water model's (``tier2.model: both``)."""
    rows = result.rows
    sph = {side: (rows[:, PR.col("time_s")], rows[:, PR.col(f"runup_{side}_m")]) for side in ("left", "right")}
    _runup_figure(result, path, sph, result.shallow_water, result.plan.record_duration_s)


def plot_runup_shallow_water(result, path: Path) -> None:
    """The shallow-water answer's run-up on both banks (a :class:`~..tier2.results.ShallowWaterTier2`)
    with the freeboard line and Tier 1's linear time history."""
    _runup_figure(result, path, None, result.swe, result.record_duration_s)


def _runup_figure(result, path: Path, sph: dict | None, swe, record_s: float) -> None:
    plt = pyplot()

    lin = result.linear
    fb = result.freeboard_m
    events = result.exceedance_events if sph is not None else ()
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    for k, (ax, side, lin_eta) in enumerate(((axes[0], "left", lin.eta_left_m), (axes[1], "right", lin.eta_right_m))):
        if sph is not None:
            ax.plot(*sph[side], color="C0", lw=1.2, label="SPH run-up (vertical)")
        ax.plot(lin.time_s, lin_eta, color="C1", lw=1.0, ls="--", label="Tier 1 linear modal history")
        if swe is not None:
            ax.plot(swe.time_s, swe.runup_m[:, k], color="C2", lw=0.9 if sph is not None else 1.2, alpha=0.85,
                    label="shallow water + linear short waves")  # fmt: skip
        ax.axhline(fb[side], color="C3", lw=1.2, label="freeboard (the crest)")
        ax.annotate(f"{fb[side]:.2f} m", (0.0, fb[side]), xycoords=("axes fraction", "data"), xytext=(3, -2), textcoords="offset points",
                    fontsize=7, color="C3", va="top")  # fmt: skip
        ax.axvline(record_s, color="0.6", lw=0.8, ls=":")
        for e in events:
            if e["side"] == side:
                ax.axvspan(e["start_s"], e["end_s"], color="C3", alpha=0.15)
        ax.set_ylabel(f"{side} bank [m]")
        ax.grid(alpha=0.3)
    # one legend for both banks, between the title and the axes: inside an axis it hid the peak run-up
    # where that came late in the run (the example tameike's left bank at 105 s)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.935), ncol=len(labels), fontsize=8, frameon=False)
    fig.subplots_adjust(top=0.85)
    axes[1].set_xlabel("time [s] (dotted: end of record)")
    model = "" if sph is not None else " (shallow-water model)"
    fig.suptitle(f"{result.name or 'reservoir'}: Tier 2 verdict {result.verdict}{model}", y=0.985)
    save(fig, path)


def _draw_state(ax, d, section, title):
    f = ~d["is_wall"]
    v = np.hypot(d["u"][f], d["w"][f])
    ax.scatter(d["x"][~f], d["z"][~f], s=2, color="0.55", lw=0)
    sc = ax.scatter(d["x"][f], d["z"][f], s=3, c=v, cmap="viridis", lw=0)
    ax.set_aspect("auto")
    ax.set_title(title, fontsize=9)
    return sc


def plot_peak_snapshots(result, out: Path, path: Path) -> None:
    """The section at the snapshots nearest the peak run-up on each bank."""
    plt = pyplot()

    snaps = _snapshots(out)
    if not snaps:
        return
    times = np.array([float(np.load(s)["t"]) for s in snaps])
    rows = result.rows
    fig, axes = plt.subplots(2, 1, figsize=(10, 5.5), sharex=True)
    sc = None
    for ax, side in ((axes[0], "left"), (axes[1], "right")):
        col = PR.col(f"runup_{side}_m")
        k = int(np.nanargmax(rows[:, col]))
        tk = rows[k, PR.col("time_s")]
        j = int(np.argmin(np.abs(times - tk)))
        d = np.load(snaps[j])
        sc = _draw_state(ax, d, result.section, f"{side} peak run-up {rows[k, col]:.2f} m at t = {tk:.1f} s (snapshot t = {times[j]:.1f} s)")
        ax.set_ylabel("z [m]")
    axes[1].set_xlabel("x [m]")
    if sc is not None:
        fig.colorbar(sc, ax=axes, label="speed [m/s]", shrink=0.8)
    save(fig, path)


def write_animation(out: Path, path: Path, fps: int = 10) -> None:
    """animation.gif from the snapshots (Pillow writer)."""
    plt = pyplot()
    from matplotlib.animation import FuncAnimation, PillowWriter

    snaps = _snapshots(out)
    if not snaps:
        return
    first = np.load(snaps[0])
    fig, ax = plt.subplots(figsize=(9, 3))
    f = ~first["is_wall"]
    ax.scatter(first["x"][~f], first["z"][~f], s=2, color="0.55", lw=0)
    pts = ax.scatter(first["x"][f], first["z"][f], s=3, color="C0", lw=0)
    title = ax.set_title("")

    def frame(k):
        d = np.load(snaps[k])
        ff = ~d["is_wall"]
        pts.set_offsets(np.column_stack([d["x"][ff], d["z"][ff]]))
        title.set_text(f"t = {float(d['t']):.1f} s")
        return pts, title

    FuncAnimation(fig, frame, frames=len(snaps), blit=False).save(str(path), writer=PillowWriter(fps=fps))
    plt.close(fig)


def write_vtk(out: Path) -> int:
    """Legacy-VTK point files (``vtk/NNNNN.vtk``) of the snapshots for ParaView; returns the count."""
    snaps = _snapshots(out)
    vdir = Path(out) / "vtk"
    vdir.mkdir(exist_ok=True)
    for s in snaps:
        d = np.load(s)
        n = d["x"].size
        lines = ["# vtk DataFile Version 3.0", f"reservoir-slosh t={float(d['t']):.6g}", "ASCII", "DATASET POLYDATA", f"POINTS {n} float"]
        lines += [f"{x:.6g} 0 {z:.6g}" for x, z in zip(d["x"], d["z"])]
        lines += [f"VERTICES {n} {2 * n}"] + [f"1 {i}" for i in range(n)]
        lines += [f"POINT_DATA {n}", "VECTORS velocity float"] + [f"{u:.6g} 0 {w:.6g}" for u, w in zip(d["u"], d["w"])]
        for name in ("rho", "p"):
            lines += [f"SCALARS {name} float 1", "LOOKUP_TABLE default"] + [f"{v:.6g}" for v in d[name]]
        lines += ["SCALARS wall int 1", "LOOKUP_TABLE default"] + [str(int(v)) for v in d["is_wall"]]
        (vdir / (s.stem + ".vtk")).write_text("\n".join(lines) + "\n")
    return len(snaps)


def write_all(result, out: Path, animation: bool = False, vtk: bool = False) -> list[str]:
    """The Tier 2 figures (and on request the animation and VTK files) of ``result`` into ``out``."""
    out = Path(out)
    written = [TIER2_RESULT, "probes.csv"]
    plot_runup(result, out / "runup.png")
    written.append("runup.png")
    plot_peak_snapshots(result, out / result.folder, out / "snapshots.png")
    written.append("snapshots.png")
    if animation:
        write_animation(out, out / "animation.gif")
        written.append("animation.gif")
    if vtk:
        write_vtk(out)
        written.append("vtk/")
    return written


def write_shallow_water(result, out: Path) -> list[str]:
    """The figure of a shallow-water Tier 2 answer into ``out``."""
    plot_runup_shallow_water(result, Path(out) / "runup.png")
    return [TIER2_RESULT, "shallow_water.csv", "runup.png"]
