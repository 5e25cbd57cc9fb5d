"""Assessment configuration: the documented YAML schema, validated all at once.

Every field has a unit, a default and a range (:mod:`.schema` is the single source;
``docs/config.md`` is generated from it by ``reservoir-slosh schema``). Unknown keys are
rejected. All problems are collected and reported together, each with its path, e.g.
``reservoir.depth: must be > 0 m, got -3``.

Modules by job: :mod:`.fields` (the field descriptor and the validation of one block),
:mod:`.schema` (the schemas), :mod:`.checks` (checks across fields and of the files a config
names), :mod:`.loading` (reading YAML and validating it in one pass), :mod:`.keys` (the input
key of a run: every input, files' contents included), :mod:`.markdown` (``docs/config.md``).
"""

from .checks import check_cross_fields, clean, cross_field_errors, refuse_suite, scene_cross_field_errors
from .fields import REMOVED, REQUIRED, F, parse_threads, validate_block
from .keys import KEY_FILE, InputKey, key_of, read_key
from .loading import collect, load, load_any, load_scene, refuse_other_files, validate
from .suite_file import is_suite, suite_block
from .yamlio import read_yaml
from .markdown import schema_markdown
from .schema import LIMITS, RECORD, SCENE, SCHEMA, SPECTRUM

__all__ = [
    "F", "KEY_FILE", "InputKey", "LIMITS", "RECORD", "REMOVED", "REQUIRED", "SCENE", "SCHEMA", "SPECTRUM", "check_cross_fields", "clean", "collect",
    "cross_field_errors", "is_suite", "key_of", "load", "load_any", "load_scene", "parse_threads", "read_key", "read_yaml", "refuse_other_files", "refuse_suite", "scene_cross_field_errors", "schema_markdown", "suite_block",
    "validate", "validate_block",
]  # fmt: skip
