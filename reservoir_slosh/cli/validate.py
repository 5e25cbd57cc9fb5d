"""``reservoir-slosh validate``: the validation suite against the paper, exact solutions and data."""

from __future__ import annotations

from pathlib import Path

import typer

from .common import console, handle_errors


@handle_errors
def validate(
    quick: bool = typer.Option(False, "--quick", help="Coarser resolutions (a few minutes on 2 cores); the report states them."),
    out: Path = typer.Option(Path("validation"), "--out", help="Report folder: validation.md, validation.json, figures/."),
    force: bool = typer.Option(False, "--force", help="Write into a non-empty --out that is not a previous report (no file the tool did not write is touched)."),
):
    """Reproduce the paper's four validations (hydrostatic, dam break, rectangular and sloping tanks),
    compare violent and nonlinear flow with experiments (dam-break fronts and wall pressures of
    Martin & Moyce, Koshizuka & Oka and Lobovsky et al.; the surge-forced tank of Faltinsen et al.;
    the shallow-water bores of Bouscasse et al.), chart speed against accuracy and map where each
    method fails."""
    from ..render.validation import write_validation
    from ..runfolder import RunFolder
    from ..validation.suite import run

    folder = RunFolder(out, "validate", force=force)
    con = console(stderr=True)

    def prog(k, n, name):
        con.print(f"[{k}/{n}] {name}", markup=False)

    res = run(quick=quick, progress=prog)
    with folder.staging() as stage:
        write_validation(res, stage)
    c = console()
    h = res["hydrostatic"]
    t2 = res["table2"]["table"]
    c.print(f"hydrostatic max error: Case 1 {h[0]['max_error_pct_of_rho_g_h']:.2f} %, Case 2 {h[1]['max_error_pct_of_rho_g_h']:.2f} % of rho g h")
    c.print("dam break SF error at T = 0.71/1.39/2.10: " + ", ".join(f"{e:+.1f} %" for e in t2["SF_error_pct"]))
    t5 = [abs(x["sph_error_pct"]) for x in res["table5"] if not x.get("failed")]
    nf = sum(1 for x in res["table5"] if x.get("failed"))
    c.print(f"Table 5 ({len(t5)} of 21 tanks ran{f', {nf} blew up' if nf else ''}): mean |omega_1 error| {sum(t5) / len(t5):.2f} %, max {max(t5):.2f} %")
    c.print(f"wrote {out}/validation.md, validation.json and figures/ in {res['wall_time_s']:.0f} s")
