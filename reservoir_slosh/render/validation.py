"""The validation report (``reservoir-slosh validate``) of the results of
:func:`reservoir_slosh.validation.suite.run`: ``OUT/validation.md`` (every table, with the
paper's numbers beside ours), ``OUT/validation.json`` (every number) and
``OUT/figures/validation_*.png``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .plots import pyplot, save
from .speed_accuracy import chart as sa_chart

def write_validation(res: dict, folder: Path) -> None:
    """validation.md, validation.json and figures/ of a validation run (:func:`reservoir_slosh.validation.suite.run`) into ``folder``.
    The JSON holds every number of the report; the per-particle scatter behind the hydrostatic figure
    (``scatter_*``) is drawn, not stored."""
    folder = Path(folder)
    (folder / "figures").mkdir(parents=True, exist_ok=True)
    _figures(res, folder / "figures")
    (folder / "validation.json").write_text(json.dumps(_without_scatter(res), indent=2, default=float), encoding="utf-8")
    (folder / "validation.md").write_text(markdown(res), encoding="utf-8")


def _without_scatter(v):
    if isinstance(v, dict):
        return {k: _without_scatter(x) for k, x in v.items() if not k.startswith("scatter_")}
    if isinstance(v, list):
        return [_without_scatter(x) for x in v]
    return v


def _figures(res: dict, figs: Path) -> None:
    plt = pyplot()
    import matplotlib.ticker


    # hydrostatic scatter (the paper's Fig. 2)
    fig, axes = plt.subplots(1, 2, figsize=(9, 4))
    for ax, h in zip(axes, res["hydrostatic"]):
        depth, p = np.asarray(h["scatter_depth_m"]), np.asarray(h["scatter_pressure_pa"])
        ax.plot(depth * 1000, p, ".", ms=2, label="SPH")
        d = np.linspace(0, 0.03, 10)
        ax.plot(d * 1000, 1000 * 9.81 * d, "k-", lw=1, label="rho g z")
        ax.set_xlabel("depth [mm]")
        ax.set_ylabel("pressure [Pa]")
        ax.set_title(f"Case {h['case']}: {h['fluid_particles']} particles (paper {h['paper_particles']})", fontsize=9)
        ax.legend(fontsize=8)
    save(fig, figs / "validation_hydrostatic.png")
    # dam break, Table 2 and Martin & Moyce
    t2 = res["table2"]
    mm = res["martin_moyce"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    axes[0].plot(t2["T"], t2["SF"], label="SF (front / H0), SPH")
    axes[0].plot(t2["T"], t2["HT"], label="HT (height at wall / H0), SPH")
    axes[0].plot(t2["table"]["T"], t2["table"]["SF_exp"], "ko", label="paper Table 2, experiment")
    axes[0].plot(t2["table"]["T"], t2["table"]["HT_exp"], "ks", mfc="none")
    axes[0].set_xlabel("T = t sqrt(g / H0)")
    axes[0].set_title("0.025 m square column (paper Table 2)", fontsize=9)
    axes[0].legend(fontsize=8)
    axes[1].plot(mm["T"], mm["Z"], label=f"SPH, {mm['particles_per_height']} per height")
    for name, s in mm["series"].items():
        axes[1].plot(s["T"], s["Z_exp"], "o", ms=4, label=_front_label(name))
    axes[1].set_xlabel("T = t sqrt(2 g / a)")
    axes[1].set_ylabel("Z = front / a")
    axes[1].set_title("2:1 column", fontsize=9)
    axes[1].legend(fontsize=8)
    save(fig, figs / "validation_dam_break.png")
    if "lobovsky" in res:
        _experiment_figure(res, figs)
    # Table 5
    t5 = res["table5"]
    fig, ax = plt.subplots(figsize=(8, 4))
    idx = np.arange(len(t5))
    ax.plot(idx, [r["equivalent_error_pct"] for r in t5], "s-", label="equivalent-tank formula")
    ax.plot(idx, [r["paper_sph_error_pct"] for r in t5], "^-", label="paper's SPH")
    ax.plot(idx, [r["sph_error_pct"] for r in t5], "o-", label="our SPH (free decay)")
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(idx, [f"{r['theta_deg']}/{r['h_m']:g}" for r in t5], rotation=90, fontsize=7)
    ax.set_xlabel("theta [deg] / h [m]  (L = 60 m)")
    ax.set_ylabel("omega_1 error vs exact [%]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, figs / "validation_table5.png")
    # speed vs accuracy: one case per chart, one line per method (render.speed_accuracy)
    freq = ("modes", "free decay")
    for key, fname, ylab, cases, title in (
        ("speed_accuracy_frequency", "validation_speed_accuracy_frequency.png", "|omega_1 error| [%]", freq,
         "omega_1 of the 40-degree tank (1 x 0.5 m): the modes, or a free decay of the first mode"),
        ("speed_accuracy_wave_height", "validation_speed_accuracy_wave_height.png", "|peak height error| [%]", ("harmonic forcing",),
         "Peak wall elevation, rectangle 1 x 0.5 m, 2 cm table motion at 1.6 T_1"),
        ("speed_accuracy_long_wave", "validation_speed_accuracy_long_wave.png", "|omega_1 error| [%]", freq,
         "omega_1 of the example tameike's section (80 x 4 m, 1:2.5; kh_1 = 0.156)"),
    ):  # fmt: skip
        if key in res:
            err_key = "error_pct" if key == "speed_accuracy_wave_height" else "omega_error_pct"
            sa_chart(res[key]["rows"], err_key, ylab, title, figs / fname, cases)
    # equivalent-tank error map
    em = res["equivalent_error_map"]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    E = np.array(em["error_pct"])
    cs = ax.contourf(em["L_over_h"], em["theta_deg"], E, levels=20, cmap="RdBu_r")
    ax.contour(em["L_over_h"], em["theta_deg"], np.abs(E), levels=[2, 5], colors=["k", "k"], linestyles=["--", "-"])
    ax.set_xscale("log")
    ax.set_xlabel("L / h (bottom width / depth)")
    ax.set_ylabel("theta [deg from vertical]")
    ax.set_title("equivalent-tank omega_1 error [%]; dashed |2 %|, solid |5 %|", fontsize=9)
    fig.colorbar(cs, ax=ax)
    save(fig, figs / "validation_equivalent_error_map.png")
    # nonlinearity
    nl = res["nonlinearity_map"]["rows"]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogx([r["H_over_h_linear"] for r in nl], [r["ratio"] for r in nl], "o-")
    ax.axhline(1, color="k", lw=0.8)
    ax.axvline(0.1, color="C3", ls="--", label="Tier 1 flag H/h = 0.1")
    ax.set_xlabel("linear (inviscid) peak H / h")
    ax.set_ylabel("SPH / linear peak")
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())  # the minor labels of a short log axis overlap
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, figs / "validation_nonlinearity.png")


def _front_errors(mm: dict) -> dict:
    """Front errors [%] of the 2:1 column grouped by experiment."""
    by: dict = {}
    for name, s in mm["series"].items():
        by.setdefault(_front_label(name).split(",")[0], []).extend(s["error_pct"])
    return by


def _lobovsky_arrival(r: dict) -> str:
    if "lobovsky" not in r:
        return ""
    s1 = r["lobovsky"]["sensors"]["sensor1"]
    return (f"; the same engine's front reaches the far wall of Lobovsky et al. (2014) at T = {s1['sph']['impact_T']:.2f} against "
            f"{s1['exp']['impact_T']:.2f} measured ({100 * s1['impact_T_error'] / s1['exp']['impact_T']:+.1f} %)")


def _front_label(name: str) -> str:
    return "Koshizuka & Oka 1996" if name.startswith("koshizuka") else f"Martin & Moyce 1952, a = {name[1:]}"


def _experiment_figure(res: dict, figs: Path) -> None:
    """Lobovsky et al. (2014) wall pressures, Faltinsen et al. (2000) and Bouscasse et al. (2013) elevations."""
    plt = pyplot()

    from ..validation.experiments import experimental_data

    lob, fal, bou = res["lobovsky"], res["faltinsen"], res["bouscasse"]
    fig, axes = plt.subplots(3, 2, figsize=(11, 9))
    for ax, name in zip(axes[:, 0], lob["P"]):
        e = experimental_data(f"Lobovsky2014_H300_{name}")
        ax.plot(lob["T"], lob["P"][name], lw=0.8, label=f"SPH, {lob['particles_per_height']} per height")
        ax.plot(e[:, 0], e[:, 1], "k.", ms=3, label="Lobovsky et al. 2014")
        ax.set_ylim(-0.2, 2.5)
        ax.set_ylabel("p / (rho g H)")
        ax.set_title(f"dam break, downstream wall, {name} ({1000 * lob['sensors'][name]['z_m']:g} mm)", fontsize=9)
        ax.legend(fontsize=7)
    axes[-1, 0].set_xlabel("T = t sqrt(g / H)")
    e = experimental_data("Faltinsen2000_fig7_h0.6_T1.3")
    ax = axes[0, 1]
    ax.plot(fal["t_s"], fal["eta_m"], lw=1, label=f"SPH, {fal['particles_per_depth']} per depth")
    if "linear_t_s" in fal:
        ax.plot(fal["linear_t_s"], fal["linear_eta_m"], "g--", lw=0.8, label="linear theory")
    ax.plot(e[:, 0], e[:, 1], "k.", ms=3, label="Faltinsen et al. 2000, Fig. 7")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("elevation 0.05 m from the wall [m]")
    ax.set_title("surge-forced tank, h = 0.6 m, A = 32 mm, T = 1.3 s", fontsize=9)
    ax.legend(fontsize=7)
    e = experimental_data("Bouscasse2013_series5_fig19")
    for ax, lo in ((axes[1, 1], 0.0), (axes[2, 1], 8.5)):
        ax.plot(bou["t_over_T"], bou["eta_m"], lw=1, label=f"SPH, {bou['particles_per_depth']} per depth")
        ax.plot(e[:, 0], e[:, 1], "k.", ms=3, label="Bouscasse et al. 2013, Series 5")
        ax.set_xlim(lo, 11.0)
        ax.set_ylim(-0.03, 0.08)
        ax.set_ylabel("elevation 0.05 m from the wall [m]")
        ax.legend(fontsize=7, loc="upper left")
    axes[1, 1].set_title("shallow-water sloshing with bores, h / L = 0.03", fontsize=9)
    axes[2, 1].set_xlabel("t / T")
    fig.tight_layout()
    save(fig, figs / "validation_experiments.png")


def _extremum_cells(x: dict) -> tuple[str, str, str]:
    """Measured and computed elevation [mm] of a crest or trough, or the phase error [deg] of a
    zero crossing (validation.experiments.compare_extrema rows); "-" where a row has none."""
    if "error_m" in x:
        return f"{1000 * x['eta_exp_m']:.0f}", f"{1000 * x['eta_sph_m']:.0f}", "-"
    return "-", "-", f"{x['phase_error_deg']:+.0f}" if "phase_error_deg" in x else "-"


def _experiments_markdown(r: dict) -> list[str]:
    lob, fal, bou = r["lobovsky"], r["faltinsen"], r["bouscasse"]
    L = ["## Violent and nonlinear flow against experiments", "",
         f"Dam break of Lobovsky et al. (2014) (H = 300 mm, column 600 mm, tank 1610 mm; 2D, {lob['particles_per_height']} particles "
         f"per height), pressure on the downstream wall, P = p / (rho g H) against T = t sqrt(g / H). Impact: P first above 0.15; "
         "quasi-static: mean P over T = 3.5-5.5; second peak: the largest P over T = 5.5-6.6.", "",
         "| sensor | height [mm] | impact T exp. | ours | quasi-static P exp. | ours | second peak T exp. | ours |", "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for name, row in lob["sensors"].items():
        a, b = row["exp"], row["sph"]
        L.append(f"| {name} | {1000 * row['z_m']:g} | {a['impact_T']:.2f} | {b['impact_T']:.2f} ({row['impact_T_error']:+.2f}) | {a['quasi_static_P']:.2f} | "
                 f"{b['quasi_static_P']:.2f} ({row['quasi_static_error_pct']:+.0f} %) | {a['second_peak_T']:.2f} | {b['second_peak_T']:.2f} ({row['second_peak_T_error']:+.2f}) |")  # fmt: skip
    fs = fal["summary"]
    L += ["", f"Surge-forced rectangular tank of Faltinsen et al. (2000), Fig. 7 (L = 1.73 m, h = 0.6 m, x = A cos(2 pi t / T), A = 32 mm, "
          f"T = 1.3 s, from rest; {fal['particles_per_depth']} particles per depth), elevation 0.05 m from the wall over 7.6 forcing periods: "
          f"{fs['extrema']} crests and troughs within {fs['mean_abs_error_pct_of_max']:.0f} % (mean) and {fs['max_abs_error_pct_of_max']:.0f} % (largest) "
          f"of the largest measured elevation ({1000 * fal['max_abs_exp_m']:.0f} mm); {fs['crossings']} zero crossings with a phase error of "
          f"{fs['mean_phase_deg']:+.0f} deg on average ({fs['mean_abs_phase_deg']:.0f} deg mean |.|, {fs['max_abs_phase_deg']:.0f} deg largest); rms "
          f"{1000 * fal['rms_error_m']:.1f} mm ({fal['rms_error_pct_of_max']:.0f} %).", "",
          "| t exp. [s] | kind | elevation exp. [mm] | ours [mm] | linear theory [mm] | phase error, ours (linear) [deg] |", "|---|---|---|---|---|---|"]  # fmt: skip
    lin = {(x["kind"], round(x["t_exp"], 6)): x for x in fal.get("linear_extrema", [])}
    for x in fal["extrema"]:
        y = lin.get((x["kind"], round(x["t_exp"], 6)), {})
        ex, ours, ph = _extremum_cells(x)
        li = _extremum_cells(y)[1] if y else "-"
        ph += f" ({y['phase_error_deg']:+.0f})" if "phase_error_deg" in y else ""
        L.append(f"| {x['t_exp']:.2f} | {x['kind']} | {ex} | {ours} | {li} | {ph} |")
    if "linear_summary" in fal:
        ls = fal["linear_summary"]
        L += ["", f"Linear theory under the same motion (Tier 1's modes, undamped): extrema within {ls['mean_abs_error_pct_of_max']:.0f} % (mean), "
              f"phase {ls['mean_phase_deg']:+.0f} deg on average ({ls['mean_abs_phase_deg']:.0f} deg mean |.|)."]  # fmt: skip
    bs = bou["summary"]
    L += ["", f"Shallow-water sloshing with bores of Bouscasse et al. (2013), Series 5 (L = 1 m, h = 30 mm, x = A sin(w t), A = 70 mm, "
          f"w = 1.231 w_1, T = {bou['period_s']:.3f} s; {bou['particles_per_depth']} particles per depth; "
          f"{'the tank starts at speed A w' if bou['impulsive_start'] else 'from rest'}), elevation 0.05 m from the wall over t/T = 8.5-11:", "",
          "| t/T exp. | kind | elevation exp. [mm] | ours [mm] | phase error [deg] |", "|---|---|---|---|---|"]  # fmt: skip
    for x in bou["extrema"]:
        ex, ours, ph = _extremum_cells(x)
        L.append(f"| {x['t_exp']:.2f} | {x['kind']} | {ex} | {ours} | {ph} |")
    L += ["", f"Bore crests within {bs.get('mean_abs_error_pct_of_max', float('nan')):.0f} % (mean) of the largest measured elevation; "
          f"rms {1000 * bou['rms_error_m']:.1f} mm over the window.", "", "![experiments](figures/validation_experiments.png)", ""]  # fmt: skip
    return L


def markdown(r: dict) -> str:
    load = r.get("load_average")
    load = f" (load average {load[0]:.2f} / {load[1]:.2f} / {load[2]:.2f} at the end)" if load else ""
    L = [f"# Validation report ({r['mode']})", "", f"Generated by `reservoir-slosh validate{' --quick' if r['mode'] == 'quick' else ''}` "
         f"in {r['wall_time_s']:.0f} s on the 2-core machine{load}; resolutions (particles per depth or height): `{json.dumps(r['resolutions'])}`. "
         "`--quick` runs the same cases coarser, and `tests/test_validation.py` runs it in CI "
         "(`python docs/scripts/validation_reports.py` regenerates both reports in docs/); the full-resolution "
         f"report is {'[docs/full/validation.md](full/validation.md)' if r['mode'] == 'quick' else 'this one'}. Reference: Ono, Ogata "
         "& Scawthorn (2008); every number is in `validation.json`. Errors of our SPH are against the exact linear modes (Tier 1 FE), "
         "which are converged to 0.01 %.", ""]  # fmt: skip
    L += [f"## Hydrostatic tank (paper Cases 1-2: L = H = 0.06 m, h = 0.03 m, theta = 20 deg, {r['hydrostatic'][0]['settle_s']:g} s of settling)", "",
          "| case | particles (paper) | max error [% of rho g h] | mean error | target |", "|---|---|---|---|---|"]  # fmt: skip
    for h in r["hydrostatic"]:
        L.append(f"| {h['case']} | {h['fluid_particles']} ({h['paper_particles']}) | {h['max_error_pct_of_rho_g_h']:.2f} | {h['mean_error_pct']:.2f} | 2 |")
    L += ["", "![hydrostatic](figures/validation_hydrostatic.png)", ""]
    t = r["table2"]["table"]
    L += ["## Dam break (paper Table 2: 0.025 m square column, T = t sqrt(g / H0))", "",
          "| T | SF ours | SF exp. | error [%] | HT ours | HT exp. | error [%] |", "|---|---|---|---|---|---|---|"]  # fmt: skip
    for k in range(3):
        L.append(f"| {t['T'][k]} | {t['SF'][k]:.2f} | {t['SF_exp'][k]} | {t['SF_error_pct'][k]:+.1f} | {t['HT'][k]:.2f} | {t['HT_exp'][k]} | {t['HT_error_pct'][k]:+.1f} |")
    mm = r["martin_moyce"]
    by = _front_errors(mm)
    L += ["", f"2:1 column, {mm['particles_per_height']} particles per height, front error for T <= 3 (target 5 %): "
          + "; ".join(f"{k} {min(v):+.1f} to {max(v):+.1f} %" for k, v in by.items()) + ".", "", "![dam break](figures/validation_dam_break.png)", ""]  # fmt: skip
    L += ["## Rectangular tanks (paper Table 4)", "", "| tank | scheme | theory (paper) | paper SPH (sweep) | ours, free decay | ours, sine sweep | damping (free decay) |",
          "|---|---|---|---|---|---|---|"]  # fmt: skip
    for row in r["table4"]:
        fd = row["free_decay"]
        sw = row.get("sine_sweep")
        sws = f"{sw['omega_rad_s']:.4g} ({sw['error_pct']:+.2f} %)" if sw else "-"
        L.append(f"| {row['L_m']:g} x {row['h_m']:g} m | {row['scheme']} | {row['theory_paper']} | {row['paper_sph']} | {fd['omega_rad_s']:.4g} ({fd['error_pct']:+.2f} %) | {sws} | {100 * fd['damping_ratio']:.2f} % |")
    L += ["", "## Sloping-wall tanks (paper Table 5, L = 60 m), omega_1 [rad/s]", "",
          "| theta | h [m] | equivalent | exact | ours (SPH) | paper SPH | equivalent err [%] | ours err [%] | paper err [%] |", "|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for x in r["table5"]:
        sph = "blow-up" if x.get("failed") else f"{x['omega_sph']:.4f}"
        err = "-" if x.get("failed") else f"{x['sph_error_pct']:+.2f}"
        L.append(f"| {x['theta_deg']} | {x['h_m']:g} | {x['omega_equivalent']:.4f} | {x['omega_exact']:.4f} | {sph} | {x['omega_paper_sph']:.3f} | "
                 f"{x['equivalent_error_pct']:+.2f} | {err} | {x['paper_sph_error_pct']:+.2f} |")  # fmt: skip
    ok5 = [x for x in r["table5"] if not x.get("failed")]
    ours = np.array([abs(x["sph_error_pct"]) for x in ok5])
    paper = np.array([abs(x["paper_sph_error_pct"]) for x in r["table5"]])
    fails = [x for x in r["table5"] if x.get("failed")]
    L += ["", f"Mean |error|: ours {ours.mean():.2f} % (max {ours.max():.2f} %) over {len(ok5)} tanks, the paper's SPH {paper.mean():.2f} % (max {paper.max():.2f} %)."
          + (f" **{len(fails)} run(s) blew up**: " + "; ".join(f"{x['theta_deg']} deg / {x['h_m']:g} m: {x['failed']}" for x in fails) if fails else ""), "",
          "![table 5](figures/validation_table5.png)", ""]  # fmt: skip
    L += ["## Speed against accuracy", "", f"Frequency (40 deg tank, 1 x 0.5 m; reference: exact FE at resolution 10, omega_1 = "
          f"{r['speed_accuracy_frequency']['omega_reference_rad_s']:.5f} rad/s; a free decay's damping is the identified one, "
          "the water being inviscid: none is right):", "", "| method | wall time [s] | omega_1 error [%] | damping [% of critical] |", "|---|---|---|---|"]  # fmt: skip
    for x in r["speed_accuracy_frequency"]["rows"]:
        if x.get("failed"):
            L.append(f"| {x['method']} | failed | {x['failed']} | |")
            continue
        d = x.get("damping_ratio")
        L.append(f"| {x['method']} | {x['wall_time_s']:.3g} | {x['omega_error_pct']:+.3f} | {'' if d is None else f'{100 * d:.2f}'} |")
    wh = r["speed_accuracy_wave_height"]
    L += ["", f"Peak wall elevation (rectangle 1 x 0.5 m, 2 cm table motion at 1.6 T_1; reference: {wh['reference']}, {wh['reference_peak_m']:.4f} m):", "",
          "| method | wall time [s] | peak [m] | error [%] |", "|---|---|---|---|"]  # fmt: skip
    for x in wh["rows"]:
        L.append(f"| {x['method']} | {x['wall_time_s']:.3g} | {x['peak_m']:.4f} | {x['error_pct']:+.2f} |")
    L += ["", "Each chart draws one case (the sine sweep is in the table only), one line per method over its resolutions, "
          "and the Pareto front (dashed: the fastest method for each accuracy). PySPH beside ours on the frequency case, from the "
          "same particles: docs/sph.md, \"Speed against accuracy beside PySPH\" (`benchmarks/speed_accuracy_peer.py`).", "",
          "![frequency](figures/validation_speed_accuracy_frequency.png) ![wave height](figures/validation_speed_accuracy_wave_height.png)", ""]  # fmt: skip
    lw = r.get("speed_accuracy_long_wave")
    if lw is not None:
        L += [f"Frequency on a long-wave section (the example tameike, 80 x 4 m, 1:2.5; kh_1 = 0.156, inside the shallow-water model's validity "
              f"rule; reference: exact FE at resolution 10, omega_1 = {lw['omega_reference_rad_s']:.5f} rad/s; no SPH, whose free decay there costs "
              "minutes):", "", "| method | wall time [s] | omega_1 error [%] |", "|---|---|---|"]  # fmt: skip
        L += [f"| {x['method']} | {x['wall_time_s']:.3g} | {x['omega_error_pct']:+.3f} |" for x in lw["rows"]]
        L += ["", "![long-wave frequency](figures/validation_speed_accuracy_long_wave.png)", ""]
    L += ["## Where methods fail", "", "![equivalent error](figures/validation_equivalent_error_map.png)", "",
          "SPH stability (rectangle 1 x 0.5 m, 10 per depth, 1 s of free decay), one factor at a time:", "", "| factor | value | stable | note |", "|---|---|---|---|"]  # fmt: skip
    for k, lab in (("cfl", "CFL"), ("c0_factor", "c0 / sqrt(2 g h)"), ("alpha", "alpha")):
        for x in r["stability_map"][k]:
            note = f"density variation {100 * x['max_density_variation']:.2f} %" if x["stable"] else x["cause"].split(";")[0]
            L.append(f"| {lab} | {x['value']:g} | {'yes' if x['stable'] else 'no'} | {note} |")
    L += ["", "Linear theory (the exact modes, inviscid as the engine) vs SPH (alpha 0.01) peak as the forcing grows (0.9 T_1):", "", "| table amplitude [m] | linear H/h | SPH / linear |", "|---|---|---|"]
    for x in r["nonlinearity_map"]["rows"]:
        L.append(f"| {x['amplitude_m']:g} | {x['H_over_h_linear']:.3f} | {x['ratio']:.3f} |")
    L += ["", "![nonlinearity](figures/validation_nonlinearity.png)", ""]
    if "lobovsky" in r:
        L += _experiments_markdown(r)
    L += _gaps(r)
    return "\n".join(L) + "\n"


def _gaps(r: dict) -> list[str]:
    """Where we are worse than the paper, an anchor or a target (computed from this run's numbers)."""
    out = ["## Where we are worse than the paper, an anchor or a target", ""]
    h = max(x["max_error_pct_of_rho_g_h"] for x in r["hydrostatic"])
    if h > 2:
        out.append(f"* Hydrostatic pressure: max error {h:.1f} % of rho g h near the sloping shoreline (issue 4 asks 2 %; the paper's code "
                   "failed at the bottom corners, ours is worst at the shoreline wedge).")  # fmt: skip
    sf = r["table2"]["table"]["SF_error_pct"]
    if max(abs(e) for e in sf) > 7:
        out.append(f"* Dam-break front (Table 2): {min(sf):+.1f} to {max(sf):+.1f} % ahead of the experiment; the paper reports about 7 %. "
                   "The front of a free-slip WCSPH surge runs ahead of experiments that have bed friction and a gate; "
                   + "; ".join(f"{k}: {min(v):+.1f} to {max(v):+.1f} %" for k, v in _front_errors(r["martin_moyce"]).items())
                   + " (issue 4 asks 5 %)" + _lobovsky_arrival(r) + ".")  # fmt: skip
    for x in r["table4"]:
        paper_err = 100 * (x["paper_sph"] / x["theory_paper"] - 1)
        ours = x["free_decay"]["error_pct"]
        if abs(ours) > abs(paper_err):
            out.append(f"* Table 4 {x['L_m']:g} x {x['h_m']:g} m ({x['scheme']} scheme): free decay {ours:+.2f} % against the paper's {paper_err:+.2f} %.")
    for x in r["speed_accuracy_frequency"]["rows"]:
        if x.get("failed"):
            out.append(f"* Speed-accuracy tank (40 deg): {x['method']} blew up ({x['failed']}).")
    ok5 = [x for x in r["table5"] if not x.get("failed")]
    for x in r["table5"]:
        if x.get("failed"):
            out.append(f"* Table 5 {x['theta_deg']} deg / {x['h_m']:g} m: the SPH run blew up ({x['failed']}).")
    ours5 = [abs(x["sph_error_pct"]) for x in ok5]
    paper5 = [abs(x["paper_sph_error_pct"]) for x in ok5]
    worse = [x for x in ok5 if abs(x["sph_error_pct"]) > abs(x["paper_sph_error_pct"])]
    out.append(f"* Table 5: ours is worse than the paper's SPH on {len(worse)} of 21 tanks at this resolution "
               f"(mean |error| ours {np.mean(ours5):.2f} %, paper {np.mean(paper5):.2f} %).")  # fmt: skip
    out.append("* Throughput: `python benchmarks/sph_throughput.py` measures it idle and under load (the values, with the load, are in docs/sph.md).")
    return out + [""]
