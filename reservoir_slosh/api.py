"""The public API: the only place that combines the tiers.

Entry points: :func:`frequency` (natural modes of a section), :func:`assess` (Tier 1 of a
config, a :class:`~reservoir_slosh.tier1.results.Tier1Result`), :func:`run_tier2` (Tier 2 of a
config into a run folder), :func:`simulate` (an SPH scene). Each takes a validated config
(``config.py``) or domain objects, returns a typed result with ``to_json()`` and never prints.
The builders below turn config blocks into domain objects (section, record, spectrum).
"""

from __future__ import annotations

from pathlib import Path as _Path

from .errors import InputError
from .geometry import Section, trapezoid_bottom_width
from .motion import design, site
from .motion.readers import read_record
from .profile_io import section_from_profile_file
from .provenance import provenance
from .rom.modes import METHODS, ModalResult, natural_modes
from .tier1.assessment import assess as tier1_assess
from .tier1.results import Tier1Result, Tier1Settings
from .tier2 import plan as tier2_plan
from .tier2 import run as tier2_run
from .tier2.scene_run import run_scene
from .units import G


def frequency(section: Section, method: str = "exact", n_modes: int = 3, g: float = G, **options) -> ModalResult | dict:
    """Natural sloshing modes of ``section``.

    ``method`` is ``exact``, ``table``, ``equivalent`` or ``all``. For ``all`` a
    dict keyed by method is returned (the table entry is omitted with a reason
    when the section is not a symmetric trapezoid).
    """
    if method == "all":
        out: dict = {}
        for m in METHODS:
            try:
                out[m] = natural_modes(section, m, n_modes, g, **(options if m == "exact" else {}))
            except InputError as e:
                if m == "table":
                    out[m] = {"method": "table", "skipped": str(e)}
                else:
                    raise
        return out
    if method not in METHODS:
        raise InputError("method", method, "one of exact, table, equivalent, all")
    return natural_modes(section, method, n_modes, g, **(options if method == "exact" else {}))


# ---------------------------------------------------------------------- config blocks -> domain objects
def build_section(res: dict, base: _Path | None = None) -> Section:
    """Section from a validated ``reservoir`` config block."""
    base = base or _Path(".")
    if res.get("profile"):
        fb = res.get("freeboard")
        return section_from_profile_file(base / res["profile"], res["water_level"], fb)
    h = res["depth"]
    tl = res["slope"]
    tr = res["slope"] if res.get("slope_right") is None else res["slope_right"]
    L = res.get("bottom_width")
    if L is None:
        W = res["surface_width"]
        L = float(trapezoid_bottom_width(W, h, tl, tr))
        if L < -1e-9 * W:
            raise InputError(
                "reservoir.surface_width", W, f">= {W - L:g} m, the width of the banks alone at depth {h:g} m and these slopes"
            )
        L = max(L, 0.0)
    return Section.trapezoid(L, h, tl, tr, res["freeboard"], res.get("freeboard_right"))


def load_record(rec: dict, base: _Path | None = None, section_azimuth_deg: float = 0.0):
    """Record from a validated ``ground_motion.record`` block: read, project, correct, filter, scale."""
    base = base or _Path(".")
    kw = dict(format=rec["format"], units=rec["units"], dt=rec["dt"], time_column=rec["time_column"], column=rec["column"])
    r = read_record(base / rec["file"], **kw)
    if rec.get("file_2"):
        r2 = read_record(base / rec["file_2"], **kw)
        az = rec.get("components_azimuth_deg") or [0.0, 90.0]
        if len(az) != 2 or abs(((az[1] - az[0]) % 180.0) - 90.0) > 1e-6:
            raise InputError("ground_motion.record.components_azimuth_deg", az, "two azimuths 90 degrees apart")
        r = r.projected(r2, section_azimuth_deg, az[0]) if az[1] - az[0] in (90.0, -270.0) else r.projected(r2.scaled(-1.0), section_azimuth_deg, az[0])
    if rec.get("window_s"):
        r = r.windowed(*rec["window_s"])
    r = r.baseline_corrected(rec.get("baseline", 0) or 0)
    bp = rec.get("bandpass_hz")
    if bp:
        r = r.bandpassed(bp[0], bp[1])
    if rec.get("scale_to_pga") is not None:
        r = r.scaled_to_pga(rec["scale_to_pga"])
    elif rec.get("scale_to_pga_g") is not None:
        r = r.scaled_to_pga(rec["scale_to_pga_g"] * G)
    return r


def build_spectrum(sp: dict, base: _Path | None = None):
    """Design spectrum from a validated ``ground_motion.spectrum`` block."""
    base = base or _Path(".")
    t = sp["type"]
    if t == "jra":
        return design.jra(sp["level"], sp["ground"] or "II", sp["zone"])
    if t == "eurocode8":
        return design.eurocode8(sp["agR_g"], sp["ground"] or "B", sp["ec8_type"], sp["importance"])
    if t == "asce7":
        return design.asce7(sp["SDS_g"], sp["SD1_g"], sp["TL_s"])
    return design.read_table(base / sp["file"], sp["damping"], sp["units"])


def site_demand(cfg: dict, base: _Path | None = None):
    """The Tier 1 site demand (:class:`~reservoir_slosh.motion.site.SpectralDemand`) of a validated
    config: its design spectrum, or its processed record, at the sloshing damping ratio."""
    gm = cfg["ground_motion"]
    zeta = cfg["analysis"]["damping"]
    if gm["spectrum"] is not None:
        return site.from_design(build_spectrum(gm["spectrum"], base), zeta)
    return site.from_record(load_record(gm["record"], base, cfg["reservoir"]["azimuth_deg"]), zeta)


def assess(cfg: dict, base: _Path | None = None, config_file=None) -> Tier1Result:
    """Tier 1 assessment of a validated config (``docs/tier1.md``)."""
    return tier1_assess(
        build_section(cfg["reservoir"], base), site_demand(cfg, base),
        Tier1Settings.from_config(cfg["analysis"], cfg["ground_motion"]["record"]), cfg.get("name", ""),
        cfg["reservoir"].get("length"), provenance(cfg, config_file),
    )  # fmt: skip


# ---------------------------------------------------------------------- Tier 2
def run_tier2(cfg: dict, base: _Path | None, out: _Path, tier1: Tier1Result | None = None, progress=None, on_plan=None,
              resume: bool = False, config_file=None):  # fmt: skip
    """Tier 2 of a validated config into the run folder ``out`` (``docs/tier2.md``): the Tier 1
    result (computed unless given), the plan (printed through ``on_plan(plan)``; on ``resume``
    the interrupted run's own plan), the SPH run. Returns a :class:`~reservoir_slosh.tier2.results.Tier2Result`."""
    tier2_run.require_record(cfg)
    tier1 = tier1 if tier1 is not None else assess(cfg, base, config_file)
    vert = cfg["ground_motion"].get("vertical")
    vertical = load_record(vert, base, 0.0) if vert else None
    plan = tier2_run.load_plan(out) if resume else plan_tier2(cfg, tier1)
    if on_plan is not None:
        on_plan(plan)
    return tier2_run.execute(cfg, tier1, plan, out, vertical, progress, resume, provenance(cfg, config_file))


def plan_tier2(cfg: dict, tier1: Tier1Result):
    """The Tier 2 plan (:class:`~reservoir_slosh.tier2.plan.Plan`) of a validated config with a record,
    from its Tier 1 result: what the run will model, and its estimated cost."""
    tier2_run.require_record(cfg)
    return tier2_plan.make_plan(cfg, tier1, tier1.record.duration)


def simulate(scene: dict, base: _Path | None = None, progress=None):
    """Run an SPH scene (validated by :func:`reservoir_slosh.config.load_scene`); returns a
    :class:`~reservoir_slosh.tier2.results.SceneResult`."""
    ex = scene["excitation"]
    rec = load_record(ex["record"], base, scene["section"]["azimuth_deg"]) if ex["type"] == "record" else None
    return run_scene(build_section(scene["section"], base), scene, rec, progress)
