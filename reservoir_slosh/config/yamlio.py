"""Reading a YAML input file: any encoding the tool reads, a key given twice refused, and a document
that its aliases expand past ``MAX_VALUES`` values refused before anything walks it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import InputError

#: the most values (mappings, lists and scalars, every alias expanded) a YAML input may hold: a
#: config, a scene or a suite of a hundred records holds a few thousand; a kilobyte of nested
#: aliases (a "billion laughs" document) expands to hundreds of millions, and every walk of it
#: (the checks, the input key's JSON) hung until the memory was gone
MAX_VALUES = 100_000


def read_yaml(path: str | Path, what: str) -> tuple[Any, Path]:
    """The YAML document of ``path`` and its path (``what`` names it in errors). The file may be
    in any encoding :func:`~reservoir_slosh.textio.read_text` accepts; a key given twice in one
    mapping is an error (YAML would silently keep the last)."""
    import yaml

    from ..textio import read_text

    p = Path(path)
    if not p.is_file():
        raise InputError(what, str(p), "an existing YAML file" + (" (this is a folder)" if p.is_dir() else ""))
    text = read_text(p, what)
    try:
        doc = yaml.load(text, Loader=_loader())
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
        where = f"line {mark.line + 1}" if mark else what
        raise InputError(where, getattr(e, "problem", None) or str(e).splitlines()[0], "valid YAML", source=str(p)) from None
    except RecursionError:
        raise InputError(what, "nesting too deep", "a YAML config (docs/config.md)", source=str(p)) from None
    if _exceeds(doc, MAX_VALUES):
        raise InputError(what, f"more than {MAX_VALUES:,} values with its aliases expanded (or an alias inside itself)",
                         f"a YAML file of at most {MAX_VALUES:,} values (docs/config.md)", source=str(p))  # fmt: skip
    return doc, p


def _exceeds(doc: Any, most: int) -> bool:
    """True if ``doc`` holds more than ``most`` values counted as a tree (an alias counted at every
    place it is used; a cycle never ends, so it exceeds any bound): an iterative walk that stops at
    the bound, so it costs at most ``most`` steps whatever the document."""
    stack, n = [doc], 0
    while stack:
        v = stack.pop()
        n += 1
        if n > most:
            return True
        if isinstance(v, dict):
            stack.extend(v.keys())
            stack.extend(v.values())
        elif isinstance(v, list):
            stack.extend(v)
    return False


_LOADER = None


#: YAML 1.2's core-schema forms of the scalars PyYAML resolves by YAML 1.1 rules, which read
#: ``slope: 1:2.5`` unquoted as the base-60 number 62.5 (a bank of 62.5 degrees from the vertical
#: instead of 1:2.5, 68.2 degrees: a wrong section without a word), ``1e7`` as text, and ``no``,
#: ``on``, ``off`` as booleans. Here a number is decimal (an exponent needs no dot), a boolean is
#: true or false, and anything else is text, as YAML 1.2 and every other YAML reader today read them.
_RESOLVERS = {
    "tag:yaml.org,2002:bool": (r"^(?:true|True|TRUE|false|False|FALSE)$", "tTfF"),
    "tag:yaml.org,2002:int": (r"^[-+]?(?:0|[1-9][0-9_]*)$", "-+0123456789"),
    "tag:yaml.org,2002:float": (r"^[-+]?(?:\.[0-9][0-9_]*|[0-9][0-9_]*(?:\.[0-9_]*)?)(?:[eE][-+]?[0-9]+)?$|^[-+]?\.(?:inf|Inf|INF)$|^\.(?:nan|NaN|NAN)$",
                                "-+0123456789."),
}


def _loader():
    """yaml's safe loader with YAML 1.2's numbers and booleans (``_RESOLVERS``), refusing a key
    that appears twice in one mapping."""
    global _LOADER
    if _LOADER is None:
        import re

        import yaml

        class Loader(yaml.SafeLoader):
            pass

        Loader.yaml_implicit_resolvers = {first: [r for r in rs if r[0] not in _RESOLVERS] for first, rs in yaml.SafeLoader.yaml_implicit_resolvers.items()}
        for tag, (pattern, first) in _RESOLVERS.items():
            Loader.add_implicit_resolver(tag, re.compile(pattern), list(first))

        def mapping(loader, node, deep=False):
            seen = set()
            for key_node, _ in node.value:
                key = loader.construct_object(key_node, deep=deep)
                try:
                    dup = key in seen
                except TypeError:  # an unhashable key: the constructor reports it
                    dup = False
                if dup:
                    raise yaml.constructor.ConstructorError(None, None, f"the key {key!r} is given twice", key_node.start_mark)
                try:
                    seen.add(key)
                except TypeError:
                    pass
            return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)

        Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, mapping)
        _LOADER = Loader
    return _LOADER
