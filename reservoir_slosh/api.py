"""The public API: the only place that combines the tiers.

Every function takes domain objects (or plain values), returns plain results
(dicts / dataclasses with unit-suffixed keys) and never prints.
"""

from __future__ import annotations

import math as _math
import time as _time
from pathlib import Path as _Path

import numpy as _np

from .errors import InputError, SolverError
from .geometry import Section
from .rom.modes import METHODS, ModalResult, natural_modes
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


# ---------------------------------------------------------------------- Tier 1 assessment
REFERENCES = [
    "Ono, K., Ogata, M., Scawthorn, C. (2008). Sloshing of water in reservoirs with sloping walls (equivalent tank, eqs. 18-20).",
    "Nigam, N. C., Jennings, P. C. (1969). Calculation of response spectra from strong-motion earthquake records. BSSA 59(2).",
    "Lamb, H. (1932). Hydrodynamics, 6th ed., sec. 257-258 (rectangular and 45-degree V sections).",
]


def build_section(res: dict, base: _Path | None = None) -> Section:
    """Section from a validated ``reservoir`` config block."""
    base = base or _Path(".")
    if res.get("profile"):
        from .profile_io import section_from_profile_file

        fb = res.get("freeboard")
        return section_from_profile_file(base / res["profile"], res["water_level"], fb)
    h = res["depth"]
    tl = res["slope"]
    tr = res["slope"] if res.get("slope_right") is None else res["slope_right"]
    L = res.get("bottom_width")
    if L is None:
        from .geometry import trapezoid_bottom_width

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
    from .motion.readers import read_record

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
        from .units import G as _G

        r = r.scaled_to_pga(rec["scale_to_pga_g"] * _G)
    return r


def build_spectrum(sp: dict, base: _Path | None = None):
    """Design spectrum from a validated ``ground_motion.spectrum`` block."""
    from .motion import design

    base = base or _Path(".")
    t = sp["type"]
    if t == "jra":
        return design.jra(sp["level"], sp["ground"] or "II", sp["zone"])
    if t == "eurocode8":
        return design.eurocode8(sp["agR_g"], sp["ground"] or "B", sp["ec8_type"], sp["importance"])
    if t == "asce7":
        return design.asce7(sp["SDS_g"], sp["SD1_g"], sp["TL_s"])
    return design.read_table(base / sp["file"], sp["damping"], sp["units"])


def dominant_periods(record, n: int = 3, t_min: float = 0.05, t_max: float = 200.0) -> list[float]:
    """Periods [s] of the ``n`` largest peaks of the record's smoothed Fourier amplitude spectrum."""
    a = record.acc
    nfft = 1 << int(_math.ceil(_math.log2(max(8 * a.size, 1024))))
    amp = _np.abs(_np.fft.rfft(a, nfft))
    f = _np.fft.rfftfreq(nfft, record.dt)
    k = max(1, int(round(0.02 / (f[1] - f[0]))))  # 0.02 Hz running mean
    sm = _np.convolve(amp, _np.ones(k) / k, mode="same")
    sel = (f >= 1.0 / t_max) & (f <= 1.0 / t_min)
    idx = _np.flatnonzero(sel)
    if idx.size < 3:
        return []
    s = sm[idx]
    peaks = idx[1:-1][(s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:])]
    peaks = peaks[_np.argsort(sm[peaks])[::-1]]
    out: list[float] = []
    for p in peaks:
        T = 1.0 / f[p]
        if all(abs(T / q - 1) > 0.15 for q in out):
            out.append(float(T))
        if len(out) == n:
            break
    return out


def assess(cfg: dict, base: _Path | None = None) -> dict:
    """Tier 1 assessment of a validated config (see ``docs/tier1.md``).

    Returns a JSON-ready dict with the modes, spectral accelerations, shoreline
    wave heights, freeboard utilisation and verdict, resonance ratios, the
    equivalent-tank comparison, nonlinearity flags and warnings.
    """
    from .motion.spectra import response_spectrum
    from .rom import response as resp

    t0 = _time.perf_counter()
    an = cfg["analysis"]
    g = an["g"]
    zeta = an["damping"]
    section = build_section(cfg["reservoir"], base)
    warnings: list[str] = []
    method = an["mode_method"]
    if method == "table" and not (section.kind == "trapezoid" and section.is_symmetric):
        warnings.append("mode_method table applies to symmetric trapezoids only; exact used")
        method = "exact"
    n_modes = an["modes"] if method != "table" else min(an["modes"], 3)
    modal = natural_modes(section, method, n_modes, g)
    warnings += list(modal.warnings)
    periods = _np.array(modal.period_s)
    eq_modal = natural_modes(section, "equivalent", n_modes, g, reference=modal) if method != "equivalent" else modal

    gm = cfg["ground_motion"]
    record = None
    if gm["spectrum"] is not None:
        spec = build_spectrum(gm["spectrum"], base)

        def sa_at(T):
            v = spec.sa(T, zeta)
            return v.sa_m_s2, v.extrapolated

        gm_out = {"kind": "spectrum", "spectrum": spec.describe()}
        band = spec.plateau_s
        dom: list[float] = []
    else:
        record = load_record(gm["record"], base, cfg["reservoir"]["azimuth_deg"])
        rs_grid = response_spectrum(record, None, zeta)
        i = int(_np.argmax(rs_grid.psa_m_s2))
        band = rs_grid.peak_band()

        def sa_at(T):
            rs = response_spectrum(record, T, zeta)
            return rs.psa_m_s2, _np.zeros(len(rs.period_s), bool)

        dom = dominant_periods(record)
        gm_out = {"kind": "record", "record": record.describe(), "spectrum_peak_period_s": float(rs_grid.period_s[i])}
        if record.duration < periods[0]:
            warnings.append(
                f"the record ({record.duration:.1f} s) is shorter than the first sloshing period ({periods[0]:.1f} s): "
                "the response is governed by the free vibration after the shaking"
            )
    sa, ext = sa_at(periods)
    if _np.any(ext):
        warnings.append(
            "long-period rule used (constant spectral displacement beyond the spectrum's last period "
            f"{spec.t_max:g} s) for mode(s) " + ", ".join(str(k + 1) for k in _np.flatnonzero(ext))
        )
    heights = resp.spectral_wave_heights(modal, sa, an["combination"], g)

    r = cfg["reservoir"]
    fb_l = section.freeboard_left
    fb_r = section.freeboard_right
    ut_l, ut_r, ut = resp.utilisation(heights.left_m, heights.right_m, fb_l, fb_r)
    verdict = resp.verdict(ut, an["marginal_utilisation"])

    modes_out = []
    for k, m in enumerate(modal.modes):
        d = m.to_dict()
        d.update(
            sa_m_s2=float(sa[k]),
            sa_g=float(sa[k] / g),
            long_period_rule=bool(ext[k]),
            wave_height_left_m=heights.modal_left_m[k],
            wave_height_right_m=heights.modal_right_m[k],
            ratio_to_peak_band_low=float(periods[k] / band[0]),
            ratio_to_peak_band_high=float(periods[k] / band[1]),
            in_peak_band=bool(0.8 * band[0] <= periods[k] <= 1.2 * band[1]),
            ratio_to_record_dominant=[float(periods[k] / p) for p in dom],
        )
        modes_out.append(d)

    # the equivalent-tank answer and what it changes
    T_eq = _np.array(eq_modal.period_s)
    sa_eq, _ = sa_at(T_eq)
    h_eq = resp.spectral_wave_heights(eq_modal, sa_eq, an["combination"], g)
    ut_eq = resp.utilisation(h_eq.left_m, h_eq.right_m, fb_l, fb_r)[2]
    comparison = {
        "mode_method": method,
        "period_1_s": float(periods[0]),
        "equivalent_period_1_s": float(T_eq[0]),
        "formula_error_omega_1_pct": float(modal.formula_error_pct[0]),
        "sa_1_m_s2": float(sa[0]),
        "equivalent_sa_1_m_s2": float(sa_eq[0]),
        "sa_change_pct": float(100.0 * (sa_eq[0] / sa[0] - 1.0)) if sa[0] > 0 else None,
        "equivalent_wave_height_m": h_eq.max_m,
        "equivalent_utilisation": ut_eq,
        "equivalent_verdict": resp.verdict(ut_eq, an["marginal_utilisation"]),
    }
    comparison["verdict_changes"] = comparison["equivalent_verdict"] != verdict

    nl = resp.nonlinearity(heights.max_m, section.depth, section.surface_width)
    reasons = []
    if verdict == "EXCEEDS":
        reasons.append("linear wave exceeds the freeboard: Tier 2 gives the overflow volume")
    if verdict in ("MARGINAL", "EXCEEDS") and (nl["steep"] or nl["shallow_nonlinear"]):
        reasons.append("nonlinear wave (H/h or Ursell number above its limit) near the freeboard")
    if verdict in ("MARGINAL", "EXCEEDS") and any(m["in_peak_band"] for m in modes_out[:1]) and record is not None:
        reasons.append("first mode resonant with the record: build-up over many cycles")
    if nl["steep"]:
        warnings.append(f"wave height / depth = {nl['height_over_depth']:.2f} > {resp.STEEPNESS_LIMIT:g}: linear theory is unreliable")
    if nl["shallow_nonlinear"]:
        warnings.append(f"Ursell number {nl['ursell']:.0f} > {resp.URSELL_LIMIT:g}: shallow-water nonlinearity is significant")

    out = {
        "name": cfg.get("name", ""),
        "tier": 1,
        "verdict": verdict,
        "section": section.describe(),
        "ground_motion": gm_out,
        "damping": zeta,
        "combination": an["combination"],
        "mode_method": method,
        "modes": modes_out,
        "wave_height_m": {"left": heights.left_m, "right": heights.right_m, "max": heights.max_m},
        "freeboard_m": {"left": fb_l, "right": fb_r},
        "utilisation": {"left": ut_l, "right": ut_r, "max": ut},
        "margin_m": {"left": fb_l - heights.left_m, "right": fb_r - heights.right_m},
        "marginal_utilisation": an["marginal_utilisation"],
        "freeboard_equivalent_sa_m_s2": (
            float(min(fb_l, fb_r) * g / abs(modal.modes[0].wave_height_factor_right_m)) if modal.modes[0].wave_height_factor_right_m else None
        ),
        "resonance": {"peak_band_s": list(band), "record_dominant_periods_s": dom},
        "method_comparison": comparison,
        "nonlinearity": nl,
        "tier2_recommended": bool(reasons),
        "tier2_reasons": reasons,
        "warnings": warnings,
        "references": REFERENCES,
    }
    if record is not None:
        tail = gm["record"].get("tail_s")
        tail = 3.0 * float(periods[0]) if tail is None else tail
        th = resp.modal_time_history(modal, record.padded(tail).acc, record.dt, zeta, g)
        pk = th.peaks()
        out["time_history"] = {"tail_s": tail, "peak_left_m": pk["left_m"], "peak_right_m": pk["right_m"], "modal_peak_right_m": pk["modal_right_m"]}
        out["_time_history"] = th  # not serialised (renderers use it for plots)
    if r.get("length"):
        out["pond_length_m"] = r["length"]
    out["wall_time_s"] = _time.perf_counter() - t0
    out["_section"] = section
    out["_record"] = record  # the processed record (Tier 2 runs under it; None for a spectrum)
    out["_modal"] = modal
    out["_spectrum_fn"] = sa_at
    return out


def public(result: dict) -> dict:
    """The JSON-serialisable part of a result (drops keys starting with ``_``)."""
    return {k: v for k, v in result.items() if not k.startswith("_")}


# ---------------------------------------------------------------------- Tier 2 engine runs (issue 4)
def simulate(scene: dict, base: _Path | None = None, progress=None) -> dict:
    """Run an SPH scene (validated by :func:`reservoir_slosh.config.load_scene`).

    Returns a JSON-ready summary (resolved settings, identified frequency and
    damping, particles, steps, wall time, maximum density variation) plus
    ``_probes`` (time and elevations near both walls) for the renderers.
    """
    from .sph import solver
    from .sph.identify import first_mode
    from .sph.scene import build_particles

    section = build_section(scene["section"], base)
    res = scene["resolution"]
    h = section.depth
    dx = res["spacing_m"] or h / res["particles_per_depth"]
    modal = natural_modes(section, "exact", max(3, scene["excitation"]["mode"]))
    w1 = modal.omega_rad_s[0]
    T1 = 2 * _math.pi / w1
    ex = scene["excitation"]
    eta0 = None
    if ex["type"] == "free_decay":
        m = modal.modes[ex["mode"] - 1]
        A = ex["amplitude_m"]
        eta0 = lambda x: A * _np.interp(x, m.surface_x_m, m.surface_shape)  # noqa: E731
        excitation = solver.Excitation.none()
        forcing = 0.0
        duration = ex["duration_s"] or 8 * 2 * _math.pi / m.omega_rad_s
    elif ex["type"] == "harmonic":
        excitation = solver.Excitation.harmonic(ex["amplitude_m"], ex["period_s"], ex["duration_s"])
        forcing = ex["duration_s"]
        tail = 6 * T1 if ex["tail_s"] is None else ex["tail_s"]
        duration = forcing + tail
    else:
        rec = load_record(ex["record"], base, scene["section"]["azimuth_deg"])
        excitation = solver.Excitation.from_record(rec)
        forcing = rec.duration
        tail = 6 * T1 if ex["tail_s"] is None else ex["tail_s"]
        duration = forcing + tail
    crest = max(section.freeboard_left, section.freeboard_right)
    P = build_particles(section, dx, crest=max(crest, 2 * dx), eta0=eta0)
    from .sph.settings import from_block, settings_warnings

    settings = from_block(dict(scene["settings"], scheme=scene["scheme"]))
    W = section.surface_width
    xs = _np.array([section.x_left + 0.1 * W, section.x_right - 0.1 * W])
    # elevation = column height minus the still-water column of the same particle lattice (removes the
    # bias of the lattice along sloping banks)
    from .sph import kernels as _K

    still = build_particles(section, dx, crest=max(crest, 2 * dx))
    col0 = _K.column_height(still.x, still.z, _np.full(still.n, 1000.0), 1000.0 * still.vol, still.is_wall, xs, 2.0 * dx)
    pre = settings_warnings(settings, h)
    try:
        r = solver.run(P, settings, excitation, duration, probe_x=xs, depth=h, progress=progress)
    except SolverError as e:
        raise SolverError(str(e) + "".join(f"\nnote: {w}" for w in pre)) from None
    eta = r.probes - col0[None, :]
    fm = first_mode(r.time_s, eta[:, 0], eta[:, 1], w1, t_start=forcing)
    omega, zeta = fm.omega_rad_s, fm.damping_ratio
    flags = pre + r.flags + ([] if fm.identified else [f"omega_1 not identified: {fm.reason}"])
    return {
        "name": scene.get("name", ""),
        "section": section.describe(),
        "resolved": {
            "spacing_m": dx,
            "particles_per_depth": h / dx,
            "h_factor": settings.h_factor,
            "c0_m_s": r.c0,
            "dt_s": r.dt,
            "duration_s": duration,
            "forcing_s": forcing,
            "scheme": settings.scheme,
            "kernel": settings.kernel,
            "alpha": settings.alpha,
            "alpha_w": settings.alpha_w,
            "delta": settings.delta,
            "cfl": settings.cfl,
        },
        "omega_exact_rad_s": w1,
        "omega_identified_rad_s": omega,
        "damping_ratio_identified": zeta,
        "omega_error_pct": None if omega is None else 100 * (omega / w1 - 1),
        "particles": r.particles,
        "fluid_particles": int((~P.is_wall).sum()),
        "steps": r.steps,
        "wall_time_s": r.wall_time_s,
        "max_density_variation": r.max_density_variation,
        "mechanical_energy_change_j_per_m": r.energy_end_j_per_m - r.energy_start_j_per_m,
        "flags": flags,
        "probe_x_m": xs.tolist(),
        "_probes": (r.time_s, eta),
    }
