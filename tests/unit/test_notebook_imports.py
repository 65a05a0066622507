"""The notebooks import only what ``make`` installs: the standard library, nofall, and the distributions
of pyproject's [project].dependencies together with what those require; a package that only an optional
extra brings (the test tools, the SLURM plugin's pandas) would pass the test suite and fail a reviewer's run."""

from __future__ import annotations

import ast
import json
import re
import sys
import tomllib
from importlib import metadata

import pytest
from support import ROOT

NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def _name(req: str) -> str:
    return re.split(r"[\s<>=!~;\[(]", req.strip(), maxsplit=1)[0].lower().replace("_", "-")


def installed_by_make() -> set[str]:
    """The base dependencies and, transitively, what they require (distribution names, normalised)."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    todo, seen = [_name(r) for r in project["dependencies"]], set()
    while todo:
        dist = todo.pop()
        if dist in seen:
            continue
        seen.add(dist)
        try:
            reqs = metadata.requires(dist) or []
        except metadata.PackageNotFoundError:
            continue
        todo += [_name(r) for r in reqs if "extra ==" not in r]
    return seen


def imported_modules(path) -> set[str]:
    """Top-level modules the code cells of a notebook import."""
    out = set()
    for cell in json.loads(path.read_text())["cells"]:
        if cell["cell_type"] != "code":
            continue
        src = "".join(cell["source"])
        tree = ast.parse("\n".join(line for line in src.splitlines() if not line.lstrip().startswith(("%", "!"))))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                out.update(a.name.split(".")[0] for a in node.names)
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                out.add(node.module.split(".")[0])
    return out


def missing(modules: set[str], allowed: set[str]) -> list[str]:
    """Modules neither in the standard library, nor nofall, nor provided by an ``allowed`` distribution."""
    providers = metadata.packages_distributions()
    bad = []
    for m in sorted(modules):
        if m in sys.stdlib_module_names or m == "nofall":
            continue
        dists = {d.lower().replace("_", "-") for d in providers.get(m, [])}
        if not dists & allowed:
            bad.append(m)
    return bad


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_a_notebook_imports_only_what_make_installs(path):
    assert missing(imported_modules(path), installed_by_make()) == []


def test_a_package_of_an_optional_extra_only_is_caught():
    assert "pandas" not in installed_by_make()
    assert missing({"pandas", "math", "numpy", "nofall"}, installed_by_make()) == ["pandas"]


def test_markdown_table_formats_rows_for_a_notebook():
    from nofall.artifact.markdown import markdown_table

    rows = [{"a": 1.23456789, "b": "x|y", "c": True}, {"a": 2.0, "b": "z", "c": False}]
    assert markdown_table(rows).splitlines() == ["| a | b | c |", "|---|---|---|", "| 1.23457 | x\\|y | True |",
                                                 "| 2 | z | False |"]
    assert markdown_table(rows, ["b"], max_rows=1).splitlines()[-1] == "(1 more rows not shown)"
    assert markdown_table([]) == "(no rows)"
