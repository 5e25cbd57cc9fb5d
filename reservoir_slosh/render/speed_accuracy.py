"""Speed against accuracy charts (the validation report's, and benchmarks/speed_accuracy_peer.py's
with a peer code beside ours): one case per chart, one line per method over its resolutions, the
Pareto front marked."""

from __future__ import annotations

from pathlib import Path

from .plots import pyplot, save

#: the smallest error drawn [%] (a log axis has no zero: the table's exact lookup is drawn here)
ERROR_FLOOR_PCT = 1e-4
#: each method's colour, the same in every chart (others take the next free colours)
COLOURS = {"equivalent tank": "C0", "table": "C1", "exact FE": "C2", "SPH default": "C3", "SPH paper scheme": "C4", "shallow water": "C5",
           "linear modal history (inviscid)": "C0"}  # fmt: skip


def pareto(points: list[tuple[float, float]]) -> list[int]:
    """Indices of the points (wall time, error) that no other point beats on both (ties
    kept), in order of wall time: the front of the fastest method for each accuracy."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], float("inf")
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def _short(resolution: str) -> str:
    """A point's label on the chart: its resolution without the unit words."""
    return resolution.replace("resolution ", "r").replace("/depth", "").replace(" cells", "c")


def chart(rows: list[dict], err_key: str, ylabel: str, title: str, path: Path, cases: tuple[str, ...], log_y: bool = True) -> Path:
    """``rows`` of ``cases`` (those of other cases and failed runs are left out) as one line per
    ``family`` over its resolutions (each point labelled with its resolution), the error
    ``|row[err_key]|`` [%] against the wall time [s] on log axes (``log_y`` false: a linear
    error axis, where zero is a value), the Pareto front over every point as a dashed step
    line, into ``path``."""
    plt = pyplot()

    use = [r for r in rows if r.get("case") in cases and not r.get("failed") and r.get("wall_time_s") and r.get(err_key) is not None]
    families = list(dict.fromkeys(r["family"] for r in use))
    spare = iter(f"C{k}" for k in range(6, 10))
    colour = {f: COLOURS.get(f) or next(spare, "k") for f in families}
    fig, ax = plt.subplots(figsize=(10, 5.4))
    pts = []
    for fam in families:
        fr = sorted((r for r in use if r["family"] == fam), key=lambda r: r["wall_time_s"])
        t = [r["wall_time_s"] for r in fr]
        e = [max(abs(r[err_key]), ERROR_FLOOR_PCT) if log_y else abs(r[err_key]) for r in fr]
        draw = ax.loglog if log_y else ax.semilogx
        draw(t, e, "o-" if len(fr) > 1 else "o", color=colour[fam], ms=6, lw=1.4, label=fam)
        for r, ti, ei in zip(fr, t, e):
            pts.append((ti, ei))
            if r.get("resolution"):
                ax.annotate(_short(r["resolution"]), (ti, ei), fontsize=7, xytext=(3, 4), textcoords="offset points", color=colour[fam])
    front = [pts[i] for i in pareto(pts)]
    if front:
        xs = [p[0] for p in front]
        ys = [p[1] for p in front]
        ax.step(xs + [ax.get_xlim()[1]], ys + [ys[-1]], where="post", ls="--", color="0.35", lw=1.0, label="Pareto front")
        ax.plot(xs, ys, "o", mfc="none", mec="k", ms=10, mew=1.0)
    ax.set_xlabel("wall time [s]")
    floored = log_y and any(abs(r[err_key]) < ERROR_FLOOR_PCT for r in use)
    ax.set_ylabel(ylabel + (f" (below {ERROR_FLOOR_PCT:g} drawn at it)" if floored else ""))
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False)
    fig.subplots_adjust(left=0.08, right=0.66, top=0.9, bottom=0.11)  # the legend right of the axes
    return save(fig, Path(path))
