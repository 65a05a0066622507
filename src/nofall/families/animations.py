"""The animations' config checks (workflow/rules/animations.smk): each case they draw must exist.

The animations are drawn from the periodic and Ważewski tables, so ``animations.cases`` names cases of
section ``periodic``, ``animations.survivor_pair.case`` / ``animations.exit_map.cases`` cases of
section ``wazewski`` and ``animations.sphere_survivor.case`` a case of ``sphere.wazewski``. Checked when
the workflow starts, before any job.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any


def _require_cases(key: str, names: Iterable[str], section: str, cases: Iterable[str]) -> None:
    known = sorted(cases)
    for name in names:
        if name not in known:
            raise ValueError(
                f"config animations.{key}: {name!r} is not a case of section {section} (its cases: {', '.join(known)})"
            )


def check_section(animations: Mapping[str, Any], periodic: Iterable[str], wazewski: Iterable[str],
                  sphere: Iterable[str]) -> None:
    """Raise ValueError naming the key of the first animation case that is not a case of its source
    section (``periodic``, ``wazewski``, ``sphere``: the case names of sections periodic, wazewski and
    sphere.wazewski)."""
    periodic, wazewski = list(periodic), list(wazewski)
    _require_cases("cases", animations["cases"], "periodic", periodic)
    _require_cases("survivor_pair.case", [animations["survivor_pair"]["case"]], "wazewski", wazewski)
    _require_cases("exit_map.cases", animations["exit_map"]["cases"], "wazewski", wazewski)
    _require_cases("sphere_survivor.case", [animations["sphere_survivor"]["case"]], "sphere.wazewski", sphere)
