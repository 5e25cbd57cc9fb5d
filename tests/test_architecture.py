"""The layers of docs/architecture.md hold in the code: no upward import, no import cycle.

Every ``import`` of a project module is read from the source (top level and inside functions
alike: a lazy import that dodges a cycle is still a cycle), resolved to its module, and checked
against the layer table below; the module graph must be acyclic.
"""

from __future__ import annotations

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parent.parent / "reservoir_slosh"

#: rank of each top-level component; a module may import only from lower ranks or its own
#: component (within a component, modules form an acyclic graph). Components of equal rank
#: are siblings and never import each other (rom / sph).
RANKS = {
    "__init__": 0, "errors": 0, "jsonio": 0, "data": 0, "units": 1, "provenance": 1, "runfolder": 1, "textio": 1, "limits": 1, "polyline": 1,
    "geometry": 2, "motion": 2, "config": 3, "profile_io": 3,
    "rom": 4, "sph": 4,
    "tier1": 5, "swe": 5,
    "tier2": 6,
    "api": 7,
    "validation": 8,  # the end-to-end cases run the tool through api, as a user would
    "render": 9,
    "workflow": 10,
    "batch": 11,
    "cli": 12,
}  # fmt: skip


def _modules() -> dict[str, Path]:
    out = {}
    for p in PKG.rglob("*.py"):
        rel = p.relative_to(PKG).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(["reservoir_slosh", *parts])] = p
    return out


def _imports(name: str, path: Path, known: set[str]) -> set[str]:
    """Project modules imported by ``name`` (a package's ``from . import x`` resolves to ``x``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    pkg = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            for a in node.names:
                sub = f"{mod}.{a.name}"
                found.add(sub if sub in known else mod)
    return {m for m in found if m in known and m != name}


def _component(mod: str) -> str:
    parts = mod.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _graph():
    mods = _modules()
    known = set(mods)
    return {m: _imports(m, p, known) for m, p in mods.items()}


def test_every_component_has_a_rank():
    missing = {_component(m) for m in _graph()} - set(RANKS)
    assert not missing, f"add these to RANKS (and docs/architecture.md): {sorted(missing)}"


def test_no_upward_or_sideways_import():
    bad = []
    for src, targets in _graph().items():
        cs = _component(src)
        for t in targets:
            ct = _component(t)
            if ct == cs or t == "reservoir_slosh":
                continue
            if RANKS[ct] >= RANKS[cs]:
                bad.append(f"{src} -> {t} (rank {RANKS[cs]} -> {RANKS[ct]})")
    assert not bad, "imports against the layers:\n" + "\n".join(sorted(bad))


def test_no_import_cycle():
    g = _graph()
    state: dict[str, int] = {}
    stack: list[str] = []
    cycles = []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for t in sorted(g[m]):
            if state.get(t) == 1:
                cycles.append(" -> ".join(stack[stack.index(t):] + [t]))
            elif t not in state:
                visit(t)
        stack.pop()
        state[m] = 2

    for m in sorted(g):
        if m not in state:
            visit(m)
    assert not cycles, "import cycles:\n" + "\n".join(cycles)


def test_physics_never_imports_rendering_or_adapters():
    """Physics and engine layers import no yaml, typer, rich or matplotlib (ARCHITECTURE.md)."""
    banned = ("yaml", "typer", "rich", "matplotlib", "distributed")
    bad = []
    for m, p in _modules().items():
        if _component(m) not in ("geometry", "motion", "rom", "sph", "swe", "tier1", "errors", "units", "provenance", "textio", "jsonio"):
            continue
        tree = ast.parse(p.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module or ""] if isinstance(node, ast.ImportFrom) and not node.level else []
            bad += [f"{m} imports {n}" for n in names if n.split(".")[0] in banned]
    assert not bad, "\n".join(bad)


def test_the_engine_struct_and_pair_terms_are_built_and_called_by_keyword():
    """Swapping two floats of kernels.Params (38 fields) or of a pair term's 18-20 scalars would
    compile and run silently wrong; every call site in the package and the tests names its
    arguments instead (keyword calls compile to the same code, numba inlines them)."""
    names = {"Params", "Arrays", "_continuity_pair", "_momentum_pair"}
    bad = []
    for p in [*PKG.rglob("*.py"), *(PKG.parent / "tests").glob("*.py")]:
        tree = ast.parse(p.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Call):
                f = node.func
                name = f.attr if isinstance(f, ast.Attribute) else f.id if isinstance(f, ast.Name) else None
                if name in names and node.args:
                    bad.append(f"{p.name}:{node.lineno} {name}(...) with {len(node.args)} positional argument(s)")
    assert not bad, "\n".join(bad)


def _external_imports(p: Path) -> set[str]:
    tree = ast.parse(p.read_text(encoding="utf-8"))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and not node.level and node.module:
            out.add(node.module.split(".")[0])
    return out


def test_nothing_below_the_cli_imports_typer_or_rich_or_reads_the_environment():
    """docs/architecture.md: the CLI is the only layer that talks to a terminal or reads the
    environment (a Dask worker, which imports batch and below, never loads typer or rich; the
    engine takes its thread count from its caller). Function-level imports count too."""
    bad = []
    for m, p in _modules().items():
        if _component(m) == "cli":
            continue
        bad += [f"{m} imports {n}" for n in _external_imports(p) & {"typer", "rich"}]
        text = p.read_text(encoding="utf-8")
        bad += [f"{m} reads the environment ({w})" for w in ("os.environ", "getenv") if w in text]
    assert not bad, "\n".join(bad)


def test_a_tier2_worker_loads_neither_typer_nor_rich():
    """What a screen's worker process imports to run a pond (the pool's initializer, the task and
    every module the task's workflow loads): no typer, no rich."""
    import subprocess
    import sys

    code = ("import sys; import reservoir_slosh.cli.workers, reservoir_slosh.batch.tier2 as t; "
            "import reservoir_slosh.workflow, reservoir_slosh.api, reservoir_slosh.render.report, reservoir_slosh.render.tier2, "
            "reservoir_slosh.tier2.run, reservoir_slosh.sph.solver; "
            "print(sorted(m for m in ('typer', 'rich') if m in sys.modules))")  # fmt: skip
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=PKG.parent)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]", r.stdout
