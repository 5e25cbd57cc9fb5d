"""Matplotlib figures of result objects (Agg backend, files only)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_modes(result, path: str | Path) -> Path:
    """Cross-section with still water and the free-surface shapes of the modes."""
    plt = _plt()
    sec = result.section
    fig, ax = plt.subplots(figsize=(8, 4), constrained_layout=True)
    bed = sec.bed
    wet = sec.wet_polygon()
    ax.fill(wet[:, 0], wet[:, 1], color="#cfe3f5", lw=0)
    ax.plot(bed[:, 0], bed[:, 1], color="#6b4f2a", lw=2, label="bed")
    ax.axhline(0, color="#2b6cb0", lw=0.8)
    amp = 0.15 * sec.depth
    for m in result.modes:
        if m.surface_x_m is not None:
            x, s = m.surface_x_m, m.surface_shape
        else:
            x = np.linspace(sec.x_left, sec.x_right, 200)
            xi = (x - sec.x_left) / sec.surface_width
            s = -np.cos(m.number * np.pi * xi)
        ax.plot(x, amp * s, lw=1.5, label=f"mode {m.number}: T = {m.period_s:.3g} s")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(f"Sloshing modes ({result.method}); shapes not to scale")
    ax.legend(fontsize=8, loc="lower right")
    ax.set_aspect("auto")
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
