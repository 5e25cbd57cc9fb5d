"""Plots of a screening run: utilisation distribution, period vs utilisation, map."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..tier2.model_choice import MODEL_NAMES
from .plots import pyplot, save

COLOURS = {"PASS": "#2f855a", "MARGINAL": "#d69e2e", "EXCEEDS": "#c53030"}


def _plain_log_ticks(axis) -> None:
    """A log axis labelled with plain numbers (0.4, 1, 2, 10) instead of 4 x 10^-1: matplotlib's
    default choice of which ticks carry a label, each written as its value."""
    from matplotlib.ticker import LogFormatterSciNotation

    class Plain(LogFormatterSciNotation):
        def __call__(self, x, pos=None):
            return f"{x:g}" if super().__call__(x, pos) else ""

    axis.set_major_formatter(Plain(10.0))
    axis.set_minor_formatter(Plain(10.0, labelOnlyBase=False))


def labels_apart(points, width: float = 0.09, height: float = 0.035) -> list[int]:
    """Which of ``points`` (n, 2: axes fractions, in order of importance) get a label: each in turn
    unless its label (``width`` x ``height`` of the axes, right of and above the point) would
    overlap one already placed. On an inventory of thousands the worst ponds crowd one corner and
    their ids, all written, were one illegible clump; the points are all drawn either way."""
    placed: list = []
    keep = []
    for j, (x, y) in enumerate(np.asarray(points, float).reshape(-1, 2)):
        if all(abs(x - a) >= width or abs(y - b) >= height for a, b in placed):
            placed.append((x, y))
            keep.append(j)
    return keep


def plot_screening(result, out: Path) -> list[Path]:
    """The plots of a :class:`~reservoir_slosh.batch.runner.ScreenResult` into ``out``."""
    plt = pyplot()

    res, settings = result.columns, result.settings
    out = Path(out)
    if not res.get("id"):
        return []
    ut = np.array([np.nan if v is None else v for v in res["utilisation"]], float)
    T = np.array([np.nan if v is None else v for v in res["period_s"]], float)
    verd = np.array(res["verdict"])
    paths = []
    finite = np.isfinite(ut) & (ut > 0)
    no_freeboard = np.isposinf(ut)  # freeboard 0: any wave reaches the crest
    top = 1.5 * max(np.nanmax(ut[finite]) if finite.any() else 1.0, 1.5)  # where the infinite utilisations are drawn
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    lo = max(np.nanmin(ut[finite]), 1e-3) if finite.any() else 1e-2
    ax.hist(np.minimum(ut[finite | no_freeboard], top), bins=np.geomspace(min(lo, 0.5), top * 1.01, 50), color="0.5")
    ax.set_xscale("log")
    ax.yaxis.get_major_locator().set_params(integer=True)  # counts of ponds
    ax.axvline(settings.marginal, color=COLOURS["MARGINAL"], label=f"MARGINAL ({settings.marginal:g})")
    ax.axvline(1.0, color=COLOURS["EXCEEDS"], label="EXCEEDS (1)")
    if no_freeboard.any():
        ax.axvline(top, color="k", ls=":", label=f"no freeboard (utilisation inf): {int(no_freeboard.sum())}")
    ax.set_xlabel("utilisation = wave height / freeboard")
    ax.set_ylabel("ponds (count)")
    _plain_log_ticks(ax.xaxis)
    ax.legend()
    paths.append(save(fig, out / "utilisation_hist.png"))

    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    common, band = result.common_spectrum, result.common_peak_band_s
    ax.axvspan(band[0], band[1], color="#bee3f8", alpha=0.6, label=f"peak band of {common}")
    for v, c in COLOURS.items():
        s = (verd == v) & finite
        ax.scatter(T[s], ut[s], s=6, color=c, label=v, alpha=0.7)
        s = (verd == v) & no_freeboard
        if s.any():
            ax.scatter(T[s], np.full(int(s.sum()), top), s=18, marker="^", color=c, label=f"{v}, no freeboard (drawn at the top)")
    ax.axhline(settings.marginal, color=COLOURS["MARGINAL"], lw=0.8, ls="--", label=f"MARGINAL from {settings.marginal:g}")
    ax.axhline(1.0, color=COLOURS["EXCEEDS"], lw=0.8, ls="--", label="EXCEEDS above 1")
    pos = {pid: k for k, pid in enumerate(res["id"])}
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(min(lo, 0.5) / 1.2, top * 1.3)
    ranked = [k for k in (pos.get(w["id"]) for w in result.worst) if k is not None and np.isfinite(T[k])]  # the ranked ponds, worst first
    ax.autoscale_view()
    xy = np.column_stack([T[ranked], np.minimum(ut[ranked], top)])
    at = ax.transAxes.inverted().transform(ax.transData.transform(xy)) if ranked else []
    for j in labels_apart(at):
        ax.annotate(str(res["id"][ranked[j]]), tuple(xy[j]), fontsize=6, xytext=(3, 2), textcoords="offset points")
    ax.set_xlabel("first-mode period [s]")
    ax.set_ylabel("utilisation")
    _plain_log_ticks(ax.xaxis)
    _plain_log_ticks(ax.yaxis)
    # the legend right of the axes: inside it hid ponds (the highest utilisations at long periods sit
    # in its corner), and its best place is searched point by point over a whole inventory
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    paths.append(save(fig, out / "period_vs_utilisation.png"))

    lat = np.array([np.nan if v is None else v for v in res["lat"]], float)
    lon = np.array([np.nan if v is None else v for v in res["lon"]], float)
    if np.isfinite(lat).any():
        fig, ax = plt.subplots(figsize=(6, 6), constrained_layout=True)
        for v, c in COLOURS.items():
            s = (verd == v) & np.isfinite(lat)
            ax.scatter(lon[s], lat[s], s=6, color=c, label=v)
        for w in result.worst:
            k = pos.get(w["id"])
            if k is not None and np.isfinite(lat[k]):
                ax.annotate(str(w["id"]), (lon[k], lat[k]), fontsize=6, xytext=(3, 2), textcoords="offset points")
        ax.set_xlabel("longitude [deg]")
        ax.set_ylabel("latitude [deg]")
        ax.set_aspect(1.0 / np.cos(np.radians(np.nanmean(lat))))
        ax.legend(fontsize=8)
        paths.append(save(fig, out / "map.png"))
    t2 = np.array([np.nan if v is None else v for v in res.get("tier2_verdict", [None] * len(ut))], dtype=object)
    ran = np.array([v is not None and v == v for v in t2])
    if ran.any() and result.tier2_utilisation:
        u2 = np.array([result.tier2_utilisation.get(pid, np.nan) for pid in res["id"]], float)
        fig, ax = plt.subplots(figsize=(6, 5.5), constrained_layout=True)
        sel = np.isfinite(u2) & np.isfinite(ut)
        for v, c in COLOURS.items():
            s_ = sel & (np.array(res["final_verdict"]) == v)
            ax.scatter(ut[s_], u2[s_], s=18, color=c, label=f"Tier 2 {v}", zorder=3)
        lim = [0.0, 1.1 * max(1.2, np.nanmax(ut[sel]), np.nanmax(u2[sel]))]
        ax.plot(lim, lim, color="0.5", lw=0.8, ls="--", label="the tiers agree")
        ax.axvline(1.0, color=COLOURS["EXCEEDS"], lw=0.8, ls=":")
        ax.axhline(1.0, color=COLOURS["EXCEEDS"], lw=0.8, ls=":")
        for k in np.flatnonzero(sel):
            ax.annotate(str(res["id"][k]), (ut[k], u2[k]), fontsize=6, xytext=(3, 2), textcoords="offset points")
        ax.set_xlim(lim)
        ax.set_ylim(lim)
        ax.set_xlabel("Tier 1 utilisation (linear wave / freeboard, site spectrum)")
        models = sorted({str(m) for m in np.asarray(res.get("tier2_model", [None] * len(ut)), dtype=object)[sel] if m})
        by = f", by {' or '.join(MODEL_NAMES.get(m, m) for m in models)}" if models else ""
        ax.set_ylabel(f"Tier 2 utilisation (run-up / freeboard, record{by})")
        ax.set_title("escalated ponds: where the tiers disagree", fontsize=10)
        ax.legend(fontsize=8)
        paths.append(save(fig, out / "tier1_vs_tier2.png"))
    return paths
