"""Run-folder outputs of ``assess --out``: result.json, plots and a self-contained report.html."""

from __future__ import annotations

import base64
import html
from pathlib import Path

from .jsonout import dumps


def write_outputs(result: dict, cfg: dict, folder: Path, config_file: Path) -> Path:
    """Write result.json, the plots and report.html into ``folder`` (a staging folder of
    :class:`~reservoir_slosh.runfolder.RunFolder`, published by the caller)."""
    from .. import api
    from . import plots

    tmp = Path(folder)
    pub = api.public(result)
    (tmp / "result.json").write_text(dumps(pub), encoding="utf-8")
    (tmp / "config.resolved.json").write_text(dumps(cfg), encoding="utf-8")
    figs = {
        "spectrum.png": plots.plot_assessment_spectrum(result, tmp / "spectrum.png"),
        "section.png": plots.plot_section_wave(result, tmp / "section.png"),
    }
    if "_time_history" in result:
        figs["time_history.png"] = plots.plot_time_history(result, tmp / "time_history.png")
    (tmp / "report.html").write_text(_html(pub, cfg, figs, config_file), encoding="utf-8")
    return tmp


def _img(path: Path) -> str:
    data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
    return f'<img alt="{html.escape(Path(path).name)}" src="data:image/png;base64,{data}">'


def _table(rows, head) -> str:
    h = "".join(f"<th>{html.escape(str(c))}</th>" for c in head)
    b = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><thead><tr>{h}</tr></thead><tbody>{b}</tbody></table>"


def _html(r: dict, cfg: dict, figs: dict, config_file: Path) -> str:
    from .. import __version__

    e = html.escape
    sec = r["section"]
    modes = _table(
        [
            (
                m["number"],
                f"{m['period_s']:.3f}",
                m["symmetry"],
                f"{m['wave_height_factor_right_m']:.3f}",
                f"{m['sa_m_s2']:.4g}" + (" (long-period rule)" if m["long_period_rule"] else ""),
                f"{m['wave_height_left_m']:.3f} / {m['wave_height_right_m']:.3f}",
            )
            for m in r["modes"]
        ],
        ["mode", "period [s]", "symmetry", "wave-height factor F [m]", "Sa [m/s2]", "height left / right [m]"],
    )
    fbt = _table(
        [
            (s, f"{r['wave_height_m'][s]:.3f}", f"{r['freeboard_m'][s]:.3f}", f"{r['utilisation'][s]:.2f}", f"{r['margin_m'][s]:+.3f}")
            for s in ("left", "right")
        ],
        ["shoreline", "wave height [m]", "freeboard [m]", "utilisation", "margin [m]"],
    )
    mc = r["method_comparison"]
    comp = _table(
        [
            ("first-mode period [s]", f"{mc['period_1_s']:.3f}", f"{mc['equivalent_period_1_s']:.3f}"),
            ("Sa at T1 [m/s2]", f"{mc['sa_1_m_s2']:.4g}", f"{mc['equivalent_sa_1_m_s2']:.4g}"),
            ("wave height [m]", f"{r['wave_height_m']['max']:.3f}", f"{mc['equivalent_wave_height_m']:.3f}"),
            ("verdict", r["verdict"], mc["equivalent_verdict"]),
        ],
        ["", f"{mc['mode_method']} (used)", "equivalent tank (Ono et al. 2008)"],
    )
    warn = "".join(f"<li>{e(w)}</li>" for w in r["warnings"]) or "<li>none</li>"
    t2 = ("<p><b>Tier 2 recommended:</b> " + e("; ".join(r["tier2_reasons"])) + "</p>") if r["tier2_recommended"] else ""
    refs = "".join(f"<li>{e(x)}</li>" for x in r["references"])
    gm = r["ground_motion"]
    gm_txt = gm["spectrum"]["name"] if gm["kind"] == "spectrum" else f"record {gm['record']['source']}, PGA {gm['record']['pga_m_s2']:.3g} m/s2"
    colour = {"PASS": "#2f855a", "MARGINAL": "#b7791f", "EXCEEDS": "#c53030"}.get(r["verdict"], "#333")
    imgs = "".join(f"<figure>{_img(p)}<figcaption>{e(n)}</figcaption></figure>" for n, p in figs.items())
    return f"""<!doctype html><html><head><meta charset="utf-8"><title>Sloshing assessment: {e(r['name'])}</title>
<style>body{{font-family:sans-serif;max-width:1000px;margin:2em auto;color:#222}}table{{border-collapse:collapse;margin:1em 0}}
td,th{{border:1px solid #bbb;padding:4px 8px;text-align:right}}th{{background:#eee}}img{{max-width:100%}}
.verdict{{font-size:1.6em;color:{colour};font-weight:bold}}pre{{background:#f6f6f6;padding:1em;overflow:auto}}</style></head><body>
<h1>Earthquake sloshing assessment (Tier 1): {e(r['name'] or 'reservoir')}</h1>
<p class="verdict">{e(r['verdict'])} &mdash; utilisation {r['utilisation']['max']:.2f}</p>{t2}
<p>Section: {e(sec['kind'])}, surface width {sec['surface_width_m']:.4g} m, depth {sec['depth_m']:.4g} m.
Ground motion: {e(gm_txt)}. Damping {100 * r['damping']:g} % of critical; modes by the <i>{e(r['mode_method'])}</i> method, combined by {e(r['combination'].upper())}.</p>
<h2>Modes and spectral accelerations</h2>{modes}
<h2>Freeboard check</h2>{fbt}
<h2>Exact modes vs the equivalent tank</h2>{comp}
<h2>Warnings</h2><ul>{warn}</ul>
<h2>Figures</h2>{imgs}
<h2>Method</h2><p>Natural modes of the cross-section from linear potential theory (finite elements, or the
equivalent rectangular tank of Ono, Ogata &amp; Scawthorn 2008 for comparison). Peak shoreline elevation of mode n:
|F_n| Sa(T_n)/g with the shoreline wave-height factor F_n = Gamma_n psi_n(x_s); utilisation = wave height / freeboard;
MARGINAL from {r['marginal_utilisation']:g}. Linear theory; see the nonlinearity indicators in result.json.</p>
<h2>Inputs</h2><p>Config: {e(str(config_file))}</p><pre>{e(dumps(cfg))}</pre>
<h2>References</h2><ul>{refs}</ul>
<p><small>reservoir-slosh {e(__version__)}</small></p></body></html>"""
