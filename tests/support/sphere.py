"""The sphere family's config section as the tests build it: the schema's defaults, overridden per test."""

from __future__ import annotations

import copy
import functools
import re

from nofall.artifact import schemas
from support import ROOT

#: A numbers.json key (it becomes a LaTeX macro name).
KEY = re.compile(r"^[a-z][a-z0-9_]*$")


@functools.cache
def schemas_of_the_repository():
    return schemas.load(ROOT / "workflow" / "schemas")


@functools.cache
def _defaults() -> dict:
    sec: dict = {}
    schemas_of_the_repository().validate(sec, "sphere.schema.yaml")  # fills in the defaults
    return sec


def section(**over) -> dict:
    """The schema's default-filled section ``sphere`` with ``over`` merged into each subsection (one level deep)."""
    sec = copy.deepcopy(_defaults())
    for k, v in over.items():
        sec[k] = {**sec[k], **copy.deepcopy(v)} if isinstance(v, dict) else v
    return sec
