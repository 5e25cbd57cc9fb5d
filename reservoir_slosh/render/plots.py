"""Matplotlib figures of result objects (Agg backend, files only)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def pyplot():
    """matplotlib's pyplot as every figure of the package draws with it: the Agg backend (files
    only), and no math text: a ``$`` in a user's text (a reservoir's name, a pond id, a record's
    file name) is a character, not the start of a TeX expression that fails to parse (a record
    named ``m$\\frac{x$.txt`` ended an assessment with an internal error)."""
    import matplotlib

    matplotlib.use("Agg")
    matplotlib.rcParams["text.parse_math"] = False
    import matplotlib.pyplot as plt

    return plt


#: the tool's name, written into every figure's metadata: a figure file the user names (``--plot``)
#: is written over only where it holds this mark (a file of the user's is never overwritten)
MARK = "reservoir-slosh"
#: how each format carries the mark: matplotlib's metadata, or Pillow's keywords for the raster formats it writes
_MARK_KWARGS = {
    "png": {"metadata": {"Software": MARK}}, "pdf": {"metadata": {"Creator": MARK}}, "svg": {"metadata": {"Creator": MARK}},
    "svgz": {"metadata": {"Creator": MARK}}, "eps": {"metadata": {"Creator": MARK}}, "ps": {"metadata": {"Creator": MARK}},
    "jpg": {"pil_kwargs": {"comment": MARK}}, "jpeg": {"pil_kwargs": {"comment": MARK}},
    "tif": {"pil_kwargs": {"description": MARK}}, "tiff": {"pil_kwargs": {"description": MARK}},
    "webp": {"pil_kwargs": {"xmp": MARK.encode()}},
}  # fmt: skip
#: a figure file larger than this is not read for the mark (it is not one of this tool's)
MARK_SCAN_BYTES = 64 * 2**20


def is_marked(path) -> bool:
    """``path`` is a figure this tool wrote (:data:`MARK` in its bytes; an ``.svgz`` read unzipped)."""
    import gzip

    p = Path(path)
    try:
        if p.stat().st_size > MARK_SCAN_BYTES:
            return False
        data = p.read_bytes()
        if p.suffix.lower() == ".svgz":
            data = gzip.decompress(data)
    except (OSError, EOFError, ValueError):
        return False
    return MARK.encode() in data


def save(fig, path, dpi: int = 110) -> Path:
    """Write ``fig`` to ``path`` (its suffix names the format) through a temporary file and a
    rename, and close it; the file carries :data:`MARK`."""
    import os

    import matplotlib.pyplot as plt

    path = Path(path)
    tmp = path.with_name(f".{path.stem}.tmp{path.suffix}")
    try:
        fig.savefig(tmp, dpi=dpi, **_MARK_KWARGS.get(path.suffix.lower().lstrip("."), {}))
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        tmp.unlink(missing_ok=True)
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
    plt = pyplot()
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
    plt = pyplot()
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


def plot_assessment_spectrum(result, path) -> Path:
    """The site's PSa spectrum with each excited mode's period and PSa marked, and beside each
    mode the freeboard-equivalent PSa of that mode (the PSa at which it alone reaches the crest):
    a marker above its own bar means that mode alone overtops."""
    plt = pyplot()
    d = result.demand
    if d.curve is not None and d.curve[0][-1] >= 2 * result.period_1_s:  # a record's spectrum as Tier 1 computed it (not again)
        T, psa = (np.asarray(v, float) for v in d.curve)
        ext = np.zeros(T.shape, bool)
    else:
        T = np.geomspace(0.05, max(300.0, 2 * result.period_1_s), 400)
        psa, ext = d.psa(T)
    fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    ax.loglog(T[~ext], psa[~ext], "k-", label="site PSa")
    if np.any(ext):
        ax.loglog(T[ext], psa[ext], "k--", label="long-period rule (constant Sd)")
    shown = psa[np.isfinite(psa) & (psa > 0)]
    # the axis spans the spectrum and the modes' PSa; a freeboard-equivalent PSa far outside it (a
    # freeboard of 1e-300 m, or 1e300 m) is drawn at the edge, dashed, its ratio still written
    ylo, yhi = (shown.min() / 30, shown.max() * 30) if shown.size else (1e-3, 1e3)
    labelled = False
    for m in result.modes:
        Tn = m.mode.period_s
        if not m.excited:
            ax.axvline(Tn, color="0.7", lw=0.8, ls=":")
            continue
        ax.axvline(Tn, color="C0", lw=1)
        ax.plot(Tn, m.psa_m_s2, "o", color="C0")
        ax.annotate(f"T{m.mode.number} = {Tn:.3g} s", (Tn, m.psa_m_s2), textcoords="offset points", xytext=(5, 5), fontsize=8)
        fe = m.freeboard_equivalent_psa_m_s2
        if fe:
            at = min(max(fe, ylo), yhi)
            ax.plot([Tn / 1.18, Tn * 1.18], [at, at], color="C3", lw=2.0, ls="-" if at == fe else "--",
                    label=None if labelled else "freeboard-equivalent PSa of each mode")  # fmt: skip
            ax.annotate(f"mode {m.mode.number} alone: {m.psa_m_s2 / fe:.3g} x freeboard", (Tn * 1.18, at), textcoords="offset points",
                        xytext=(3, -3), fontsize=7, color="C3")  # fmt: skip
            labelled = True
    ax.set_ylim(ylo, yhi)
    ax.set_xlabel("period T [s]")
    ax.set_ylabel(f"PSa [m/s2], damping {100 * result.settings.damping:g} %")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"{d.name}: verdict {result.verdict} (modes combined by {result.settings.combination.upper()})")
    return save(fig, path)


def plot_section_wave(result, path) -> Path:
    """Cross-section with still water, crest and the predicted linear wave (mode shapes scaled)."""
    plt = pyplot()
    sec = result.section
    fig, ax = plt.subplots(figsize=(9, 3.8), constrained_layout=True)
    _draw_section(ax, sec, "bed / bank", "--")
    c = result.check
    ax.plot([sec.bed[0, 0]], [c.freeboard_left_m], "v", color="k")
    ax.plot([sec.bed[-1, 0]], [c.freeboard_right_m], "v", color="k", label="crest")
    # an envelope: SRSS of modal contributions along the surface
    x = np.linspace(sec.x_left, sec.x_right, 300)
    env2 = np.zeros_like(x)
    g = result.settings.g
    for m in result.modes:
        if not m.excited:
            continue
        amp = m.psa_m_s2 / g * m.mode.participation_m  # Gamma_n PSa / g
        env2 += (amp * _surface_shape(m.mode, sec, x)) ** 2
    ax.plot(x, np.sqrt(env2), color="C3", lw=1.5, label="linear wave envelope (SRSS)")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(f"verdict {result.verdict}: wave {result.heights.max_m:.2f} m vs freeboard {min(c.freeboard_left_m, c.freeboard_right_m):.2f} m")
    ax.legend(fontsize=8, loc="lower center", ncol=4)
    return save(fig, path)


def _peaks_kept(t, y, bins: int = 5000):
    """``(t, y)`` for a line plot: as given up to ``2 bins`` samples, else each of ``bins`` equal
    runs of samples drawn by its minimum and maximum (in time order), so that every peak the
    figure can show is kept and a history of millions of samples draws in a moment."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    if t.size <= 2 * bins:
        return t, y
    edges = np.linspace(0, t.size, bins + 1).astype(int)
    ilo = np.array([a + np.argmin(y[a:b]) for a, b in zip(edges[:-1], edges[1:])])
    ihi = np.array([a + np.argmax(y[a:b]) for a, b in zip(edges[:-1], edges[1:])])
    first = ilo <= ihi
    idx = np.where(first[:, None], np.stack([ilo, ihi], 1), np.stack([ihi, ilo], 1)).ravel()
    return t[idx], y[idx]


def plot_time_history(result, path) -> Path:
    """Linear shoreline elevation time histories with the freeboard lines."""
    plt = pyplot()
    th = result.time_history
    c = result.check
    fig, ax = plt.subplots(figsize=(9, 3.5), constrained_layout=True)
    ax.plot(*_peaks_kept(th.time_s, th.eta_left_m), lw=0.9, label="left shoreline")
    ax.plot(*_peaks_kept(th.time_s, th.eta_right_m), lw=0.9, label="right shoreline")
    ax.axhline(c.freeboard_left_m, color="C3", lw=1, ls="--", label="freeboard")
    ax.axhline(-c.freeboard_left_m, color="0.6", lw=0.6, ls=":")
    ax.axvline(result.record.duration, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("t [s] (dotted: end of the record)")
    ax.set_ylabel("elevation [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")  # "best" searches every point: slow (and warned) on a long history
    ax.set_title("Tier 1 linear modal time history")
    return save(fig, path)


def plot_suite_spectra(suite, path) -> Path:
    """Every record's PSa spectrum of a suite at the sloshing damping, their geometric mean, and
    the modes' periods."""
    plt = pyplot()
    r0 = suite.first
    T = np.geomspace(0.05, max(300.0, 2 * r0.period_1_s), 300)
    fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    curves = []
    for lab, r in zip(suite.labels, suite.records):
        psa, _ = r.demand.psa(T)
        curves.append(psa)
        ax.loglog(T, psa, lw=0.8, alpha=0.7, label=Path(lab).name)
    ok = np.all(np.array(curves) > 0, axis=0)
    gm = np.exp(np.mean(np.log(np.where(np.array(curves) > 0, np.array(curves), 1.0)), axis=0))
    ax.loglog(T[ok], gm[ok], "k-", lw=2, label="geometric mean")
    for m in r0.modes:
        ax.axvline(m.mode.period_s, color="C3" if m.excited else "0.7", lw=1, ls="-" if m.excited else ":")
    ax.set_xlabel("period T [s]")
    ax.set_ylabel(f"PSa [m/s2], damping {100 * r0.settings.damping:g} %")
    ax.set_title(f"{len(suite.records)} records; the modes' periods in red")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def plot_section_dimensions(section, azimuth_deg: float, path) -> Path:
    """The section as the config gives it, with its dimensions: surface width, depth, bed width and
    bank slopes (a trapezoid), the freeboard on each side and where each bank lies (``x > 0``
    points along the section azimuth); a surveyed profile shows its points."""
    plt = pyplot()
    sec = section
    fig, ax = plt.subplots(figsize=(9, 3.8), constrained_layout=True)
    _draw_section(ax, sec, "bed / bank" if sec.kind == "trapezoid" else f"surveyed bed ({sec.bed.shape[0]} points)")
    if sec.kind != "trapezoid":
        ax.plot(sec.bed[:, 0], sec.bed[:, 1], ".", color="#6b4f2a", ms=3)
    h, xl, xr = sec.depth, sec.x_left, sec.x_right
    zb = float(sec.bed[:, 1].min())
    arrow = dict(arrowstyle="<->", color="k", lw=0.8)
    ax.annotate("", (xl, 0.12 * h), (xr, 0.12 * h), arrowprops=arrow)
    ax.text(0.5 * (xl + xr), 0.16 * h, f"surface width W = {sec.surface_width:.3g} m", ha="center", va="bottom", fontsize=8)
    xd = 0.0 if sec.kind == "trapezoid" else float(sec.bed[np.argmin(sec.bed[:, 1]), 0])
    ax.annotate("", (xd, 0), (xd, zb), arrowprops=arrow)
    ax.text(xd, 0.5 * zb, f" depth h = {h:.3g} m", ha="left", va="center", fontsize=8)
    if sec.kind == "trapezoid":
        L = sec.bottom_width
        ax.annotate("", (-0.5 * L, zb + 0.1 * h), (0.5 * L, zb + 0.1 * h), arrowprops=arrow)
        ax.text(0.25 * L, zb + 0.12 * h, f"bed width L = {L:.3g} m", ha="center", va="bottom", fontsize=8)
        inward = 0.06 * sec.surface_width
        for th, x, ha in ((sec.theta_left_deg, 0.5 * (xl - 0.5 * L) + inward, "left"), (sec.theta_right_deg, 0.5 * (xr + 0.5 * L) - inward, "right")):
            ax.text(x, 0.5 * zb, f"bank 1:{np.tan(np.radians(th)):.3g}\n({th:.1f} deg from vertical)", ha=ha, va="center", fontsize=7,
                    color="#6b4f2a")  # fmt: skip
    for x, fb, ha in ((float(sec.bed[0, 0]), sec.freeboard_left, "left"), (float(sec.bed[-1, 0]), sec.freeboard_right, "right")):
        if np.isfinite(fb):
            ax.plot([x], [fb], "v", color="k")
            ax.text(x, fb, f" f = {fb:.3g} m ", ha=ha, va="bottom", fontsize=8)
    ax.set_xlabel(f"x [m]  (left bank: x < 0, toward azimuth {(azimuth_deg + 180) % 360:g} deg;  right bank: x > 0, toward {azimuth_deg % 360:g} deg)")
    ax.set_ylabel("z [m] (still water z = 0)")
    ax.set_title("Section as assessed (dimensions)")
    ax.set_ylim(zb - 0.08 * h, 1.25 * max([0.2 * h] + [f for f in (sec.freeboard_left, sec.freeboard_right) if np.isfinite(f)]))
    ax.margins(x=0.04)
    return save(fig, path)
