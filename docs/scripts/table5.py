"""Regenerate docs/table5.md and docs/figures/table5.png: the paper's Table 5 sections.

Ono, Ogata & Scawthorn (2008), Table 5: first-mode omega [rad/s] from their SPH for
L = 60 m, h = 10, 20, 30 m, theta = 0..60 deg. We add the equivalent-tank formula
(their eqs. 18-20) and our exact linear modes (FE), with percent differences.

    python docs/scripts/table5.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from reservoir_slosh.geometry import Section
from reservoir_slosh.rom.modes import natural_modes

from reservoir_slosh.validation.cases import PAPER_TABLE5 as PAPER_SPH  # one source for the paper's values
DEPTHS = (10.0, 20.0, 30.0)
L = 60.0
HERE = Path(__file__).resolve().parent.parent


def compute():
    rows = []
    for th, sph in PAPER_SPH.items():
        for h, w_sph in zip(DEPTHS, sph):
            r = natural_modes(Section.trapezoid(L, h, th), "exact", 1)
            w_ex = r.omega_rad_s[0]
            w_eq = r.equivalent_omega_rad_s[0]
            rows.append((th, h, w_eq, w_ex, w_sph))
    return rows


def main():
    rows = compute()
    lines = [
        "# The paper's Table 5: sloping-wall tanks, first sloshing mode",
        "",
        "Ono, Ogata & Scawthorn (2008), Table 5, L = 60 m. `omega'` is the equivalent-tank",
        "formula (eqs. 18-20), `omega exact` our linear potential-theory FE solution (converged to",
        "better than 0.05 %), `omega SPH (paper)` the paper's SPH. Differences are relative to exact.",
        "Regenerate with `python docs/scripts/table5.py`.",
        "",
        "| theta [deg] | h [m] | omega' formula [rad/s] | omega exact [rad/s] | omega SPH (paper) [rad/s] | formula vs exact [%] | paper SPH vs exact [%] |",
        "|---|---|---|---|---|---|---|",
    ]
    for th, h, weq, wex, wsph in rows:
        lines.append(
            f"| {th} | {h:g} | {weq:.4f} | {wex:.4f} | {wsph:.3f} | {100 * (weq / wex - 1):+.2f} | {100 * (wsph / wex - 1):+.2f} |"
        )
    ferr = np.array([100 * (r[2] / r[3] - 1) for r in rows])
    serr = np.array([100 * (r[4] / r[3] - 1) for r in rows])
    lines += [
        "",
        f"Formula vs exact: max {np.abs(ferr).max():.2f} %, mean |error| {np.abs(ferr).mean():.2f} %. "
        f"Paper's SPH vs exact: max {np.abs(serr).max():.2f} %, mean |error| {np.abs(serr).mean():.2f} %.",
        "",
        "![Table 5 sections](figures/table5.png)",
        "",
    ]
    (HERE / "table5.md").write_text("\n".join(lines))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(1, 3, figsize=(12, 4), sharey=True, constrained_layout=True)
    thf = np.linspace(0, 70, 71)
    for ax, h in zip(axs, DEPTHS):
        ex = [natural_modes(Section.trapezoid(L, h, t), "table", 1).omega_rad_s[0] for t in thf]
        eq = [natural_modes(Section.trapezoid(L, h, t), "equivalent", 1).omega_rad_s[0] for t in thf]
        sel = [r for r in rows if r[1] == h]
        ax.plot(thf, ex, "k-", label="exact linear (this tool)")
        ax.plot(thf, eq, "b--", label="equivalent tank (eq. 18-20)")
        ax.plot([r[0] for r in sel], [r[4] for r in sel], "ro", label="paper SPH (Table 5)")
        ax.set_title(f"L = 60 m, h = {h:g} m")
        ax.set_xlabel("theta [deg from vertical]")
        ax.grid(alpha=0.3)
    axs[0].set_ylabel("omega_1 [rad/s]")
    axs[0].legend(fontsize=8)
    fig.savefig(HERE / "figures" / "table5.png", dpi=110)


if __name__ == "__main__":
    main()
