"""The parts of a report that make it a design-check document (``docs/reports.md``): the cover
block, the inputs in engineering units with the source of each value, the ground motion as it
was processed, the criteria, the assumptions and limits, and which bank is which.

Each part is built as typed rows first (:class:`InputRow`, :class:`Fact`), so tests can check
the content (every number carries a unit) apart from the HTML around it.
"""

from __future__ import annotations

import html
import math
from dataclasses import dataclass
from pathlib import Path

from ..config import SCHEMA

#: units of the fields the schema leaves without one (counts, ratios, indices), by field name
DIMENSIONLESS = {
    "modes": "modes", "damping": "of critical", "marginal_utilisation": "wave height / freeboard", "baseline": "polynomial order",
    "column": "column index (0-based)", "time_column": "column index (0-based)", "ec8_type": "spectrum type", "h_factor": "x spacing",
    "alpha": "coefficient (-)", "delta": "coefficient (-)", "cfl": "Courant number (-)", "refine_factor": "x per refinement",
    "max_refinements": "refinements", "overflow_tolerance": "fraction of the volume", "wall_gap": "x spacing",
}  # fmt: skip
#: blocks of the config shown in the input table, in this order (``tier2`` only where Tier 2 ran)
BLOCKS = ("reservoir", "ground_motion", "analysis", "tier2")
#: the spectrum fields each spectrum type reads (the others are shown only when the config gives them)
SPECTRUM_FIELDS = {"jra": {"level", "ground", "zone"}, "eurocode8": {"agR_g", "ground", "ec8_type", "importance"},
                   "asce7": {"SDS_g", "SD1_g", "TL_s"}, "table": {"file", "units", "damping"}}  # fmt: skip


@dataclass(frozen=True)
class InputRow:
    """One input as the report shows it: where it is in the config, its value and unit, and
    whether the config gave it (``config``), the schema's default filled it (``default``), or the
    caller built the config (``inventory``: a screen's pond)."""

    field: str  # the config path, e.g. reservoir.slope
    value: str
    unit: str
    source: str
    numeric: bool  # the value is a number (or numbers): it must carry a unit


@dataclass(frozen=True)
class Fact:
    """One line of a report's table: a quantity and its value (with its unit in the text)."""

    quantity: str
    value: str


# ---------------------------------------------------------------------- which fields the config gave
def given_fields(data, prefix: str = "") -> set[str]:
    """The config paths present in the raw (unvalidated) config ``data``."""
    out: set[str] = set()
    if isinstance(data, dict):
        for k, v in data.items():
            p = f"{prefix}{k}"
            out.add(p)
            if isinstance(v, dict):
                out |= given_fields(v, p + ".")
            elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
                for i, x in enumerate(v):
                    out |= given_fields(x, f"{p}[{i}].")
    return out


def read_given(config_file) -> set[str] | None:
    """The fields a config file gives (``None``: no file, or it cannot be read again)."""
    if config_file is None or not Path(config_file).is_file():
        return None
    from ..config import read_yaml

    from ..config.shorthand import expand
    from ..errors import InputError, InputErrors

    try:
        return given_fields(expand(read_yaml(config_file, "config")[0]))
    except (InputError, InputErrors, OSError):  # the report must not fail on a file that changed meanwhile
        return None


# ---------------------------------------------------------------------- inputs
def slope_text(theta_deg: float) -> str:
    """A bank angle from the vertical as engineers write it: ``1:n (theta deg from the vertical)``."""
    return f"1:{math.tan(math.radians(theta_deg)):.4g} ({theta_deg:.2f} deg from the vertical)"


def _number(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def input_rows(cfg: dict, given: set[str] | None, tier2: bool = False) -> list[InputRow]:
    """The inputs of an assessment, one row per field that has a value (``docs/reports.md``)."""
    rows: list[InputRow] = []
    for block in BLOCKS:
        if block == "tier2" and not tier2:
            continue
        _walk(cfg.get(block), SCHEMA[block].sub, block, given, rows)
    sp = (cfg.get("ground_motion") or {}).get("spectrum") or {}
    used = SPECTRUM_FIELDS.get(sp.get("type"), set()) | {"type"}
    suite = bool((cfg.get("ground_motion") or {}).get("records"))

    def shown(r: InputRow) -> bool:
        if r.source != "default":
            return True
        if r.field.startswith("ground_motion.spectrum."):
            return r.field.rsplit(".", 1)[1] in used
        if r.field.startswith("tier2."):  # the defaults Tier 2 resolved are in its plan table
            return False
        return suite or r.field != "ground_motion.suite_rule"

    return [r for r in rows if shown(r)]


def _walk(values, schema: dict, path: str, given, rows: list) -> None:
    if not isinstance(values, dict):
        return
    for name, f in schema.items():
        v = values.get(name)
        p = f"{path}.{name}"
        if v is None or (f.kind in ("map", "maplist") and not v):
            continue
        if f.kind == "map":
            _walk(v, f.sub, p, given, rows)
            continue
        if f.kind == "maplist":
            for i, x in enumerate(v):
                _walk(x, f.sub, f"{p}[{i}]", given, rows)
            continue
        if name == "threads":  # how the run executes, not an input of the answer
            continue
        source = "inventory" if given is None else ("config" if p in given else "default")
        rows.append(_row(p, name, f, v, source))


def _row(path: str, name: str, f, v, source: str) -> InputRow:
    if f.kind == "slope":
        return InputRow(path, slope_text(float(v)), "1:n (vertical : horizontal); deg", source, True)
    if f.kind == "list":
        numeric = all(isinstance(x, (int, float)) or x is None for x in v)
        text = ", ".join("none" if x is None else _number(x) for x in v)
        return InputRow(path, f"[{text}]", f.unit or DIMENSIONLESS.get(name, "-"), source, numeric)
    if f.kind in ("number", "int") and not isinstance(v, bool):
        return InputRow(path, _number(v), f.unit or DIMENSIONLESS.get(name, "dimensionless"), source, True)
    return InputRow(path, str(v), f.unit, source, False)


def inputs_html(rows: list[InputRow], section) -> str:
    """The input table, and a surveyed profile's points (folded)."""
    e = html.escape
    body = "".join(f"<tr><td class='l'><code>{e(r.field)}</code></td><td>{e(r.value)}</td><td class='l'>{e(r.unit)}</td>"
                   f"<td class='l'>{e(r.source)}</td></tr>" for r in rows)  # fmt: skip
    t = f"<table class='inputs'><thead><tr><th>field</th><th>value</th><th>unit</th><th>source</th></tr></thead><tbody>{body}</tbody></table>"
    prof = ""
    if section.kind != "trapezoid":
        pts = "".join(f"<tr><td>{k}</td><td>{x:.4f}</td><td>{z:.4f}</td></tr>" for k, (x, z) in enumerate(section.bed))
        prof = (f"<details><summary>The surveyed profile as modelled: {section.bed.shape[0]} points (x from the section centre, z from still "
                f"water, both in m)</summary><table><thead><tr><th>point</th><th>x [m]</th><th>z [m]</th></tr></thead><tbody>{pts}</tbody>"
                "</table></details>")  # fmt: skip
    return t + prof


# ---------------------------------------------------------------------- ground motion
def ground_motion_facts(demand, cfg: dict, tail_s: float | None = None) -> list[Fact]:
    """The ground motion as Tier 1 used it: a record's file, component, projection, window,
    baseline, filter, scale factor and its target, PGA before and after; a design spectrum's code,
    parameters, damping correction and long-period rule (with their values at the damping used)."""
    gm = cfg["ground_motion"]
    az = float(cfg["reservoir"].get("azimuth_deg") or 0.0)
    g = float(cfg["analysis"]["g"])
    if demand.kind == "record":
        return record_facts(demand.record, gm["record"], az, g, tail_s)
    return spectrum_facts(demand, cfg["analysis"]["damping"])


def record_facts(r, rec: dict, azimuth_deg: float, g: float, tail_s: float | None = None) -> list[Fact]:
    """See :func:`ground_motion_facts`; ``r`` the processed record, ``rec`` its config block."""
    F = Fact
    out = [F("file", f"{rec['file']}" + (f" (format {rec['format']})" if rec.get("format") not in (None, "auto") else ""))]
    if rec.get("file_2"):
        a0, a1 = (rec.get("components_azimuth_deg") or [0.0, 90.0])[:2]
        out.append(F("component", f"projected onto the section axis (azimuth {azimuth_deg:g} deg): a = cos(az - {a0:g}) a_1 + sin(az - {a0:g}) a_2 "
                                  f"with {rec['file']} at {a0:g} deg and {rec['file_2']} at {a1:g} deg"))  # fmt: skip
    else:
        out.append(F("component", component_text(r, rec) + f"; taken as the motion along the section axis (azimuth {azimuth_deg:g} deg)"))
    w = rec.get("window_s")
    out.append(F("window", f"{w[0]:g}-{w[1]:g} s of the record (applied first)" if w else "the whole record"))
    out.append(F("baseline correction", {0: "mean removed (order 0)", 1: "linear trend removed (order 1)", 2: "quadratic removed (order 2)"}
                 .get(rec.get("baseline") or 0, str(rec.get("baseline")))))  # fmt: skip
    bp = rec.get("bandpass_hz")
    out.append(F("filter", "none" if not bp else f"zero-phase Butterworth order 4 (twice: order 8 response), {bp[0]}-{bp[1]} Hz"))
    f = r.scale_factor
    pga_read = r.pga / f if f else float("nan")
    if rec.get("scale_to_pga") is not None or rec.get("scale_to_pga_g") is not None:
        tgt = rec["scale_to_pga"] if rec.get("scale_to_pga") is not None else rec["scale_to_pga_g"] * g
        out.append(F("scale factor", f"x{f:.4g}, to the target PGA {tgt:.4g} m/s2 ({tgt / g:.3g} g)"))
    else:
        out.append(F("scale factor", "x1 (not scaled)"))
    out.append(F("PGA before scaling", f"{pga_read:.4g} m/s2 ({pga_read / g:.3g} g), after window, baseline and filter"))
    out.append(F("PGA as used", f"{r.pga:.4g} m/s2 ({r.pga / g:.3g} g)"))
    out.append(F("time step, samples, duration", f"{r.dt:g} s, {r.n:,}, {r.duration:.2f} s"))
    if tail_s is not None:
        out.append(F("free-vibration tail", f"{tail_s:.1f} s of zero acceleration after the record (Tier 1 time history)"))
    out.append(F("processing, in order", "; ".join(r.history) or "none"))
    return out


def component_text(r, rec: dict) -> str:
    """Which component of the file was read, in words (a column file's column, a header's azimuth)."""
    c = str(r.component)
    md = r.metadata or {}
    if c in ("", "unknown"):
        col = rec.get("column")
        return f"acceleration column {col} (0-based) of the file" if col is not None else "the file's acceleration column (the only one, or the last)"
    if c.replace(".", "", 1).isdigit():
        return f"the file header's component azimuth {c} deg (clockwise from north)"
    return f"component {c}" + (f" (station {md['station']})" if md.get("station") else "")


def spectrum_facts(demand, damping: float) -> list[Fact]:
    """See :func:`ground_motion_facts`."""
    F = Fact
    d = demand.design
    p = dict(demand.description)
    name = p.pop("name", demand.name)
    p.pop("plateau_s", None)
    out = [F("design spectrum", name), F("parameters", ", ".join(f"{k} = {_number(v)}" for k, v in p.items()))]
    out.append(F("peak band (plateau)", f"{demand.peak_band_s[0]:.3g}-{demand.peak_band_s[1]:.3g} s"))
    if d is not None:
        out.append(F("damping correction", f"{d.damping_rule}: {d.damping_correction(damping):.4g} at {100 * damping:g} % of critical"))
        out.append(F("long-period rule", d.long_period_rule))
    return out


def facts_html(facts: list[Fact]) -> str:
    e = html.escape
    body = "".join(f"<tr><th class='l'>{e(f.quantity)}</th><td class='l'>{e(f.value)}</td></tr>" for f in facts)
    return f"<table class='facts'><tbody>{body}</tbody></table>"


# ---------------------------------------------------------------------- criteria, banks, assumptions
def criteria_facts(check, height_left_m: float, height_right_m: float, what: str = "wave height") -> list[Fact]:
    """The verdict's thresholds and, per bank, the freeboard the answer needs."""
    m = check.marginal_utilisation
    out = [
        Fact("utilisation", f"{what} / freeboard, per bank; the larger governs"),
        Fact("PASS", f"utilisation < {m:g}"),
        Fact("MARGINAL", f"{m:g} <= utilisation <= 1.0"),
        Fact("EXCEEDS", "utilisation > 1.0 (the water reaches over the crest)"),
    ]
    for side, h, fb in (("left", height_left_m, check.freeboard_left_m), ("right", height_right_m, check.freeboard_right_m)):
        out.append(Fact(f"freeboard needed, {side} bank", f"{h:.3f} m not to exceed, {h / m:.3f} m to pass (given {fb:.3f} m)"))
    return out


def banks_text(azimuth_deg: float) -> str:
    """Which bank is which: x > 0 points along the section azimuth."""
    return (f"The left bank is on the side x < 0, toward azimuth {(azimuth_deg + 180) % 360:g} deg; the right bank on x > 0, toward "
            f"{azimuth_deg % 360:g} deg (clockwise from north; reservoir.azimuth_deg).")  # fmt: skip


def assumptions(section, azimuth_deg: float, tier2: str | None, pond_length_m: float | None) -> list[str]:
    """The assumptions and limits the answer rests on, in plain words; ``tier2`` the model of a
    Tier 2 answer (``sph`` | ``swe``) or ``None`` (Tier 1 alone)."""
    other = (azimuth_deg + 90) % 360
    out = [
        "Two-dimensional cross-section: the flow is plane, the pond is taken as infinitely long along the embankment and its end walls "
        "are ignored" + (f" (pond length {pond_length_m:g} m is used only for volumes)." if pond_length_m else "."),
        f"Shaking along one horizontal axis, the section axis (azimuth {azimuth_deg % 360:g} deg). The perpendicular axis "
        f"(azimuth {other:g} deg) is not checked: assess the section across it with its own dimensions and component.",
        "Rigid, impermeable banks and bed; free slip (no friction); no soil-structure interaction; no wind waves.",
        "Tier 1: linear potential theory (small waves, inviscid, incompressible); each mode's peak from the response spectrum at the "
        "stated damping, the modes combined as stated; the nonlinearity indicators of tier1.json say where that is in doubt.",
        "The water stands at the stated level; the freeboard is measured from it to the crest.",
    ]
    if tier2 == "swe":
        out.append("Tier 2: the shallow-water answer (docs/swe.md): the record's long waves by the nonlinear shallow-water equations "
                   "(hydrostatic pressure, no dispersion, bores as shocks), its short waves by the exact linear modes, their interaction "
                   "neglected; trusted in place of SPH only inside its validity rule (long first mode, banks no steeper than 1:1).")  # fmt: skip
    elif tier2:
        out.append("Tier 2: weakly-compressible SPH (density variations kept small by the speed of sound), inviscid unless a viscosity "
                   "is set, free slip at the walls; water that crosses a crest platform has overflowed and is removed.")  # fmt: skip
    if section.kind != "trapezoid":
        out.append("Surveyed bed: the profile's points joined by straight lines.")
    return out


def list_html(items: list[str]) -> str:
    return "<ul>" + "".join(f"<li>{html.escape(x)}</li>" for x in items) + "</ul>"


# ---------------------------------------------------------------------- cover
def cover_facts(cfg: dict, provenance, name: str, verdict: str) -> list[Fact]:
    """The cover block: the project fields the config gives, the pond, the run's date, tool version
    and config hash."""
    pj = cfg.get("project") or {}
    out = [Fact("reservoir", name or "(no name)")]
    for k, label in (("project", "project"), ("pond_id", "pond id"), ("client", "client"), ("engineer", "engineer"), ("checker", "checker"),
                     ("revision", "revision"), ("notes", "notes")):  # fmt: skip
        out.append(Fact(label, pj.get(k) or "-"))
    if provenance is not None:
        out += [Fact("date (UTC)", provenance.date_utc), Fact("tool", f"reservoir-slosh {provenance.tool_version}"),
                Fact("config SHA-256", provenance.config_sha256 or "-")]  # fmt: skip
    out.append(Fact("verdict", verdict))
    return out


# ---------------------------------------------------------------------- Tier 2 credibility
#: the SPH run's own damping above this multiple of Tier 1's (plus 1 % of critical) qualifies its run-up
DAMPING_FLAG_FACTOR = 3.0
#: density variation above this: the weak compressibility is no longer small (sph.solver flags it)
DENSITY_FLAG = 0.01


def credibility_facts(s) -> list[Fact]:
    """What a reviewer needs to judge a Tier 2 run (``s`` a Tier2Result): its resolution and
    particles (fluid / wall / total), the run-up's numerical uncertainty, the SPH model's own
    damping against Tier 1's, the largest density variation and when, the wall constraint and
    the mass balance."""
    p, fm = s.plan, s.first_mode
    zeta = s.tier1.settings.damping
    wall = s.particles - s.fluid_particles
    out = [
        Fact("resolution", f"{p.particles_per_depth:.1f} particles per depth, spacing {p.spacing_m:.3g} m ({p.particles_over_freeboard:.1f} "
                           "over the smaller freeboard)"),
        Fact("particles", f"fluid {s.fluid_particles:,} / wall {wall:,} / total {s.particles:,}"),
    ]  # fmt: skip
    u = s.uncertainty
    if u is not None:
        out.append(Fact("run-up uncertainty", f"+- {u.uncertainty_m:.3f} m on the {u.side} bank ({u.method}; {len(u.levels)} resolution(s)); "
                                              f"utilisation {u.utilisation_band[0]:.2f}-{u.utilisation_band[1]:.2f}; verdict "
                                              f"{'stable' if u.verdict_stable else 'not stable'}"))  # fmt: skip
    if fm.identified and fm.damping_ratio is not None:
        out.append(Fact("first mode of the SPH run", f"omega {fm.omega_rad_s:.4f} rad/s ({100 * (fm.omega_rad_s / s.discrepancy.omega_exact_linear - 1):+.2f} % "
                                                     f"from exact linear); damping {100 * fm.damping_ratio:.2f} % of critical against "
                                                     f"{100 * zeta:g} % assumed by Tier 1"))  # fmt: skip
    else:
        out.append(Fact("first mode of the SPH run", f"not identified ({fm.reason or 'no free-decay tail'}); its damping is unknown"))
    when = "" if s.max_density_variation_time_s is None else f" at t = {s.max_density_variation_time_s:.2f} s"
    out.append(Fact("largest density variation", f"{100 * s.max_density_variation:.2f} %{when} (kept below {100 * DENSITY_FLAG:g} % for accuracy)"))
    w = s.wall or {}
    if w:
        md = w.get("min_bed_distance_m")
        out.append(Fact("wall constraint", f"gap {w.get('gap_m', 0):.3g} m; {w.get('constraint_hits', 0):,} particles put back; nearest fluid "
                                           f"particle to the bed {'-' if md is None else f'{md:.3g} m'}"))  # fmt: skip
    mb = s.mass_balance
    out.append(Fact("mass balance", f"(basin + overflowed - initial) / initial = {mb['relative_error']:.1e}"))
    return out


def credibility_flags(s) -> list[str]:
    """Why a Tier 2 run's numbers are to be read with care (empty: nothing found)."""
    out = []
    fm = s.first_mode
    zeta = s.tier1.settings.damping
    if fm.identified and fm.damping_ratio is not None and fm.damping_ratio > DAMPING_FLAG_FACTOR * zeta + 0.01:
        out.append(f"the SPH model's own damping ({100 * fm.damping_ratio:.1f} % of critical) is well above the {100 * zeta:g} % Tier 1 "
                   "assumes: its resonant run-up is likely low, and a finer resolution would raise it")  # fmt: skip
    if s.max_density_variation > DENSITY_FLAG:
        out.append(f"the density varied by {100 * s.max_density_variation:.1f} % (> {100 * DENSITY_FLAG:g} %): raise the speed of sound")
    if s.uncertainty is not None and not s.uncertainty.verdict_stable:
        out.append("the verdict is not stable over the resolutions run (the band's upper end is reported)")
    return out
