"""The assessment report: ``tier1.json``, the Tier 1 figures and one self-contained
``report.html`` for Tier 1 alone or Tier 1 and Tier 2 (figures embedded, the run's date, tool
version and config hash, every number the verdict rests on)."""

from __future__ import annotations

import base64
import html
from pathlib import Path

from ..jsonio import dumps
from ..runfolder import TIER1_RESULT, write_text_atomic
from ..tier2.model_choice import MODEL_NAMES
from . import checkdoc as cd
from . import plots

#: the verdicts' colours in the reports
VERDICT_COLOURS = {"PASS": "#2f855a", "MARGINAL": "#b7791f", "EXCEEDS": "#c53030"}


def verdict_colour(verdict: str) -> str:
    return VERDICT_COLOURS.get(verdict, "#333")


#: figure captions (a file name is no caption)
CAPTIONS = {
    "dimensions.png": "The section as assessed, with its dimensions and the banks' sides.",
    "spectrum.png": "The site's pseudo-spectral acceleration at the sloshing damping, with the modes' periods.",
    "section.png": "The linear wave envelope (SRSS of the modes) over the section, against the crests.",
    "time_history.png": "Linear shoreline elevations under the record (the modes summed in time), with the freeboard.",
    "runup.png": "Tier 2: run-up on each bank against the freeboard, with Tier 1's linear modal history (and the shallow-water model's, beside SPH).",
    "snapshots.png": "Tier 2: the section at the peak run-up on each bank.",
    "spectra.png": "Every record's spectrum, their combination by the suite's rule.",
}


def write_tier1(result, cfg: dict, folder: Path) -> dict:
    """``tier1.json``, ``config.resolved.json`` and the Tier 1 figures into ``folder``; returns
    the figures written (name -> path)."""
    folder = Path(folder)
    (folder / TIER1_RESULT).write_text(dumps(result), encoding="utf-8")
    (folder / "config.resolved.json").write_text(dumps(cfg), encoding="utf-8")
    figs = {
        "dimensions.png": plots.plot_section_dimensions(result.section, float(cfg["reservoir"].get("azimuth_deg") or 0.0), folder / "dimensions.png"),
        "spectrum.png": plots.plot_assessment_spectrum(result, folder / "spectrum.png"),
        "section.png": plots.plot_section_wave(result, folder / "section.png"),
    }
    if result.time_history is not None:
        figs["time_history.png"] = plots.plot_time_history(result, folder / "time_history.png")
    return figs


def write_report(folder: Path, tier1, cfg: dict, config_file: Path, tier2=None) -> Path:
    """Everything of an assessment into ``folder`` (a staging folder of
    :class:`~reservoir_slosh.runfolder.RunFolder`, published by the caller): the Tier 1 outputs
    and ``report.html``; with ``tier2`` (its figures already in ``folder``) the report adds the
    Tier 2 run."""
    folder = Path(folder)
    figs = write_tier1(tier1, cfg, folder)
    t2figs = {n: folder / n for n in ("runup.png", "snapshots.png") if (folder / n).is_file()} if tier2 is not None else {}
    (folder / "report.html").write_text(_html(tier1, cfg, figs, config_file, tier2, t2figs), encoding="utf-8")
    return folder / "report.html"


def write_suite_report(folder: Path, suite, cfg: dict, config_file: Path, tier2=None) -> Path:
    """A record suite's Tier 1 into ``folder``: ``tier1.json``, ``config.resolved.json``,
    ``spectra.png`` (every record's spectrum) and ``report.html`` (the per-record table and the
    suite's verdict by its rule); with ``tier2`` (batch.suite_tier2.SuiteTier2Result) the
    records' Tier 2 runs and the suite's Tier 2 answer above it."""
    folder = Path(folder)
    e = html.escape
    write_text_atomic(folder / TIER1_RESULT, dumps(suite))  # atomic: a suite's Tier 2 folder is written in place
    write_text_atomic(folder / "config.resolved.json", dumps(cfg))
    fig = plots.plot_suite_spectra(suite, folder / "spectra.png")
    c = suite.check
    rows = [(Path(lab).name, f"{r.record.pga:.3g}", f"{r.modes[0].psa_m_s2:.4g}", f"{r.heights.left_m:.3f}", f"{r.heights.right_m:.3f}",
             f"{r.check.utilisation:.2f}", r.verdict) for lab, r in zip(suite.labels, suite.records)]  # fmt: skip
    rows.append((f"suite: {suite.statistic} of {len(suite.records)}", "", "", f"{suite.height_left_m:.3f}", f"{suite.height_right_m:.3f}",
                 f"{c.utilisation:.2f}", c.verdict))  # fmt: skip
    t = _table(rows, ["record", "PGA [m/s2]", "PSa at T1 [m/s2]", "height left [m]", "height right [m]", "utilisation", "verdict"])
    colour = verdict_colour(c.verdict)
    body = f"""<h1>{e(suite.name or 'reservoir')}: Tier 1 over a record suite</h1>
<p class="verdict" style="color:{colour}">{e(c.verdict)} &mdash; utilisation {c.utilisation:.2f} ({e(suite.statistic)} of
{len(suite.records)} records by rule {e(suite.rule)}: {e(suite.source)})</p>
<p>First-mode period {suite.first.period_1_s:.3f} s; damping {100 * suite.first.settings.damping:g} %; the log dispersion of the
records' heights {suite.dispersion_left:.2f} (left), {suite.dispersion_right:.2f} (right); freeboard {c.freeboard_left_m:.3f} /
{c.freeboard_right_m:.3f} m; MARGINAL from {c.marginal_utilisation:g}.</p>{t}{_scaling_html(suite)}{_figures({"spectra.png": fig})}"""
    if tier2 is not None:
        body = _suite_tier2_html(tier2) + body
    return write_text_atomic(folder / "report.html", _page(f"Sloshing assessment: {suite.name or 'suite'}", body))


def _scaling_html(suite) -> str:
    """The records' scale factors to the target spectrum (motion.scaling), where the suite was scaled."""
    sc = suite.scaling
    if sc is None:
        return ""
    e = html.escape
    rows = [(Path(lab).name, f"{f:.4g}", f"{F:.4g}") for lab, f, F in zip(suite.labels, sc.fit, sc.factors)]
    return (f"<h3>Scaling to the target spectrum</h3><p>Target {e(sc.target)} at {100 * sc.damping:g} % damping over "
            f"{sc.periods_s[0]:.3g}-{sc.periods_s[1]:.3g} s: each record's log least-squares factor, then the suite's factor "
            f"{sc.suite_factor:.4g} so that the mean spectrum is at least 90 % of the target (smallest ratio now "
            f"{sc.mean_over_target_min:.3f}).</p>" + _table(rows, ["record", "fit factor", "applied factor"]))


def _suite_tier2_html(t) -> str:
    """The Tier 2 runs of a suite and their combination."""
    e = html.escape
    colour = verdict_colour(t.verdict)
    rows = []
    for r in t.runs:
        o = r.outcome
        if o.status == "complete":
            rows.append((Path(r.label).name, f"{o.runup_m_by_side['left']:.3f}", f"{o.runup_m_by_side['right']:.3f}",
                         "" if o.runup_uncertainty_m is None else f"{o.runup_uncertainty_m:.3f}", f"{o.utilisation:.2f}",
                         f"{o.overflow_m3_per_m:.4g}", o.verdict, o.tier_discrepancy or "", f"{o.wall_time_s or 0:.0f}" if r.ran else "(complete before)",
                         r.folder))  # fmt: skip
        else:
            rows.append((Path(r.label).name, "", "", "", "", "", f"failed: {o.error}", "", "", r.folder))
    td = t.tier_discrepancy
    rows.append((f"suite: {t.statistic} of {len(t.runs)}", f"{t.runup_m['left']:.3f}", f"{t.runup_m['right']:.3f}", "", f"{t.utilisation:.2f}",
                 f"{t.overflow_m3_per_m:.4g}", t.verdict, td["short"] if td else "", f"{t.wall_time_s:.0f}", ""))  # fmt: skip
    tab = _table(rows, ["record", "run-up left [m]", "run-up right [m]", "+- [m]", "utilisation", "overflow [m3/m]", "verdict", "tier discrepancy",
                        "wall time [s]", "run folder (its report.html)"])  # fmt: skip
    if td:
        gov = ("Tier 2 governs: its combined run-up utilisation is above Tier 1's" if td["governs"] == "tier2"
               else "Tier 1 governs: its combined utilisation is at or above Tier 2's")  # fmt: skip
        disc = (f"<p>Tier discrepancy of the suite (each tier combined by the rule): {e(gov)} ({t.utilisation:.2f} against "
                f"{td['tier1_utilisation']:.2f}); the Tier 2 run-up over the Tier 1 height is {e(td['short'].split('Tier 2 / Tier 1 ')[1])}. "
                "Each record's discrepancy (its own Tier 2 against its own linear history) is in its row and its report.</p>")  # fmt: skip
    else:
        disc = ""
    return f"""<h2>Tier 2 over the suite (one run per record: {e(t.models_text)})</h2>
<p class="verdict" style="color:{colour}">{e(t.verdict)} &mdash; run-up utilisation {t.utilisation:.2f} ({e(t.statistic)} of {len(t.runs)} records
by rule {e(t.rule)}: {e(t.source)})</p><p>The records' run-ups combine per bank by the rule, their overflow volumes the same way; any
overflow makes the suite EXCEEDS. Log dispersion of the run-ups {t.dispersion['left']:.2f} (left), {t.dispersion['right']:.2f} (right).
Each record's run folder holds its own report (credibility box, numerical uncertainty, discrepancy).</p>{tab}{disc}"""


def _img(path: Path) -> str:
    data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
    return f'<img alt="{html.escape(Path(path).name)}" src="data:image/png;base64,{data}">'


def _table(rows, head) -> str:
    h = "".join(f"<th>{html.escape(str(c))}</th>" for c in head)
    b = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><thead><tr>{h}</tr></thead><tbody>{b}</tbody></table>"


def _figures(figs: dict, captions: dict | None = None) -> str:
    """The figures ``{file name: path}`` embedded, numbered, with their captions (``CAPTIONS`` by default)."""
    e = html.escape
    cap = CAPTIONS if captions is None else captions
    return "".join(f"<figure>{_img(p)}<figcaption>Figure {k}: {e(cap.get(n, n))} <small>({e(n)})</small></figcaption></figure>"
                   for k, (n, p) in enumerate(figs.items(), 1))  # fmt: skip


def _tier1_html(r, figs: dict) -> str:
    e = html.escape
    g = r.settings.g
    modes = _table(
        [(m.mode.number, f"{m.mode.period_s:.3f}", m.mode.symmetry, f"{m.mode.participation_m:.4g}", f"{m.mode.wave_height_factor_left_m:.4g}",
          f"{m.mode.wave_height_factor_right_m:.4g}") for m in r.modes],
        ["mode n", "period T_n [s]", "symmetry", "participation Gamma_n [m]", "F_n left [m]", "F_n right [m]"],
    )  # fmt: skip
    demand = _table(
        [(m.mode.number, f"{m.psa_m_s2:.4g}" + (" *" if m.long_period_rule else ""), f"{m.psa_m_s2 / g:.4f}",
          f"{m.wave_height_left_m:.3f}", f"{m.wave_height_right_m:.3f}",
          "" if m.freeboard_equivalent_psa_m_s2 is None else _ratio(m.psa_m_s2, m.freeboard_equivalent_psa_m_s2),
          f"{m.ratio_to_peak_band_low:.2f} / {m.ratio_to_peak_band_high:.2f}") for m in r.modes]
        + [(r.settings.combination.upper(), "", "", f"{r.heights.left_m:.3f}", f"{r.heights.right_m:.3f}", "", "")],
        ["mode n", "PSa(T_n) [m/s2]", "PSa [g]", "|F_n| PSa / g, left [m]", "right [m]", "PSa / freeboard-equivalent PSa", "T_n / peak band"],
    )  # fmt: skip
    c, h = r.check, r.heights
    fbt = _table(
        [
            ("left", f"{h.left_m:.3f}", f"{c.freeboard_left_m:.3f}", f"{c.utilisation_left:.2f}", f"{c.freeboard_left_m - h.left_m:+.3f}"),
            ("right", f"{h.right_m:.3f}", f"{c.freeboard_right_m:.3f}", f"{c.utilisation_right:.2f}", f"{c.freeboard_right_m - h.right_m:+.3f}"),
        ],
        ["shoreline", "wave height [m]", "freeboard [m]", "utilisation", "margin [m]"],
    )
    mc = r.comparison
    comp = _table(
        [
            ("first-mode period [s]", f"{mc.period_1_s:.3f}", f"{mc.equivalent_period_1_s:.3f}"),
            ("PSa at T1 [m/s2]", f"{mc.psa_1_m_s2:.4g}", f"{mc.equivalent_psa_1_m_s2:.4g}"),
            ("wave height [m]", f"{h.max_m:.3f}", f"{mc.equivalent_wave_height_m:.3f}"),
            ("verdict", r.verdict, mc.equivalent_verdict),
        ],
        ["", f"{mc.mode_method} (used)", "equivalent tank (Ono et al. 2008)"],
    )
    codes = _table(
        [(c.code + ("" if c.verified else " (coefficient unverified)"), c.formula, f"{c.coefficient:g} x {c.length_m:.4g} m ({c.length_name})",
          f"{c.period_s:.3f} ({c.period_rule})", f"{c.psa_m_s2:.4g}", f"{c.height_m:.3f}", f"{100 * c.difference_mode1:+.0f} %",
          f"{100 * c.difference:+.0f} %") for c in r.code_formulas],
        ["code", "formula", "coefficient x length", "period [s]", "PSa [m/s2]", "height [m]", "against the exact mode 1", "against the exact, all modes"],
    ) if r.code_formulas else ""  # fmt: skip
    band = r.demand.peak_band_s
    res = f"<p>Peak band of the spectrum: {band[0]:.3g}-{band[1]:.3g} s"
    if r.dominant_periods_s:
        res += "; dominant periods of the record: " + ", ".join(f"{p:.3g} s" for p in r.dominant_periods_s)
    res += ".</p>"
    th = ""
    if r.time_history is not None:
        pk = r.time_history.peaks()
        th = _table(
            [(f"mode {k + 1}", f"{a:.3f}", f"{b:.3f}") for k, (a, b) in enumerate(zip(pk["modal_left_m"], pk["modal_right_m"]))]
            + [("sum of modes", f"{pk['left_m']:.3f}", f"{pk['right_m']:.3f}")],
            ["linear modal time history (peak |eta|)", "left [m]", "right [m]"],
        )
        th = f"<h3>Linear modal time history under the record (tail {r.tail_s:.1f} s)</h3>{th}"
    warn = "".join(f"<li>{e(w)}</li>" for w in r.warnings) or "<li>none</li>"
    t2 = ("<p><b>Tier 2 recommended:</b> " + e("; ".join(r.tier2_reasons)) + "</p>") if r.tier2_recommended else ""
    gm = r.demand
    gm_txt = gm.name if gm.kind == "spectrum" else f"{gm.name}, PGA {gm.record.pga:.3g} m/s2"
    colour = verdict_colour(r.verdict)
    sec = r.section.describe()
    return f"""<h2>Tier 1 (linear)</h2>
<p class="verdict" style="color:{colour}">{e(r.verdict)} &mdash; utilisation {c.utilisation:.2f}</p>{t2}
<p>Section: {e(sec['kind'])}, surface width {sec['surface_width_m']:.4g} m, depth {sec['depth_m']:.4g} m.
Ground motion: {e(gm_txt)}. Damping {100 * r.settings.damping:g} % of critical; modes by the <i>{e(r.mode_method)}</i> method, combined by {e(r.settings.combination.upper())}.
Spectral values are pseudo-spectral accelerations PSa = &omega;<sup>2</sup> Sd.</p>
<h3>Modes (linear potential theory)</h3>{modes}
<h3>Spectral demand and heights (a checker can redo: height = |F_n| PSa(T_n) / g, then {e(r.settings.combination.upper())})</h3>{demand}
<p><small>* PSa from the long-period rule (beyond the spectrum's last period).</small></p>
<h3>Freeboard check</h3>{fbt}
<h3>Resonance</h3>{res}{th}
<h3>Exact modes vs the equivalent tank</h3>{comp}
<h3>Code formulas beside the exact height (docs/tier1.md)</h3><p>Each assumes vertical walls and takes the surface width and the
deepest depth, and models the first mode only; the differences are from the exact first mode's height and from the
exact height of all modes, {h.max_m:.3f} m.</p>{codes}
<h3>Warnings</h3><ul>{warn}</ul>
<h3>Figures</h3>{_figures(figs)}
<h3>Method</h3><p>Natural modes of the cross-section from linear potential theory (finite elements, or the
equivalent rectangular tank of Ono, Ogata &amp; Scawthorn 2008 for comparison). Peak shoreline elevation of mode n:
|F_n| PSa(T_n)/g with the shoreline wave-height factor F_n = Gamma_n psi_n(x_s); utilisation = wave height / freeboard;
MARGINAL from {c.marginal_utilisation:g}. Linear theory; see the nonlinearity indicators in tier1.json.</p>"""


def _uncertainty_html(u) -> str:
    """The answer's numerical uncertainty and its resolutions (tier2.uncertainty)."""
    e = html.escape
    rows = [(f"{lv.particles_per_depth:.3g}", f"{lv.spacing_m:.3g}", f"{lv.runup_m['left']:.3f}", f"{lv.runup_m['right']:.3f}",
             f"{lv.utilisation:.2f}", f"{lv.overflow_m3_per_m:.4g}", lv.verdict, f"{lv.wall_time_s:.0f}", lv.folder) for lv in u.levels]  # fmt: skip
    t = _table(rows, ["particles per depth", "spacing [m]", "run-up left [m]", "run-up right [m]", "utilisation", "overflow [m3/m]", "verdict",
                      "SPH wall time [s]", "run folder"])  # fmt: skip
    vb = "" if u.overflow_band_m3_per_m is None or u.overflow_m3_per_m == 0 else (
        f"; overflow volume {u.overflow_band_m3_per_m[0]:.4g}-{u.overflow_band_m3_per_m[1]:.4g} m3/m")
    rich = "" if u.richardson_m is None else f"; Richardson's extrapolation {u.richardson_m:.3f} m"
    return f"""<h3>Numerical uncertainty (docs/tier2.md)</h3>
<p>Run-up on the {e(u.side)} bank {u.runup_m:.3f} &plusmn; {u.uncertainty_m:.3f} m ({e(u.method)}{e(rich)}): utilisation
{u.utilisation_band[0]:.2f}-{u.utilisation_band[1]:.2f}{e(vb)}. Verdict <b>{'stable' if u.verdict_stable else 'not stable'}</b>: {e(u.reason)}.</p>{t}"""


def _runup_table(s, overflow_head: str) -> str:
    """The run-up, freeboard and overflow per bank of a Tier 2 answer (either model's)."""
    fb = s.freeboard_m
    return _table([(side, f"{s.runup_max_m[side]:.3f}", f"{fb[side]:.3f}", f"{s.overflow_m3_per_m_by_side[side]:.4g}") for side in ("left", "right")],
                  ["bank", "max run-up [m]", "freeboard [m]", overflow_head])  # fmt: skip


def _tier2_html(s, figs: dict) -> str:
    e = html.escape
    colour = verdict_colour(s.verdict)
    ru = _runup_table(s, "overflow [m3/m]")
    ev = _table([(x["side"], f"{x['start_s']:.1f}-{x['end_s']:.1f}", f"{x['peak_exceedance_m']:.3f}") for x in s.exceedance_events],
                ["crest exceeded", "time [s]", "peak above the crest [m]"]) if s.exceedance_events else "<p>No crest exceedance.</p>"  # fmt: skip
    d = s.discrepancy
    ws = "n/a" if d.omega_sph is None else f"{d.omega_sph:.4f}"
    w = s.shallow_water
    swe_cols = ([""], [f"{d.height_swe_runup:.3f} ± {d.swe_uncertainty_m:.3f}"], ["shallow water + linear short waves"]) if w is not None else ([], [], [])
    disc = _table(
        [
            ("first-mode frequency omega_1 [rad/s]", f"{d.omega_equivalent_tank:.4f}", "", f"{d.omega_exact_linear:.4f}", *swe_cols[0], ws),
            ("peak height at the shoreline [m]", "", f"{d.height_tier1_spectral:.3f}", d.linear_height_text(), *swe_cols[1],
             f"{d.height_tier2_runup:.3f} ± {d.uncertainty_m:.3f}"),
        ],
        ["", "equivalent tank (Ono et al. 2008)", "Tier 1: exact modes, spectrum", "exact modes, linear time history", *swe_cols[2], "SPH (run-up gauge)"],
    )  # fmt: skip
    p = s.plan
    plan = _table(
        [
            ("particle spacing", f"{p.spacing_m:.3g} m", p.spacing_rule),
            ("particles over depth / freeboard", f"{p.particles_per_depth:.1f} / {p.particles_over_freeboard:.1f}", ""),
            ("fluid particles (plan's estimate, an upper bound)", f"{p.fluid_particles_estimate:,}", ""),
            ("record + tail, settling", f"{p.record_duration_s:.1f} + {p.tail_s:.1f} s, {p.settle_s:.1f} s", ""),
            ("speed of sound, time step", f"{p.c0_m_s:.3g} m/s, {p.dt_s:.3g} s", ""),
            ("particles: fluid / wall / total", f"{s.fluid_particles:,} / {s.particles - s.fluid_particles:,} / {s.particles:,}", ""),
            ("steps: settling / run", f"{s.settle_steps:,} / {s.steps:,}", ""),
            ("wall time: estimate / measured", f"{s.timing.estimate_s:.0f} s / {s.timing.total_s:.0f} s", ""),
        ],
        ["plan", "value", "rule"],
    )
    warn = "".join(f"<li>{e(w)}</li>" for w in s.warnings) or "<li>none</li>"
    v3 = s.overflow_m3
    unc = _uncertainty_html(s.uncertainty) if s.uncertainty is not None else ""
    flags = cd.credibility_flags(s)
    flag_html = "".join(f"<p class='flag'>Read with care: {e(f)}.</p>" for f in flags)
    statement = e(d.statement) if not flags else f"With the cautions above: {e(d.statement)}"
    swe_html = "" if w is None else (f"<p>The shallow-water model (docs/swe.md: the long waves, kh &lt; {w.cutoff_kh:g}, i.e. periods over "
                                     f"{w.cutoff_period_s:.1f} s, nonlinear; the shorter ones by the exact linear modes; {w.wall_time_s:.1f} s): "
                                     f"verdict {e(w.verdict)}; {e(d.swe_statement)}.</p>")  # fmt: skip
    return f"""<h2>Tier 2 (SPH under the record)</h2>
<p class="verdict" style="color:{colour}">{e(s.verdict)} &mdash; run-up utilisation {s.utilisation:.2f}</p>
<p>Overflow {s.overflow_m3_per_m:.4g} m3 per metre of embankment{'' if v3 is None else f', {v3:.4g} m3 in total'};
maximum density variation {100 * s.max_density_variation:.2f} %; mass balance error {s.mass_balance['relative_error']:.1e}.</p>
{ru}{ev}{unc}
<h3>Credibility of the run</h3>{cd.facts_html(cd.credibility_facts(s))}{flag_html}
<h3>How far the tiers disagree, and why</h3>{disc}<p>{statement}</p>{swe_html}{_choice_html(s.model_choice)}
<h3>Plan (docs/tier2.md)</h3>{plan}
<h3>Warnings</h3><ul>{warn}</ul>
<h3>Figures</h3>{_figures(figs)}"""


def _choice_html(c) -> str:
    """The model choice of a Tier 2 answer (tier2.model_choice) as a paragraph."""
    if c is None:
        return ""
    e = html.escape
    return f"<p><b>Model</b> (tier2.model {e(c.requested)}): {e(MODEL_NAMES[c.model])} gives the verdict. {e('; '.join(c.reasons))}.</p>"


def _swe_html(s, figs: dict) -> str:
    """Tier 2 by the shallow-water answer alone (tier2.results.ShallowWaterTier2)."""
    e = html.escape
    w, d = s.swe, s.discrepancy
    ru = _runup_table(s, "overflow, long waves [m3/m]")
    levels = _table([(f"{lv.cells}", f"{lv.dx_m:.3g}", f"{lv.runup_max_m['left']:.3f} / {lv.runup_max_m['right']:.3f}", f"{lv.mass_error:.1e}",
                      f"{lv.wall_time_s:.2f}") for lv in w.levels],
                    ["cells between the bank tops", "dx [m]", "run-up left / right [m]", "mass balance error", "wall time [s]"])  # fmt: skip
    band = s.model_choice.sph_utilisation_band
    disc = _table([("peak height at the shoreline [m]", f"{d.height_tier1_spectral:.3f}", f"{d.height_tier1_linear_history:.3f}",
                    f"{d.height_tier2_runup:.3f} ± {w.uncertainty_m:.3f}")],
                  ["", "Tier 1: exact modes, spectrum", "exact modes, linear time history", "shallow water + linear short waves"])  # fmt: skip
    warn = "".join(f"<li>{e(x)}</li>" for x in s.warnings) or "<li>none</li>"
    v3 = s.overflow_m3
    return f"""<h2>Tier 2 (the shallow-water model under the record)</h2>
<p class="verdict" style="color:{verdict_colour(s.verdict)}">{e(s.verdict)} &mdash; run-up utilisation {s.utilisation:.2f}</p>
{_choice_html(s.model_choice)}
<p>The record split at kh = {w.cutoff_kh:.3g} (periods over {w.cutoff_period_s:.1f} s): the long waves by the nonlinear shallow-water
equations, the shorter ones by the exact linear modes (docs/swe.md); first mode kh = {w.first_mode_kh:.3f}. Run-up uncertainty
± {w.uncertainty_m:.3f} m (the difference of two grids){'' if band is None else f'; inside the validity rule SPH would give a utilisation of {band[0]:.2f}-{band[1]:.2f}'}.
Overflow of the long waves {s.overflow_m3_per_m:.4g} m3 per metre of embankment{'' if v3 is None else f', {v3:.4g} m3 in total'}; {w.exceedance_events} crest exceedance(s).
No SPH run was made.</p>
{ru}{levels}
<h3>How far the tiers disagree, and why</h3>{disc}<p>{e(d.statement)}</p>
<h3>Warnings</h3><ul>{warn}</ul>
<h3>Figures</h3>{_figures(figs)}"""


def _html(r, cfg: dict, figs: dict, config_file: Path, tier2=None, t2figs=None) -> str:
    e = html.escape
    pv = r.provenance
    prov = f"reservoir-slosh {e(pv.tool_version)}, run {e(pv.date_utc)}, config SHA-256 {e(pv.config_sha256 or '')}" if pv else ""
    refs = "".join(f"<li>{e(x)}</li>" for x in r.references)
    title = "Tier 1 and Tier 2" if tier2 is not None else "Tier 1"
    verdict = tier2.verdict if tier2 is not None else r.verdict
    az = float(cfg["reservoir"].get("azimuth_deg") or 0.0)
    figs = dict(figs)
    dims = {"dimensions.png": figs.pop("dimensions.png")} if "dimensions.png" in figs else {}
    model = None if tier2 is None else tier2.model
    t2html = "" if tier2 is None else (_swe_html(tier2, t2figs or {}) if model == "swe" else _tier2_html(tier2, t2figs or {}))
    body = t2html + _tier1_html(r, figs)
    rows = cd.input_rows(cfg, cd.read_given(config_file), tier2 is not None)
    if tier2 is not None:
        crit = cd.criteria_facts(r.check, tier2.runup_max_m["left"], tier2.runup_max_m["right"], "Tier 2 run-up")
    else:
        crit = cd.criteria_facts(r.check, r.heights.left_m, r.heights.right_m)
    gm = cd.ground_motion_facts(r.demand, cfg, r.tail_s)
    return _page(f"Sloshing assessment: {r.name}", f"""<h1>Earthquake sloshing assessment ({title}): {e(r.name or 'reservoir')}</h1>
{cd.facts_html(cd.cover_facts(cfg, pv, r.name, verdict))}
<p class="verdict-line"><b>Verdict: {e(verdict)}</b> ({'Tier 2 where it ran' if tier2 is not None else 'Tier 1'}).</p>
<h2>Criteria</h2>{cd.facts_html(crit)}
{body}
<h2>Inputs</h2><p>Config: {e(str(config_file))}. Every value with its unit, and whether the config gave it or the documented default
filled it (docs/config.md){'; the Tier 2 values not given are in the plan table' if tier2 is not None else ''}. {e(cd.banks_text(az))}</p>{cd.inputs_html(rows, r.section)}{_figures(dims)}
<h2>Ground motion as used</h2>{cd.facts_html(gm)}
<h2>Assumptions and limits</h2>{cd.list_html(cd.assumptions(r.section, az, model, r.pond_length_m))}
<h2>References</h2><ul>{refs}</ul>
<h2 class="appendix">Appendix: the resolved config (JSON)</h2><pre>{e(dumps(cfg))}</pre>
<p><small>{prov}</small></p>""")


def css_string(text: str) -> str:
    """``text`` as the inside of a double-quoted CSS string in a ``<style>`` element: every
    character that could end the string or the element (``"``, ``'``, ``\\``, ``<``, ``>``, ``&``)
    and every control character written as a CSS escape (``\\3c `` for ``<``). A style element's
    text is not HTML-decoded, so entities would not do, and a reservoir named
    ``x</style><img onerror=...>`` closed the style there and put its markup into the report."""
    return "".join(c if c.isprintable() and c not in "\"'\\<>&" else f"\\{ord(c):x} " for c in text)


def _page(title: str, body: str) -> str:
    """A self-contained HTML page (the reports' one style, screen and A4 print) around ``body``."""
    running = css_string(title)
    return f"""<!doctype html><html><head><meta charset="utf-8"><title>{html.escape(title)}</title>
<style>body{{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222;line-height:1.35}}
table{{border-collapse:collapse;margin:1em 0;max-width:100%}}
td,th{{border:1px solid #bbb;padding:4px 8px;text-align:right;overflow-wrap:break-word}}th{{background:#eee}}
.l{{text-align:left}}table.facts th{{width:16em}}table.inputs{{width:100%;table-layout:fixed}}table.inputs th:nth-child(1){{width:38%}}table.inputs th:nth-child(3){{width:26%}}table.inputs th:nth-child(4){{width:10%}}img{{max-width:100%}}figure{{margin:1em 0}}figcaption{{font-size:.9em;color:#444}}
.verdict{{font-size:1.6em;font-weight:bold}}.flag{{background:#fff5e6;border-left:4px solid #b7791f;padding:.4em .8em}}
pre{{background:#f6f6f6;padding:1em;overflow:auto;white-space:pre-wrap;font-size:.8em}}
@page{{size:A4;margin:18mm 14mm 18mm 14mm;@top-center{{content:"{running}";font-size:8pt;color:#555}}
@bottom-center{{content:"page " counter(page) " of " counter(pages);font-size:8pt}}}}
@media print{{body{{max-width:none;margin:0;padding:0;font-size:9.5pt}}h1,h2,h3{{break-after:avoid}}
table,figure,.flag{{break-inside:avoid}}td,th{{padding:2px 5px}}img{{max-height:80mm}}details::details-content{{content-visibility:visible;display:block}}
.appendix{{break-before:page}}pre{{font-size:6pt;columns:3;column-gap:4mm;background:none;padding:0}}}}</style></head><body>
{body}</body></html>"""


def _ratio(a: float, b: float) -> str:
    """``a / b`` to two decimals; ``inf`` where ``b`` is zero (no freeboard: any wave reaches the crest)."""
    return f"{a / b:.2f}" if b else ("inf" if a else "0.00")
