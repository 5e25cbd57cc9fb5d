"""The public API: the only place that combines the tiers.

Entry points: :func:`frequency` (natural modes of a section), :func:`assess` (Tier 1 of a
config, a :class:`~reservoir_slosh.tier1.results.Tier1Result`), :func:`run_tier2` (Tier 2 of a
config into a run folder), :func:`simulate` (an SPH scene), :func:`check` (a config or scene
validated in one pass, the cost guards included). Each takes a validated config
(``config.py``) or domain objects, returns a typed result with ``to_json()`` and never prints.
The builders below turn config blocks into domain objects (section, record, spectrum).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path as _Path

from . import config
from .errors import InputError, SolverError
from .geometry import LENGTH_RANGE_M, Section, trapezoid_bottom_width
from .limits import CostError, Limits, enforce
from .motion import design, site
from .motion.readers import read_record
from .profile_io import section_from_profile_file
from .provenance import provenance
from .rom.modes import METHODS, ModalResult, natural_modes
from .tier1.assessment import assess as tier1_assess
from .tier1.results import Tier1Result, Tier1Settings
from .tier2 import plan as tier2_plan
from .tier2 import resolution as tier2_resolution
from .tier2 import run as tier2_run
from .tier2 import shallow_water as tier2_shallow_water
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
        lo, hi = LENGTH_RANGE_M
        for path, v in (("reservoir.surface_width", W), ("reservoir.depth", h)):  # before the banks' width is computed from them
            if not lo <= v <= hi:
                raise InputError(path, v, f"in [{lo:g}, {hi:g}] m (a physical reservoir section)")
        L = float(trapezoid_bottom_width(W, h, tl, tr))
        if L < -1e-9 * W:
            raise InputError(
                "reservoir.surface_width", W, f">= {W - L:g} m, the width of the banks alone at depth {h:g} m and these slopes"
            )
        L = max(L, 0.0)
    return Section.trapezoid(L, h, tl, tr, res["freeboard"], res.get("freeboard_right"))


def load_record(rec: dict, base: _Path | None = None, section_azimuth_deg: float = 0.0):
    """Record from a validated ``ground_motion.record`` block: read, project, window, correct, taper, filter, scale."""
    base = base or _Path(".")
    kw = dict(format=rec["format"], units=rec["units"], dt=rec["dt"], time_column=rec["time_column"], column=rec["column"])
    r = read_record(base / rec["file"], **kw).plausible()  # as read, before any scaling (a scaled record's PGA is the user's choice)
    if rec.get("file_2"):
        r2 = read_record(base / rec["file_2"], **kw).plausible()
        az = rec.get("components_azimuth_deg") or [0.0, 90.0]
        if len(az) != 2 or abs(((az[1] - az[0]) % 180.0) - 90.0) > 1e-6:
            raise InputError("ground_motion.record.components_azimuth_deg", az, "two azimuths 90 degrees apart")
        r = r.projected(r2, section_azimuth_deg, az[0]) if az[1] - az[0] in (90.0, -270.0) else r.projected(r2.scaled(-1.0), section_azimuth_deg, az[0])
    if rec.get("window_s"):
        r = r.windowed(*rec["window_s"])
    r = r.baseline_corrected(rec.get("baseline", 0) or 0)
    r = r.tapered(float(rec.get("taper_s") or 0.0))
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
    """Tier 1 assessment of a validated config (``docs/tier1.md``); a suite's is :func:`assess_suite`."""
    config.refuse_suite(cfg, "a single ground_motion.record or a spectrum (a suite is assessed by assess_suite)")
    return tier1_assess(
        build_section(cfg["reservoir"], base), site_demand(cfg, base),
        Tier1Settings.from_config(cfg["analysis"], cfg["ground_motion"]["record"], cfg.get("limits")), cfg.get("name", ""),
        cfg["reservoir"].get("length"), provenance(cfg, config_file, config.key_of(cfg, base).digest),
    )  # fmt: skip


def suite_config(cfg: dict, base: _Path | None = None):
    """``(cfg, scaling)``: a suite's config with its ``ground_motion.scale`` resolved into each
    record's ``scale_to_pga`` (the factor of :func:`~reservoir_slosh.motion.scaling.scale_to_target`
    times the processed record's PGA, which scales it by exactly that factor), and the
    :class:`~reservoir_slosh.motion.scaling.SuiteScaling` (``None`` without a scale block: ``cfg``
    as given)."""
    from .motion import scaling as SC
    from .tier1.assessment import modes as tier1_modes

    gm = cfg["ground_motion"]
    sc = gm.get("scale")
    if not gm.get("records") or not sc:
        return cfg, None
    section = build_section(cfg["reservoir"], base)
    zeta = sc["damping"] if sc["damping"] is not None else cfg["analysis"]["damping"]
    T1 = tier1_modes(section, Tier1Settings.from_config(cfg["analysis"], gm["records"][0], cfg.get("limits")))[0].modes[0].period_s
    periods = tuple(sc["periods_s"]) if sc["periods_s"] else SC.default_range(T1, gm["suite_rule"])
    recs = [load_record(r, base, cfg["reservoir"]["azimuth_deg"]) for r in gm["records"]]
    s = SC.scale_to_target(recs, site.from_design(build_spectrum(sc["target"], base), zeta), periods, zeta)
    return scaled_suite_config(cfg, s), s


def scaled_suite_config(cfg: dict, scaling) -> dict:
    """``cfg`` with the records of a :class:`~reservoir_slosh.motion.scaling.SuiteScaling` scaled:
    each record's ``scale_to_pga`` (``cfg`` itself without a scaling)."""
    import copy

    if scaling is None:
        return cfg
    out = copy.deepcopy(cfg)
    for blk, pga in zip(out["ground_motion"]["records"], scaling.pga_m_s2):
        blk["scale_to_pga"] = pga
    out["ground_motion"]["scale"] = None
    return out


def assess_suite(cfg: dict, base: _Path | None = None, config_file=None):
    """Tier 1 over the record suite of a validated config (``ground_motion.records``, scaled to its
    target by ``ground_motion.scale`` if given: :func:`suite_config`; docs/tier1.md): a
    :class:`~reservoir_slosh.tier1.suite.SuiteResult`."""
    from .tier1 import suite as tier1_suite
    from .tier1.assessment import modes as tier1_modes

    prov = provenance(cfg, config_file, config.key_of(cfg, base).digest)
    cfg, scaling = suite_config(cfg, base)
    gm = cfg["ground_motion"]
    section = build_section(cfg["reservoir"], base)
    zeta = cfg["analysis"]["damping"]
    results, labels = [], []
    computed, checked = None, {}
    for rec in gm["records"]:
        settings = Tier1Settings.from_config(cfg["analysis"], rec, cfg.get("limits"))
        computed = computed or tier1_modes(section, settings)
        demand = site.from_record(load_record(rec, base, cfg["reservoir"]["azimuth_deg"]), zeta)
        results.append(tier1_assess(section, demand, settings, cfg.get("name", ""), cfg["reservoir"].get("length"), prov, computed, checked))
        labels.append(str(rec["file"]))
    return tier1_suite.combine(results, labels, gm["suite_rule"], cfg.get("name", ""), scaling)


# ---------------------------------------------------------------------- Tier 2
def run_tier2(cfg: dict, base: _Path | None, out: _Path, tier1: Tier1Result | None = None, progress=None, on_plan=None,
              resume: bool = False, config_file=None, on_choice=None):  # fmt: skip
    """Tier 2 of a validated config into the run folder ``out`` (``docs/tier2.md``, ``docs/swe.md``):
    the Tier 1 result (computed unless given), the model that gives the verdict (``tier2.model``:
    :mod:`~reservoir_slosh.tier2.model_choice`, told through ``on_choice(choice)`` before any SPH
    run), and the shallow-water answer, the SPH run (its plan told through ``on_plan(plan)``) or both.
    On ``resume`` the interrupted SPH run in ``out`` continues only if it started with the same
    inputs (:func:`check_resume`) and the plan made now (the cost guards apply to every run)
    equals its own. Returns a :class:`~reservoir_slosh.tier2.results.Tier2Result`, or a
    :class:`~reservoir_slosh.tier2.results.ShallowWaterTier2` where the shallow-water model alone
    gives the verdict."""
    tier2_run.require_record(cfg)
    key = config.key_of(cfg, base)
    if resume:
        tier2_run.check_resume(out, key)
    tier1 = tier1 if tier1 is not None else assess(cfg, base, config_file)
    vert = cfg["ground_motion"].get("vertical")
    vertical = load_record(vert, base, 0.0) if vert else None
    plan = tier2_plan.make_plan(cfg, tier1, tier1.record.duration)  # the cost guard below, once SPH is chosen
    choice, swe, failure = _choose_model(cfg, tier1, plan, vertical)
    if on_choice is not None:
        on_choice(choice)
    prov = provenance(cfg, config_file, key.digest)
    if not choice.runs_sph:
        tier2_run.write_inputs(cfg, tier1.section, _Path(out), key)
        answer = tier2_shallow_water.alone(cfg, tier1, swe, choice, _Path(out), plan.tail_s, prov)
        tier2_run.write_summary(_Path(out), answer)
        return answer
    enforce(plan.cost(), Limits.from_block(cfg.get("limits")), "tier2")
    if resume:
        tier2_run.check_same_plan(out, plan)
    if on_plan is not None:
        on_plan(plan)
    result = tier2_run.execute(cfg, tier1, plan, out, vertical, progress, resume, prov, key)
    answer = _refined(cfg, base, tier1, result, out, vertical, progress, on_plan, prov) if tier2_plan.refines(cfg["tier2"]) else result
    answer = tier2_shallow_water.beside(answer, swe, choice, _Path(out), failure)
    tier2_run.write_summary(_Path(out), answer)
    return answer


def _choose_model(cfg: dict, tier1: Tier1Result, plan, vertical):
    """The model that gives the verdict (``tier2.model``, :mod:`~reservoir_slosh.tier2.model_choice`):
    ``(choice, the shallow-water answer or None, why it failed or None)``; the answer is computed
    unless SPH alone was asked for (about a second)."""
    from .swe import validity as swe_validity
    from .tier2 import model_choice

    req = model_choice.requested(cfg)
    lid = plan.lid_height_m is not None
    choice, swe, failure = model_choice.before(req, lid), None, None
    if choice is None:
        low = None if vertical is None else float(min(vertical.acc.min(), 0.0))
        validity = swe_validity.check(tier1.section, float(tier1.modal.omega_rad_s[0]), lid, tier1.settings.g, low)
        try:
            swe = tier2_shallow_water.compute(cfg, tier1, plan, vertical)
        except tier2_shallow_water.FAILURES as e:
            failure = tier2_shallow_water.failed_reason(e)
            if req == "swe":  # the answer asked for alone: its failure is the run's
                raise SolverError(f"tier2.model swe: {failure}") from e
            choice = model_choice.ModelChoice(req, "sph", False, (failure,), validity)
        else:
            choice = model_choice.after(req, validity, swe, tier1.section.freeboard_m, cfg["analysis"]["marginal_utilisation"])
    return choice, swe, failure


def model_for(cfg: dict, base: _Path | None, tier1: Tier1Result):
    """The :class:`~reservoir_slosh.tier2.model_choice.ModelChoice` a Tier 2 run of ``cfg`` will make
    (the shallow-water answer computed to decide: about a second), before anything runs or is
    written: a record suite's cost forecast under ``auto`` guards only the records SPH will run."""
    tier2_run.require_record(cfg)
    vert = cfg["ground_motion"].get("vertical")
    vertical = load_record(vert, base, 0.0) if vert else None
    return _choose_model(cfg, tier1, tier2_plan.make_plan(cfg, tier1, tier1.record.duration), vertical)[0]


def _refined(cfg: dict, base, tier1: Tier1Result, result, out: _Path, vertical, progress, on_plan, prov):
    """The answer of resolution ``auto`` (``tier2.resolution``): finer runs into the run folder's
    ``refinements/`` while a finer run could change the verdict, from the first run ``result``."""
    results, folders = [result], ["."]
    while True:
        ppd, why = tier2_resolution.next_resolution(cfg, results, tier2_resolution.over_levels(cfg, results, folders).uncertainty)
        if ppd is None:
            break
        lcfg = tier2_resolution.level_config(cfg, ppd)
        try:
            lplan = plan_tier2(lcfg, tier1)
        except CostError as e:
            why = f"the refinement to {ppd:.3g} particles per depth was refused by the cost guard ({e})"
            break
        if on_plan is not None:
            on_plan(lplan)
        lkey = config.key_of(lcfg, base)
        folder = tier2_resolution.level_folder(ppd)
        lout = _Path(out) / folder
        try:
            results.append(tier2_run.execute(lcfg, tier1, lplan, lout, vertical, progress, tier2_run.can_resume(lout, lkey), prov, lkey))
        except tier2_run.Tier2Failed as e:  # the answer stands on the resolutions that ran, and says so
            why = f"the refinement to {ppd:.3g} particles per depth failed ({str(e).splitlines()[0]}; its folder {folder} keeps log.txt)"
            break
        folders.append(folder)
    return tier2_resolution.over_levels(cfg, results, folders, why)


def input_key(cfg: dict, base: _Path | None) -> config.InputKey:
    """The input key of a validated assessment config (:mod:`reservoir_slosh.config.keys`)."""
    return config.key_of(cfg, base)


def check_resume(cfg: dict, base: _Path | None, out: _Path) -> None:
    """Refuse (exit 2, saying what changed) to continue the interrupted Tier 2 run in ``out``
    unless it started with the inputs of ``cfg`` (the config and its files' contents)."""
    tier2_run.check_resume(out, config.key_of(cfg, base))


def plan_tier2(cfg: dict, tier1: Tier1Result):
    """The Tier 2 plan (:class:`~reservoir_slosh.tier2.plan.Plan`) of a validated config with a record,
    from its Tier 1 result: what the run will model, and its estimated cost (refused with a
    :class:`~reservoir_slosh.limits.CostError` beyond the config's ``limits``)."""
    tier2_run.require_record(cfg)
    plan = tier2_plan.make_plan(cfg, tier1, tier1.record.duration)
    enforce(plan.cost(), Limits.from_block(cfg.get("limits")), "tier2")
    return plan


def simulate(scene: dict, base: _Path | None = None, progress=None):
    """Run an SPH scene (validated by :func:`reservoir_slosh.config.load_scene`); returns a
    :class:`~reservoir_slosh.tier2.results.SceneResult`."""
    ex = scene["excitation"]
    rec = load_record(ex["record"], base, scene["section"]["azimuth_deg"]) if ex["type"] == "record" else None
    return run_scene(build_section(scene["section"], base), scene, rec, progress)


# ---------------------------------------------------------------------- check
@dataclass(frozen=True)
class CheckReport:
    """A valid config or scene (:func:`check`): its kind and the estimated cost of its runs."""

    kind: str  # "assess" or "scene"
    estimates: tuple  # CostEstimate of the exact FE solve, and of the SPH run where there is one


def check(path) -> CheckReport:
    """Validate a config or scene file as every command that runs it would, in one pass: each
    field, the fields' combinations and the files they name, the section, the spectrum and the
    records built from them, and the cost guards of ``limits`` (the exact FE solve; the Tier 2 plan
    of a config with a record, from its Tier 1 result). Raises :class:`~reservoir_slosh.errors.InputErrors`
    listing every problem with its full path; returns a :class:`CheckReport` otherwise."""
    from .errors import InputErrors
    from .limits import CostError
    from .rom.fem import estimate_cost

    data, p = config.read_yaml(path, "config")
    config.refuse_other_files(data, p)
    base = p.parent
    kind = "assess" if isinstance(data, dict) and "reservoir" in data else "scene"
    schema = config.SCHEMA if kind == "assess" else config.SCENE
    cfg, errors = config.collect(data, schema, base)
    sec_key = "reservoir" if kind == "assess" else "section"
    section = None
    if config.clean(errors, sec_key) and isinstance(cfg.get(sec_key), dict):
        section = _rooted(errors, sec_key, lambda: build_section(cfg[sec_key], base))
    record = None
    for path_, rec, vertical in _record_blocks(cfg):
        if config.clean(errors, path_):
            az = cfg[sec_key]["azimuth_deg"] if section is not None and not vertical else 0.0
            r = _rooted(errors, path_, lambda: load_record(rec, base, az))
            record = r if path_ in ("ground_motion.record", "excitation.record") else record  # a suite's records: checked, no single plan
    gm = cfg.get("ground_motion") if kind == "assess" else None
    if isinstance(gm, dict) and gm.get("spectrum") is not None and config.clean(errors, "ground_motion.spectrum"):
        _rooted(errors, "ground_motion.spectrum", lambda: build_spectrum(gm["spectrum"], base))
    estimates = []
    if section is not None and not errors:
        lim = Limits.from_block(cfg.get("limits"))
        n_modes = Tier1Settings.from_config(cfg["analysis"]).n_modes if kind == "assess" else max(3, cfg["excitation"]["mode"])
        est = estimate_cost(section, n_modes)
        estimates.append(est)
        try:
            enforce(est, lim, "tier1")
            if kind == "assess" and record is not None and cfg["tier2"]["model"] == "swe":  # the shallow-water answer alone: its cost
                estimates.append(_swe_estimate(cfg, assess(cfg, base)))
            elif kind == "assess" and record is not None:
                plan = plan_tier2(cfg, assess(cfg, base))
                estimates.append(plan.cost())
            elif kind == "scene":
                estimates.append(_scene_estimate(cfg, section, record, lim))
        except CostError as e:
            errors.append(e)
        except (InputError, InputErrors) as e:
            errors += _as_list(e)
    if errors:
        raise InputErrors(_unique(errors))
    return CheckReport(kind, tuple(estimates))


def _swe_estimate(cfg: dict, tier1: Tier1Result):
    """The :class:`~reservoir_slosh.limits.CostEstimate` of the shallow-water answer of a config
    (``tier2.model: swe``; ``swe.cost``), over the SPH plan's tail (the plan's own cost guard not applied)."""
    from .limits import CostEstimate
    from .swe.cost import cost_s
    from .swe.hybrid import CELLS

    sec = tier1.section
    simulated = tier1.record.duration + tier2_plan.make_plan(cfg, tier1, tier1.record.duration).tail_s
    return CostEstimate("the shallow-water answer", f"two grids of {CELLS} and {2 * CELLS} cells over {simulated:.0f} s", 0.01,
                        float(cost_s(sec.depth, sec.surface_width, simulated)))  # fmt: skip


def _scene_estimate(scene: dict, section: Section, record, limits):
    from .rom.modes import natural_modes
    from .sph.settings import from_block
    from .tier2.scene_run import excitation_duration, scene_cost

    res = scene["resolution"]
    dx = res["spacing_m"] or section.depth / res["particles_per_depth"]
    modal = natural_modes(section, "exact", max(3, scene["excitation"]["mode"]), limits=limits)
    est = scene_cost(section, dx, from_block(dict(scene["settings"], scheme=scene["scheme"])), excitation_duration(scene, modal, record))
    enforce(est, limits, "tier2")
    return est


def _as_list(e) -> list:
    from .errors import InputErrors

    return list(e.errors) if isinstance(e, InputErrors) else [e]


def _record_blocks(cfg: dict):
    """``(config path, record block, is vertical)`` for every record a validated config names: a
    single record, each record of a suite (``ground_motion.records[i]``), the vertical
    component, a scene's excitation record."""
    for blk, key in (("ground_motion", "record"), ("ground_motion", "records"), ("ground_motion", "vertical"), ("excitation", "record")):
        v = cfg.get(blk).get(key) if isinstance(cfg.get(blk), dict) else None
        if isinstance(v, dict):
            yield f"{blk}.{key}", v, key == "vertical"
        elif isinstance(v, list):
            yield from ((f"{blk}.{key}[{i}]", r, False) for i, r in enumerate(v) if isinstance(r, dict))


def _rooted(errors: list, root: str, build):
    """``build()``, its errors appended to ``errors`` with their fields under ``root`` (None then)."""
    from .errors import InputErrors, rooted

    try:
        return build()
    except (InputError, InputErrors) as e:
        errors += [rooted(x, root) for x in _as_list(e)]
        return None


def _unique(errors: list) -> list:
    seen, out = set(), []
    for e in errors:
        if (e.field, str(e)) not in seen:
            seen.add((e.field, str(e)))
            out.append(e)
    return out
