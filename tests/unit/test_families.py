"""The family glue in nofall.families: one module per result family, imports point down.

The science modules (nofall.science.wazewski, ...) hold the mathematics; nofall.families.<family> holds the
config checks, the table rows and the numbers.json builders.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest
from support import ROOT

SRC = ROOT / "src" / "nofall"

#: science module -> its family module
FAMILY_OF = {
    "nofall.science.wazewski": "nofall.families.wazewski",
    "nofall.science.sweeps": "nofall.families.sweeps",
    "nofall.science.equilibria": "nofall.families.equilibria",
    "nofall.science.uniqueness": "nofall.families.uniqueness",
    "nofall.science.continuity": "nofall.families.continuity",
    "nofall.science.validation": "nofall.families.validation",
    "nofall.science.periodic": "nofall.families.periodic",
    "nofall.science.stribeck_survival": "nofall.families.friction",
    "nofall.science.sphere_validation": "nofall.families.sphere",
    "nofall.science.sphere_never_fall": "nofall.families.sphere_survivors",
    "nofall.science.sphere_sweeps": "nofall.families.sphere_sweeps",
}


def _path(module: str) -> Path:
    return ROOT / "src" / Path(*module.split(".")).with_suffix(".py")


def _imported_modules(tree: ast.AST) -> set[str]:
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
            out.update(f"{node.module}.{a.name}" for a in node.names)
    return out


#: Family modules over nofall.rigorous rather than a science module.
RIGOROUS = {"nofall.families.certificates"}
#: Config checks of outputs that are not a result family (no science module of their own).
NOT_A_FAMILY = {"nofall.families.animations"}


def test_every_family_module_is_listed():
    found = {f"nofall.families.{p.stem}" for p in (SRC / "families").glob("*.py") if p.stem != "__init__"}
    assert found == set(FAMILY_OF.values()) | RIGOROUS | NOT_A_FAMILY


@pytest.mark.parametrize("science", sorted(FAMILY_OF))
def test_science_modules_never_import_the_families(science):
    tree = ast.parse(_path(science).read_text())
    upward = sorted(m for m in _imported_modules(tree) if m == "nofall.families" or m.startswith("nofall.families."))
    assert upward == [], f"{science} imports {upward}"


def test_what_the_workflow_imports_at_every_start_loads_no_heavy_library():
    """Each snakemake start (a dry run, each test's, both processes of every cluster job) runs the
    families' config checks: the modules the rule files import must not pull in the compiled kernels,
    ball arithmetic, scipy or matplotlib (nofall.rigorous alone cost 0.4 s of CPU per start)."""
    import re
    import subprocess
    import sys

    pairs = set()
    for f in [*sorted((ROOT / "workflow" / "rules").glob("*.smk")), ROOT / "Snakefile"]:
        text = f.read_text()
        pairs |= set(re.findall(r"^\s*from (nofall[\w.]*) import (\w+)", text, re.M))
        pairs |= {(m, "") for m in re.findall(r"^\s*import (nofall[\w.]*)", text, re.M)}
    assert ("nofall.families", "certificates") in pairs and len(pairs) >= 10
    code = (
        "import importlib, sys\n"
        f"for pkg, name in {sorted(pairs)!r}:\n"
        "    try:\n"
        "        importlib.import_module(f'{pkg}.{name}' if name else pkg)\n"
        "    except ModuleNotFoundError:\n"
        "        importlib.import_module(pkg)  # a name defined in pkg, not a submodule\n"
        "print(' '.join(sorted({k.split('.')[0] for k in sys.modules} & {'numba', 'flint', 'scipy', 'matplotlib'})))\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.split() == [], f"the rule files' imports load {r.stdout.split()}"
