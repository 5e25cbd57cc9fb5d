"""Matplotlib figures of result objects (Agg backend, files only)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(fig, path, dpi: int = 110) -> Path:
    """Write ``fig`` as PNG to ``path`` and close it."""
    import matplotlib.pyplot as plt

    path = Path(path)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def _draw_section(ax, sec, bed_label: str = "bed", still_ls: str = "-") -> None:
    """Wet area, bed polyline and the still-water line."""
    wet = sec.wet_polygon()
    ax.fill(wet[:, 0], wet[:, 1], color="#cfe3f5", lw=0)
    ax.plot(sec.bed[:, 0], sec.bed[:, 1], color="#6b4f2a", lw=2, label=bed_label)
    ax.axhline(0, color="#2b6cb0", lw=0.8, ls=still_ls, label="still water" if still_ls != "-" else None)


def _surface_shape(mode, sec, x) -> np.ndarray:
    """Free-surface shape of ``mode`` at ``x`` (the FE shape, or the equivalent rectangle's)."""
    if mode.surface_x_m is not None:
        return np.interp(x, mode.surface_x_m, mode.surface_shape)
    return -np.cos(mode.number * np.pi * (x - sec.x_left) / sec.surface_width)


def plot_modes(result, path: str | Path) -> Path:
    """Cross-section with still water and the free-surface shapes of the modes."""
    plt = _plt()
    sec = result.section
    fig, ax = plt.subplots(figsize=(8, 4), constrained_layout=True)
    _draw_section(ax, sec)
    amp = 0.15 * sec.depth
    for m in result.modes:
        x = m.surface_x_m if m.surface_x_m is not None else np.linspace(sec.x_left, sec.x_right, 200)
        ax.plot(x, amp * _surface_shape(m, sec, x), lw=1.5, label=f"mode {m.number}: T = {m.period_s:.3g} s")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(f"Sloshing modes ({result.method}); shapes not to scale")
    ax.legend(fontsize=8, loc="lower right")
    ax.set_aspect("auto")
    return save(fig, path, dpi=120)


def plot_record_spectrum(rs, record, path) -> Path:
    """Pseudo-acceleration and displacement spectra of a record."""
    plt = _plt()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    a1.loglog(rs.period_s, rs.psa_m_s2, "k-")
    a1.set_xlabel("period T [s]")
    a1.set_ylabel("PSa [m/s2]")
    a1.grid(True, which="both", alpha=0.3)
    a2.loglog(rs.period_s, rs.sd_m, "b-")
    a2.set_xlabel("period T [s]")
    a2.set_ylabel("Sd [m]")
    a2.grid(True, which="both", alpha=0.3)
    fig.suptitle(f"{Path(record.source).name}: damping {100 * rs.damping:g} %, PGA {record.pga:.3g} m/s2")
    return save(fig, path)


def plot_assessment_spectrum(result: dict, path) -> Path:
    """Spectrum with each mode's period marked and the freeboard-equivalent Sa drawn."""
    plt = _plt()
    sa_at = result["_spectrum_fn"]
    T = np.geomspace(0.05, max(300.0, 2 * result["modes"][0]["period_s"]), 400)
    sa, ext = sa_at(T)
    fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    ax.loglog(T[~ext], sa[~ext], "k-", label="spectrum")
    if np.any(ext):
        ax.loglog(T[ext], sa[ext], "k--", label="long-period rule (constant Sd)")
    for m in result["modes"]:
        if m["wave_height_right_m"] == 0 and m["wave_height_left_m"] == 0:
            ax.axvline(m["period_s"], color="0.7", lw=0.8, ls=":")
            continue
        ax.axvline(m["period_s"], color="C0", lw=1)
        ax.plot(m["period_s"], m["sa_m_s2"], "o", color="C0")
        ax.annotate(f"T{m['number']} = {m['period_s']:.3g} s", (m["period_s"], m["sa_m_s2"]), textcoords="offset points", xytext=(5, 5), fontsize=8)
    fe = result.get("freeboard_equivalent_sa_m_s2")
    if fe:
        ax.axhline(fe, color="C3", lw=1.2, label=f"freeboard-equivalent Sa (mode 1) = {fe:.3g} m/s2")
    ax.set_xlabel("period T [s]")
    ax.set_ylabel(f"Sa [m/s2], damping {100 * result['damping']:g} %")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    name = result["ground_motion"].get("spectrum", {}).get("name") or Path(result["ground_motion"].get("record", {}).get("source", "record")).name
    ax.set_title(name)
    return save(fig, path)


def plot_section_wave(result: dict, path) -> Path:
    """Cross-section with still water, crest and the predicted linear wave (mode shapes scaled)."""
    plt = _plt()
    sec = result["_section"]
    modal = result["_modal"]
    fig, ax = plt.subplots(figsize=(9, 3.8), constrained_layout=True)
    _draw_section(ax, sec, "bed / bank", "--")
    fb = result["freeboard_m"]
    ax.plot([sec.bed[0, 0]], [fb["left"]], "v", color="k")
    ax.plot([sec.bed[-1, 0]], [fb["right"]], "v", color="k", label="crest")
    # an envelope: SRSS of modal contributions along the surface
    x = np.linspace(sec.x_left, sec.x_right, 300)
    env2 = np.zeros_like(x)
    for m, md in zip(modal.modes, result["modes"]):
        if md["wave_height_right_m"] == 0 and md["wave_height_left_m"] == 0:
            continue
        amp = md["sa_g"] * m.participation_m  # Gamma_n Sa / g, with the run's g
        env2 += (amp * _surface_shape(m, sec, x)) ** 2
    env = np.sqrt(env2)
    ax.plot(x, env, color="C3", lw=1.5, label="linear wave envelope (SRSS)")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(f"verdict {result['verdict']}: wave {result['wave_height_m']['max']:.2f} m vs freeboard {min(fb['left'], fb['right']):.2f} m")
    ax.legend(fontsize=8, loc="lower center", ncol=4)
    return save(fig, path)


def plot_time_history(result: dict, path) -> Path:
    """Linear shoreline elevation time histories with the freeboard lines."""
    plt = _plt()
    th = result["_time_history"]
    fb = result["freeboard_m"]
    fig, ax = plt.subplots(figsize=(9, 3.5), constrained_layout=True)
    ax.plot(th.time_s, th.eta_left_m, lw=0.9, label="left shoreline")
    ax.plot(th.time_s, th.eta_right_m, lw=0.9, label="right shoreline")
    ax.axhline(fb["left"], color="C3", lw=1, ls="--", label="freeboard")
    ax.axhline(-fb["left"], color="0.6", lw=0.6, ls=":")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("elevation [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Tier 1 linear modal time history")
    return save(fig, path)
