"""The checks that combine fields, or read the files a config names, for every block whose own
fields are valid (assessment configs and SPH scenes)."""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import InputError, InputErrors
from ..motion.design import ground_type
from ..motion.record import MAX_PGA_G
from ..motion.suite import RULES
from ..motion.synthetic import HARMONIC_TABLE_DT_S, MIN_SAMPLES_PER_PERIOD
from ..provenance import file_sha256
from ..units import G
from .schema import SCENE, SCHEMA


def check_cross_fields(cfg: dict, base: Path) -> None:
    """Raise :class:`InputErrors` for every problem of :func:`cross_field_errors`."""
    errs = cross_field_errors(cfg, base, [])
    if errs:
        raise InputErrors(errs)


def clean(errors: list, path: str) -> bool:
    """True if none of ``errors`` is at ``path`` or below it (a field or a list's entry, ``path[i]``)."""
    return not any(e.field == path or e.field.startswith((path + ".", path + "[")) for e in errors)


def _complete(cfg: dict, key: str, schema: dict, errors: list, path: str | None = None):
    """The block ``cfg[key]`` if it validated into a full mapping with no errors of its own, else None."""
    blk = cfg.get(key)
    path = path or key
    if not isinstance(blk, dict) or not clean(errors, path) or set(blk) != set(schema):
        return None
    return blk


def cross_field_errors(cfg: dict, base: Path, errors: list) -> list[InputError]:
    """The checks of an assessment config that involve several fields or the files it names
    (relative to ``base``), for every block with no field errors (``errors``)."""
    errs: list[InputError] = []
    r = _complete(cfg, "reservoir", SCHEMA["reservoir"].sub, errors)
    if r is not None:
        errs += _section_errors(r, base, "reservoir")
    gm = cfg.get("ground_motion")
    if isinstance(gm, dict) and clean(errors, "ground_motion"):
        given = [k for k in ("spectrum", "record", "records") if gm.get(k) is not None]
        if len(given) != 1:
            errs.append(InputError("ground_motion", " and ".join(given) if given else "none of spectrum/record/records",
                                   "exactly one of spectrum, record or records (a suite)"))  # fmt: skip
    gsub = SCHEMA["ground_motion"].sub
    if isinstance(gm, dict):
        sp = _complete(gm, "spectrum", gsub["spectrum"].sub, errors, "ground_motion.spectrum")
        if sp is not None:
            errs += _spectrum_errors(sp, base, "ground_motion.spectrum")
        rec = _complete(gm, "record", gsub["record"].sub, errors, "ground_motion.record")
        if rec is not None:
            errs += _record_errors(rec, base, "ground_motion.record", "the config")
        errs += suite_errors(gm, base, errors, "the config")
        if gm.get("scale") is not None and gm.get("records") is None:
            errs.append(InputError("ground_motion.scale", "given without a suite", "ground_motion.records (scaling to a target is for a suite)"))
        vert = _complete(gm, "vertical", gsub["vertical"].sub, errors, "ground_motion.vertical")
        if vert is not None:
            if gm.get("record") is None:
                errs.append(InputError("ground_motion.vertical", "given without a horizontal record", "ground_motion.record as well"))
            errs += _record_errors(vert, base, "ground_motion.vertical", "the config")
    t2 = _complete(cfg, "tier2", SCHEMA["tier2"].sub, errors)
    if t2 is not None:
        if t2["min_particles_per_depth"] > t2["max_particles_per_depth"]:
            errs.append(InputError("tier2.min_particles_per_depth", t2["min_particles_per_depth"],
                                   f"<= tier2.max_particles_per_depth ({t2['max_particles_per_depth']:g})"))  # fmt: skip
        if t2["stations_x_m"] is not None and not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in t2["stations_x_m"]):
            errs.append(InputError("tier2.stations_x_m", t2["stations_x_m"], "a list of numbers (m)"))
    return errs


def suite_errors(gm: dict, base: Path, errors: list, relative_to: str) -> list[InputError]:
    """The checks of a ``ground_motion`` block's suite (``records``, ``suite_rule``, ``scale``) that
    involve several fields or its files (relative to ``base``, named ``relative_to`` in the
    messages), for every part with no field errors (``errors``): each record's, the count its rule
    needs, no record's own scaling beside a scale block, the scale's target and period range, no
    vertical record. A config's checks (:func:`cross_field_errors`) and a suite file's
    (``config.suite_file``) are these."""
    errs: list[InputError] = []
    suite = gm.get("records")
    if isinstance(suite, list) and clean(errors, "ground_motion.records"):
        for i, rec_i in enumerate(suite):
            errs += _record_errors(rec_i, base, f"ground_motion.records[{i}]", relative_to)
        errs += _repeated_record_errors(suite, base)
        rule = gm.get("suite_rule") or "ec8"
        if rule in RULES:  # an unknown rule is the field's own error (its choices)
            errs += suite_count_errors(len(suite), rule)
        if gm.get("scale") is not None:
            for i, rec_i in enumerate(suite):
                for k in ("scale_to_pga", "scale_to_pga_g"):
                    if isinstance(rec_i, dict) and rec_i.get(k) is not None:
                        errs.append(InputError(f"ground_motion.records[{i}].{k}", rec_i[k], "not given with ground_motion.scale "
                                               "(the scale block sets every record's factor)"))  # fmt: skip
        if gm.get("vertical") is not None:
            errs.append(InputError("ground_motion.vertical", "given with a suite", "a single ground_motion.record (a suite is Tier 1 only)"))
    sc = gm.get("scale")
    if isinstance(sc, dict) and clean(errors, "ground_motion.scale"):
        tgt = _complete(sc, "target", SCHEMA["ground_motion"].sub["scale"].sub["target"].sub, errors, "ground_motion.scale.target")
        if tgt is not None:
            errs += _spectrum_errors(tgt, base, "ground_motion.scale.target")
        ps = sc.get("periods_s")
        if ps is not None and not (isinstance(ps, list) and len(ps) == 2 and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in ps)
                                   and 0 < ps[0] < ps[1]):  # fmt: skip
            errs.append(InputError("ground_motion.scale.periods_s", ps, "[T_min, T_max] with 0 < T_min < T_max (s)"))
    return errs


def _repeated_record_errors(suite: list, base: Path) -> list[InputError]:
    """A record of a suite that repeats an earlier one: the same files' contents (wherever they
    lie) and every other field alike. Seven copies of one record made an EC8 suite whose mean is
    that record's answer, where the code asks for the mean of 7 records only because they differ
    (EN 1998-1 4.3.3.4.3; with fewer, the most unfavourable)."""
    errs: list[InputError] = []
    first: dict = {}
    for i, rec in enumerate(suite):
        if not isinstance(rec, dict):
            continue
        files = [(base / rec[k]) for k in ("file", "file_2") if rec.get(k) is not None]
        if not all(f.is_file() for f in files):
            continue  # a missing file is its field's own error
        key = (tuple(file_sha256(f) for f in files), repr(sorted((k, repr(v)) for k, v in rec.items() if k not in ("file", "file_2"))))
        if key in first:
            errs.append(InputError(f"ground_motion.records[{i}]", rec.get("file"), f"a record other than records[{first[key]}] (the same "
                                   "file content and fields: a suite's rule counts distinct records)"))  # fmt: skip
        else:
            first[key] = i
    return errs


def refuse_suite(cfg: dict, expected: str) -> None:
    """Bad input (exit 2) where a validated config's record suite cannot be taken (``expected``: what can)."""
    recs = cfg["ground_motion"].get("records")
    if recs:
        raise InputError("ground_motion.records", f"a suite of {len(recs)} records", expected)


def suite_count_errors(n: int, rule: str) -> list[InputError]:
    """A suite of ``n`` records against the least its combination ``rule`` accepts (motion.suite.RULES)."""
    least = RULES[rule].least
    if n >= least:
        return []
    return [InputError("ground_motion.records", f"{n} record(s)", f"at least {least} for suite_rule {rule} ({RULES[rule].source})")]


def _section_errors(r: dict, base: Path, path: str) -> list[InputError]:
    errs = []
    if r["profile"] is None:
        if r["depth"] is None:
            errs.append(InputError(f"{path}.depth", "missing", f"given (> 0 m) unless {path}.profile is used"))
        if (r["bottom_width"] is None) == (r["surface_width"] is None):
            errs.append(InputError(f"{path}.bottom_width", "both or neither of bottom_width/surface_width", "exactly one of them"))
    else:
        if r["water_level"] is None:
            errs.append(InputError(f"{path}.water_level", "missing", f"given with {path}.profile"))
        if not (base / r["profile"]).is_file():
            errs.append(InputError(f"{path}.profile", r["profile"], "an existing file (relative to the config)"))
    return errs


#: the ground types of each spectrum that has them
GROUND_TYPES = {"jra": ("I", "II", "III"), "eurocode8": ("A", "B", "C", "D", "E")}


def _spectrum_errors(sp: dict, base: Path, path: str) -> list[InputError]:
    errs = []
    t = sp["type"]
    need = {"eurocode8": ["agR_g"], "asce7": ["SDS_g", "SD1_g", "TL_s"], "table": ["file"], "jra": []}[t]
    for k in need:
        if sp[k] is None:
            errs.append(InputError(f"{path}.{k}", "missing", f"given for type {t}"))
    if t in GROUND_TYPES and sp["ground"] is not None:
        if ground_type(t, sp["ground"]) not in GROUND_TYPES[t]:
            errs.append(InputError(f"{path}.ground", sp["ground"], f"one of {', '.join(GROUND_TYPES[t])} for type {t}"))
    if t == "table" and sp["file"] and not (base / sp["file"]).is_file():
        errs.append(InputError(f"{path}.file", sp["file"], "an existing file (relative to the config)"))
    return errs


def _record_errors(rec: dict, base: Path, path: str, relative_to: str) -> list[InputError]:
    errs = []
    for k in ("file", "file_2"):
        if k in rec and rec[k] is not None and not (base / rec[k]).is_file():
            errs.append(InputError(f"{path}.{k}", rec[k], f"an existing file (relative to {relative_to})"))
    if rec["scale_to_pga"] is not None and rec["scale_to_pga_g"] is not None:
        errs.append(InputError(f"{path}.scale_to_pga", "both scale_to_pga and scale_to_pga_g", "only one of them"))
    bp = rec["bandpass_hz"]
    if bp is not None and not (len(bp) == 2 and all(v is None or (_is_number(v) and v > 0) for v in bp)):
        errs.append(InputError(f"{path}.bandpass_hz", bp, "[f_low, f_high] in Hz (either may be null)"))
    az = rec["components_azimuth_deg"]
    if az is not None and not (len(az) == 2 and all(_is_number(v) and math.isfinite(v) for v in az)):
        errs.append(InputError(f"{path}.components_azimuth_deg", az, "two azimuths in degrees"))
    errs += _window_errors(rec, path)
    return errs


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _window_errors(rec: dict, path: str) -> list:
    w = rec.get("window_s")
    if w is None:
        return []
    ok = len(w) == 2 and all(_is_number(v) and math.isfinite(v) for v in w) and 0 <= w[0] < w[1]
    return [] if ok else [InputError(f"{path}.window_s", w, "[t_start, t_end] with 0 <= t_start < t_end (s)")]


def scene_cross_field_errors(cfg: dict, base: Path, errors: list) -> list[InputError]:
    """The checks of a scene that involve several fields or the files it names."""
    errs: list[InputError] = []
    sec = _complete(cfg, "section", SCENE["section"].sub, errors)
    if sec is not None:
        errs += _section_errors(sec, base, "section")
        if sec["freeboard"] is None:
            errs.append(InputError("section.freeboard", "missing", "given (m): the walls reach the crest"))
    res = _complete(cfg, "resolution", SCENE["resolution"].sub, errors)
    depth = sec.get("depth") if sec is not None and sec.get("profile") is None else None
    if res is not None and _is_number(res.get("spacing_m")) and _is_number(depth) and depth > 0 and not depth / res["spacing_m"] >= 4:
        # at least the 4 particles over the depth that particles_per_depth allows; a fine spacing is the cost guard's to refuse, with its estimate
        errs.append(InputError("resolution.spacing_m", res["spacing_m"], f"at most {depth / 4:.3g} m (4 particles over the {depth:g} m depth)"))
    ex = _complete(cfg, "excitation", SCENE["excitation"].sub, errors)
    if ex is not None:
        if ex["type"] == "free_decay" and ex["amplitude_m"] is None:
            errs.append(InputError("excitation.amplitude_m", "missing", "given for free_decay (m)"))
        if ex["type"] == "free_decay" and _is_number(ex["amplitude_m"]) and _is_number(depth) and ex["amplitude_m"] >= depth:
            errs.append(InputError("excitation.amplitude_m", ex["amplitude_m"], f"below the depth ({depth:g} m): the initial wave's trough would lie under the bed"))
        if ex["type"] == "harmonic":
            for k in ("amplitude_m", "period_s", "duration_s"):
                if ex[k] is None:
                    errs.append(InputError(f"excitation.{k}", "missing", "given for harmonic"))
            errs += _harmonic_errors(ex)
        if ex["type"] == "record":
            if ex["record"] is None:
                errs.append(InputError("excitation.record", "missing", "a record block for type record"))
            else:
                errs += _record_errors(ex["record"], base, "excitation.record", "the scene")
    return errs


def _harmonic_errors(ex: dict) -> list[InputError]:
    """A harmonic table motion's period against its acceleration table (at least
    ``MIN_SAMPLES_PER_PERIOD`` samples of ``HARMONIC_TABLE_DT_S`` per period: a shorter period is
    aliased into another motion) and its acceleration amplitude ``A (2 pi / T)^2`` against the
    records' plausibility bound (``MAX_PGA_G``)."""
    A, T = ex["amplitude_m"], ex["period_s"]
    if not (_is_number(A) and _is_number(T) and A > 0 and T > 0):
        return []  # the fields' own checks say what is wrong
    lo = MIN_SAMPLES_PER_PERIOD * HARMONIC_TABLE_DT_S
    if T < lo:
        return [InputError("excitation.period_s", T, f">= {lo:g} s ({MIN_SAMPLES_PER_PERIOD} samples per period of the motion's {HARMONIC_TABLE_DT_S * 1e3:g} ms table)")]
    most = MAX_PGA_G * G * (T / (2 * math.pi)) ** 2
    if A > most:
        return [InputError("excitation.amplitude_m", A, f"at most {most:.4g} m at a period of {T:g} s (a table acceleration A (2 pi / T)^2 of at most {MAX_PGA_G:g} g)")]
    return []
