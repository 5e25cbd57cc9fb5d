"""The documented schemas: an assessment config (``SCHEMA``) and an SPH scene (``SCENE``), with
their shared blocks. Every field has a unit, a default and a range; ``docs/config.md`` is generated
from these by ``reservoir-slosh schema``."""

from __future__ import annotations

from ..geometry import LENGTH_RANGE_M
from .fields import REQUIRED, F, between, ge, gt, jra_level, within


RECORD = {
    "file": F("str", REQUIRED, "", "Record file (K-NET/KiK-net, PEER AT2 or columns), relative to the config file.", file=True),
    "file_2": F("str", None, "", "Second horizontal component (for projection onto the section axis).", file=True),
    "components_azimuth_deg": F("list", [0.0, 90.0], "deg", "Azimuths of file and file_2 (clockwise from north)."),
    "format": F("choice", "auto", "", "File format.", choices=("auto", "knet", "at2", "columns")),
    "units": F("choice", None, "", "Units of a column file (a K-NET or AT2 file states its own; other units given for one are refused); a record above 5 g as read (before any scaling) is refused (its units are the likely mistake).", choices=("g", "gal", "m/s2")),
    "dt": F("number", None, "s", "Time step of a column file without a time column (a file with one takes its step from it: a dt it contradicts, and an uneven time axis, are refused).", within(1e-5, 1.0)),
    "column": F("int", None, "", "0-based acceleration column of a column file.", ge(0)),
    "time_column": F("int", None, "", "0-based time column of a column file.", ge(0)),
    "baseline": F("int", 0, "", "Baseline removal: 0 mean, 1 linear, 2 quadratic.", between(0, 2)),
    "bandpass_hz": F("list", None, "Hz", "Butterworth band-pass [f_low, f_high] (either may be null)."),
    "scale_to_pga": F("number", None, "m/s2", "Scale the (projected) record to this PGA.", gt(0)),
    "scale_to_pga_g": F("number", None, "g", "Scale the (projected) record to this PGA in g.", gt(0)),
    "tail_s": F("number", None, "s", "Free-vibration tail for the time history (default: 3 first-mode periods).", ge(0)),
    "window_s": F("list", None, "s", "Use only [t_start, t_end] of the record (before baseline correction and scaling); inside the record."),
    "taper_s": F("number", 0.0, "s", "Half-cosine taper over this long at each end, after window_s and the baseline: a window cut mid-motion then comes to rest without a step (docs/tier1.md, 'Record processing').", ge(0)),
}


SPECTRUM = {
    "type": F("choice", REQUIRED, "", "Spectrum type.", choices=("jra", "eurocode8", "asce7", "table")),
    "level": F("str", "2-I", "", "JRA: 1, 2-I or 2-II.", jra_level),
    "ground": F("str", None, "", "Ground type: JRA I-III (default II); Eurocode 8 A-E (default B)."),
    "zone": F("choice", "A", "", "JRA zone (c_Z: A 1.0, B 0.85, C 0.7).", choices=("A", "B", "C")),
    "ec8_type": F("int", 1, "", "Eurocode 8 spectrum type 1 or 2.", between(1, 2)),
    "agR_g": F("number", None, "g", "Eurocode 8 reference PGA on rock.", within(0.0, 2.0, True, True)),
    "importance": F("choice", "II", "", "Eurocode 8 importance class.", choices=("I", "II", "III", "IV")),
    "SDS_g": F("number", None, "g", "ASCE 7 S_DS.", within(0.0, 5.0, open_lo=True)),
    "SD1_g": F("number", None, "g", "ASCE 7 S_D1.", within(0.0, 5.0, open_lo=True)),
    "TL_s": F("number", None, "s", "ASCE 7 long-period transition T_L.", within(1.0, 100.0, open_lo=True)),
    "file": F("str", None, "", "Spectrum table file (period [s], Sa), relative to the config file.", file=True),
    "units": F("choice", "g", "", "Units of the table's Sa.", choices=("g", "gal", "m/s2")),
    "damping": F("number", 0.05, "", "Damping ratio the table is given at.", within(0.0, 0.5, True, True)),
}




def _sph_numerics(alpha: tuple, cfl: tuple, c0: str) -> dict:
    """The SPH numerical settings shared by the ``tier2`` block and scene ``settings``
    (``sph.solver.Settings``); the two differ only in their defaults and documentation."""
    return {
        "h_factor": F("number", 2.0, "", "Smoothing length / spacing.", between(1.0, 3.0)),
        "alpha": F("number", alpha[0], "", alpha[1], between(0.0, 1.0)),
        "delta": F("number", 0.1, "", "delta-SPH coefficient.", between(0.0, 1.0)),
        "delta_surface": F("bool", True, "", "The delta-SPH diffusion also where the free surface cuts a particle's kernel (true, the default); "
                           "false: only between particles whose kernel support is complete: still water stays stiller, but shallow or violent flow may lose its stability (docs/sph.md)."),
        "cfl": F("number", cfl[0], "", cfl[1], between(0.01, 3.0)),
        "c0": F("number", 0.0, "m/s", c0, ge(0)),
        "viscosity": F("number", 0.0, "m2/s", "Laminar kinematic viscosity, Monaghan-Cleary-Gingold form (water: 1.0e-6; 0: inviscid, the default; docs/sph.md).", between(0.0, 1.0)),
        "no_slip": F("bool", False, "", "With a viscosity: the walls hold the water's velocity along them at zero (no-slip, Adami et al. 2012); otherwise free slip."),
        "wall_gap": F("number", 0.25, "", "No-penetration gap to the bed / spacing: a particle that would end a step closer to the bed "
                      "is put back and its velocity into the bed removed (0: off; docs/sph.md).", between(0.0, 0.5)),
        "threads": F("threads", "auto", "", "Threads of the SPH run: auto (chosen by measurement as it runs, docs/sph.md) or a number; "
                     "--threads overrides it, RESERVOIR_SLOSH_THREADS applies when it is auto.", keyed=False),
    }


LIMITS = {
    "max_memory_gb": F("number", 4.0, "GB", "Refuse a solve (Tier 1 exact FE or an SPH run) whose estimated peak memory is over this (and always one over the machine's memory).", gt(0)),
    "max_tier1_time_s": F("number", 600.0, "s", "Refuse an exact FE solve whose estimated time is over this.", gt(0)),
    "max_tier2_time_h": F("number", 24.0, "h", "Refuse an SPH run whose estimated time (one core) is over this.", gt(0)),
    "max_disk_gb": F("number", 20.0, "GB", "Refuse an SPH run whose snapshots would take more disk than this.", gt(0)),
}


PROJECT = {
    "project": F("str", "", "", "Project name (the report's cover)."),
    "pond_id": F("str", "", "", "Pond identifier (an inventory's id)."),
    "engineer": F("str", "", "", "Engineer who ran the assessment."),
    "checker": F("str", "", "", "Engineer who checked it."),
    "revision": F("str", "", "", "Revision of the assessment (A, B, 1, ...)."),
    "client": F("str", "", "", "Client or owner of the reservoir."),
    "notes": F("str", "", "", "Free text for the cover."),
}


SCHEMA = {
    "name": F("str", "", "", "A name for the reservoir (shown in reports)."),
    "project": F("map", {}, doc="The report's cover block (docs/reports.md); not an input of the answer.", sub=PROJECT, keyed=False),
    "reservoir": F(
        "map",
        REQUIRED,
        doc="The cross-section.",
        sub={
            "bottom_width": F("number", None, "m", "Bed width L (give this or surface_width).", ge(0)),
            "surface_width": F("number", None, "m", "Free-surface width W at still water.", gt(0)),
            "depth": F("number", None, "m", "Still-water depth h.", gt(0)),
            "slope": F("slope", 0.0, "deg or 1:n", "Wall angle from the vertical (a number: 2.5 is 2.5 degrees, a near-vertical wall, and is warned), or bank slope '1:n' (also 'n割m分': 2割5分 is 1:2.5)."),
            "slope_right": F("slope", None, "deg or 1:n", "Right wall, if different."),
            "freeboard": F("number", REQUIRED, "m", "Crest height above still water.", ge(0)),
            "freeboard_right": F("number", None, "m", "Right crest, if different.", ge(0)),
            "profile": F("str", None, "", "Surveyed bed profile CSV (x, z), instead of a trapezoid; freeboard then defaults to each end point's height above water_level (one above them is warned).", file=True),
            "water_level": F("number", None, "m", "Water level in the profile's datum (with profile)."),
            "length": F("number", None, "m", "Pond length along the embankment (for volumes).", within(0, LENGTH_RANGE_M[1], open_lo=True)),
            "azimuth_deg": F("number", 0.0, "deg", "Azimuth of the section axis (clockwise from north).", between(-360, 360)),
            "crest_width": F("number", 3.0, "m", "Tier 2: crest width; water that crosses it has overflowed.", within(0, LENGTH_RANGE_M[1], open_lo=True)),
            "lid_height": F("number", None, "m", "Tier 2: a lid (cover) this far above still water, over the whole surface.", gt(0)),
        },
    ),
    "ground_motion": F(
        "map",
        REQUIRED,
        doc="Either a design spectrum or a record.",
        sub={
            "spectrum": F("map", None, doc="A design spectrum.", sub=SPECTRUM),
            "record": F("map", None, doc="A ground-motion record.", sub=RECORD),
            "records": F("maplist", None, doc="A suite of records (a list of record blocks) instead of one: Tier 1 assesses each and "
                                              "combines them by suite_rule (docs/tier1.md, Record suites).", sub=RECORD),
            "suite": F("str", None, "", "A suite in a YAML file of its own (its records, suite_rule and scale, the records' files relative "
                       "to it; an assessment config with a suite is one too), instead of records here.", file=True),
            "suite_rule": F("choice", "ec8", "", "How a suite combines: ec8 / asce7-10 (at least 3 records; the mean with 7 or more, "
                            "else the largest), asce7-16 (at least 11; the mean), mean, max.", choices=("ec8", "asce7-10", "asce7-16", "mean", "max")),
            "scale": F("map", None, doc="A suite: scale the records to a target spectrum around T_1 (motion.scaling; docs/tier1.md).", sub={
                "target": F("map", REQUIRED, doc="The target spectrum (the fields of ground_motion.spectrum).", sub=SPECTRUM),
                "periods_s": F("list", None, "s", "The period range [T_min, T_max] (default 0.2-2 T_1; asce7-10: 0.2-1.5 T_1)."),
                "damping": F("number", None, "", "Damping of the spectra compared (default: analysis.damping).", within(0.0, 0.5, True, True)),
                "method": F("choice", "amplitude", "", "amplitude: one factor per record (log least squares), then the suite's mean "
                            "kept >= 90 % of the target.", choices=("amplitude",)),
            }),
            "vertical": F("map", None, doc="Tier 2: vertical component (same fields as record; azimuth ignored).", sub=RECORD),
        },
    ),
    "analysis": F(
        "map",
        {},
        doc="Tier 1 settings.",
        sub={
            "modes": F("modes", "auto", "", "Sloshing modes: auto (3, or 10 / 20 where the modal truncation check finds the short-period modes "
                       "matter, docs/tier1.md) or a number (exactly that many; the check still warns).", lambda _v: "auto, or in [1, 20]"),
            "damping": F("number", 0.005, "", "Sloshing damping ratio (of critical).", between(0.0001, 0.2)),
            "mode_method": F("choice", "exact", "", "Natural-mode method.", choices=("exact", "table", "equivalent")),
            "combination": F("choice", "srss", "", "Modal combination.", choices=("srss", "abs")),
            "marginal_utilisation": F("number", 0.8, "", "Utilisation above which the verdict is MARGINAL.", between(0.1, 1.0)),
            "g": F("number", 9.81, "m/s2", "Gravitational acceleration.", between(9.7, 9.9)),
        },
    ),
    "tier2": F(
        "map",
        {},
        doc="Tier 2 run (SPH, the shallow-water model or both: model); every value left empty is resolved by the documented rule (docs/tier2.md).",
        sub={
            "model": F("choice", "both", "", "The model of the Tier 2 verdict (docs/swe.md). both: SPH, with the shallow-water model beside it "
                       "(about a second; a third height in the tier discrepancy); sph: SPH alone; swe: the shallow-water model alone; auto: the "
                       "shallow-water model where its validity rule holds and its verdict is clear of the thresholds, SPH otherwise.",
                       choices=("both", "sph", "swe", "auto")),
            "particles_per_depth": F("number", None, "", "Particles over the depth (default: the spacing rule).", between(4, 200)),
            "spacing_m": F("number", None, "m", "Particle spacing (overrides the rule and particles_per_depth).", gt(0)),
            "min_particles_per_depth": F("number", 8, "", "Spacing rule: at least this many particles over the depth.", between(4, 100)),
            "min_particles_over_freeboard": F("number", 2, "", "Spacing rule: at least this many particles over the smaller freeboard.", between(0, 20)),
            "min_particles_over_freeboard_overflow": F("number", 6, "", "Spacing rule where an overflow zone is built: at least this many particles "
                                                       "over the smaller freeboard (the overflow volume's convergence: docs/tier2.md).", between(0, 40)),
            "max_particles_per_depth": F("number", 30, "", "Spacing rule: never finer than this (caps the cost when the freeboard is tiny).", between(4, 400)),
            "resolution": F("choice", "auto", "", "auto: refine while a finer run could change the verdict or the overflow volume (docs/tier2.md); "
                            "fixed: one run by the spacing rule.", choices=("auto", "fixed")),
            "refine_factor": F("number", 1.5, "", "auto: the particles per depth grow by this factor at each refinement.", between(1.2, 3.0)),
            "max_refinements": F("int", 2, "", "auto: at most this many finer runs.", between(0, 5)),
            "overflow_tolerance": F("number", 0.1, "", "auto: refine while the overflow volume moves more than this fraction between runs.",
                                    between(0.01, 1.0)),
            "tail_s": F("number", None, "s", "Free decay after the record (default: 2 first-mode periods, enough to identify omega_1).", ge(0)),
            "settle_s": F("number", None, "s", "Damped settling before the record (default 0.6 first-mode periods).", ge(0)),
            "stations_x_m": F("list", None, "m", "Extra free-surface stations (x in the section's coordinates: from a trapezoid's centre line, or a profile's own x)."),
            "snapshot_interval_s": F("number", None, "s", "Snapshot interval (default: T_1 / 8, at least 0.02 s)).", gt(0)),
            "checkpoint_interval_s": F("number", 30.0, "s", "Wall-clock time between checkpoints (for --resume).", gt(0), keyed=False),
            "scheme": F("choice", "default", "", "SPH scheme (docs/sph.md).", choices=("default", "paper")),
            **_sph_numerics(
                alpha=(0.01, "Artificial viscosity (a little keeps splashing run-up stable)."),
                cfl=(0.5, "CFL number (measured stable to 1.0, docs/validation.md; 0.5 leaves a factor 2)."),
                c0="Speed of sound (0: automatic, max(20 sqrt(g f), sqrt(g h / 0.008)), tier2.plan.sound_speed).",
            ),
            "overflow_zone": F("choice", "auto", "", "Crest platform + sink: auto (where Tier 1 reaches half the freeboard), both, none.", choices=("auto", "both", "none")),
            "animation": F("bool", False, "", "Write animation.gif from the snapshots.", keyed=False),
            "vtk": F("bool", False, "", "Write the snapshots as VTK files (ParaView).", keyed=False),
        },
    ),
    "limits": F("map", {}, doc="Cost guards: work estimated beyond these is refused before it starts (reservoir_slosh.limits).", sub=LIMITS, keyed=False),
}


# ---------------------------------------------------------------------- SPH scenes (reservoir-slosh simulate)
SCENE = {
    "name": F("str", "", "", "A name for the scene."),
    "section": F("map", REQUIRED, doc="The cross-section (same fields as `reservoir`).", sub=SCHEMA["reservoir"].sub),
    "resolution": F(
        "map",
        {},
        doc="Particle spacing.",
        sub={
            "particles_per_depth": F("int", 20, "", "Particles over the still-water depth.", between(4, 400)),
            "spacing_m": F("number", None, "m", "Particle spacing (overrides particles_per_depth).", gt(0)),
            "pack": F("bool", False, "", "Relax the particles against the walls before the run, as Tier 2 does (removes the still-water drift "
                      "of the lattice on the sloping banks of large sections; docs/sph.md)."),
        },
    ),
    "scheme": F("choice", "default", "", "SPH scheme: default, or paper (Ono et al. 2008; ignores h_factor, alpha, delta).", choices=("default", "paper")),
    "excitation": F(
        "map",
        REQUIRED,
        doc="free_decay, harmonic or record.",
        sub={
            "type": F("choice", REQUIRED, "", "Excitation type.", choices=("free_decay", "harmonic", "record")),
            "amplitude_m": F("number", None, "m", "free_decay: initial surface amplitude (below the depth); harmonic: displacement amplitude (its acceleration A (2 pi / T)^2 at most 5 g).", gt(0)),
            "mode": F("int", 1, "", "free_decay: mode number of the initial surface.", between(1, 5)),
            "period_s": F("number", None, "s", "harmonic: period of the table motion (at least 0.02 s: 20 samples of its 1 ms table).", gt(0)),
            "duration_s": F("number", None, "s", "Forcing duration (free_decay: whole run; default 8 periods).", gt(0)),
            "tail_s": F("number", None, "s", "Free decay after the forcing (default 6 first-mode periods).", ge(0)),
            "record": F("map", None, doc="record: a ground-motion record.", sub=RECORD),
        },
    ),
    "settings": F(
        "map",
        {},
        doc="Numerical settings (docs/sph.md).",
        sub={
            **_sph_numerics(
                alpha=(0.0, "Artificial viscosity."),
                cfl=(0.25, "CFL number (measured stable to 1.0; a warning above)."),
                c0="Speed of sound (0: automatic, 10 x sqrt(2 g h), sph.settings.auto_c0).",
            ),
        },
    ),
    "limits": F("map", {}, doc="Cost guards (same fields as the assessment's limits).", sub=LIMITS, keyed=False),
}
