"""Parse each JSON-schema file once per process during config validation.

``snakemake.utils.validate`` re-reads and re-parses ``config.schema.yaml`` (pure-Python YAML) for
every ``$ref: "config.schema.yaml#/..."`` a family schema makes: over a hundred parses, seconds of
every snakemake process (a dry run, a test, each job a cluster runs). Caching the parse changes
nothing but the time: the cache is keyed by path and modification time, and each call returns a
deep copy (validate writes ``$id`` into the schema it loads).
"""

from __future__ import annotations

import copy
import functools
import os
from pathlib import Path


def cache_schema_loads() -> None:
    """Wrap ``snakemake.utils._load_configfile`` (the loader validate uses) with a parse cache for
    schema files given by path; config files and open file objects go through unchanged. Idempotent."""
    import snakemake.utils as su

    original = getattr(su, "_load_configfile", None)
    if original is None or getattr(original, "_nofall_cached", False):
        return  # already wrapped, or a snakemake without this loader: validation as is, only slower

    @functools.lru_cache(maxsize=None)
    def parsed(path: str, mtime_ns: int, filetype: str):
        return original(path, filetype=filetype)

    def load(source, filetype="Config"):
        if isinstance(source, (str, Path)) and filetype == "Schema":
            return copy.deepcopy(parsed(str(source), os.stat(source).st_mtime_ns, filetype))
        return original(source, filetype=filetype)

    load._nofall_cached = True
    su._load_configfile = load
