"""Plots of a screening run: utilisation distribution, period vs utilisation, map."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .plots import save

COLOURS = {"PASS": "#2f855a", "MARGINAL": "#d69e2e", "EXCEEDS": "#c53030"}


def plot_screening(result, out: Path) -> list[Path]:
    """The plots of a :class:`~reservoir_slosh.batch.runner.ScreenResult` into ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    res, settings = result.columns, result.settings
    out = Path(out)
    if not res.get("id"):
        return []
    ut = np.array([np.nan if v is None else v for v in res["utilisation"]], float)
    T = np.array([np.nan if v is None else v for v in res["period_s"]], float)
    verd = np.array(res["verdict"])
    paths = []
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    finite = np.isfinite(ut) & (ut > 0)
    bins = np.geomspace(max(np.nanmin(ut[finite]), 1e-3), max(np.nanmax(ut[finite]), 1.5), 50) if finite.any() else 10
    ax.hist(ut[finite], bins=bins, color="0.5")
    ax.set_xscale("log")
    ax.axvline(settings.marginal, color=COLOURS["MARGINAL"], label=f"MARGINAL ({settings.marginal:g})")
    ax.axvline(1.0, color=COLOURS["EXCEEDS"], label="EXCEEDS (1)")
    ax.set_xlabel("utilisation = wave height / freeboard")
    ax.set_ylabel("ponds")
    ax.legend()
    paths.append(save(fig, out / "utilisation_hist.png"))

    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    common, band = result.common_spectrum, result.common_peak_band_s
    ax.axvspan(band[0], band[1], color="#bee3f8", alpha=0.6, label=f"peak band of {common}")
    for v, c in COLOURS.items():
        s = verd == v
        ax.scatter(T[s], ut[s], s=6, color=c, label=v, alpha=0.7)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("first-mode period [s]")
    ax.set_ylabel("utilisation")
    ax.legend(fontsize=8)
    paths.append(save(fig, out / "period_vs_utilisation.png"))

    lat = np.array([np.nan if v is None else v for v in res["lat"]], float)
    lon = np.array([np.nan if v is None else v for v in res["lon"]], float)
    if np.isfinite(lat).any():
        fig, ax = plt.subplots(figsize=(6, 6), constrained_layout=True)
        for v, c in COLOURS.items():
            s = (verd == v) & np.isfinite(lat)
            ax.scatter(lon[s], lat[s], s=6, color=c, label=v)
        ax.set_xlabel("longitude [deg]")
        ax.set_ylabel("latitude [deg]")
        ax.set_aspect(1.0 / np.cos(np.radians(np.nanmean(lat))))
        ax.legend(fontsize=8)
        paths.append(save(fig, out / "map.png"))
    return paths
