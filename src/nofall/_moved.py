"""Old import paths of names that moved to another module (PEP 562 module ``__getattr__``).

The family glue (config checks, row shaping, numbers.json builders) moved from the science modules
to ``nofall.families``; ``from nofall.wazewski import headline_numbers`` must keep working for code
written before the move. An eager re-export would make the science module import its own caller
(``nofall.families.wazewski`` imports ``nofall.wazewski``), a cycle that fails when the family module
is imported first; resolving the name lazily, on first access, keeps imports pointing down.
"""

from __future__ import annotations

import importlib
from typing import Any, Callable, Iterable


def forward(module: str, target: str, names: Iterable[str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` for ``module`` that returns ``target.<name>`` for every moved name."""
    moved = frozenset(names)

    def __getattr__(name: str) -> Any:
        if name in moved:
            return getattr(importlib.import_module(target), name)
        raise AttributeError(f"module {module!r} has no attribute {name!r}")

    __getattr__.target = target  # type: ignore[attr-defined]  # read by tests/test_families.py
    __getattr__.moved_names = moved  # type: ignore[attr-defined]
    return __getattr__
