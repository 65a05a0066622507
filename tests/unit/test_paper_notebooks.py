"""notebooks/validation.ipynb runs under papermill on a small result set, and fails on a tampered table.

The inputs are made here with the same library calls as the workflow (one orbit case, the event
solver), so the test needs no DAG run. Executed on the "python3" kernel of the venv when the "nofall"
spec is not installed (``make`` installs it).
"""

from __future__ import annotations

from pathlib import Path

import pytest

papermill = pytest.importorskip("papermill")
from support import ROOT, notebook_kernel  # noqa: E402

from nofall.core import io  # noqa: E402
from nofall.families import validation as validation_family  # noqa: E402
from nofall.science import siconos_compare as sc  # noqa: E402
from nofall.science import validation as v  # noqa: E402

CASE = {"name": "stop_and_stick", "mu": 0.5, "a": 0.0, "q0": 1.2, "p0": 1.0, "t1": 2.0}


def inputs(tmp_path: Path) -> dict[str, str]:
    cfg = {"pendulum": {"l": 1.0, "g": 9.81}, "validation": {"orbit": {"cases": [CASE], "regularized_tol": 1e-10}}}
    rows = v.orbit_errors([CASE], [v.Setting("event", 1e-12)])
    (tmp_path / "results").mkdir()
    io.write_table(tmp_path / "results" / "orbit_errors.csv", rows)
    srows = siconos_rows()
    io.write_table(tmp_path / "results" / "siconos.csv", srows)
    numbers = {**validation_family.headline_numbers(rows, [], [], []), **sc.headline_numbers(srows)}
    io.write_json(tmp_path / "results" / "numbers.json", {"numbers": numbers})
    io.write_json(tmp_path / "results" / "config.json", cfg)
    return {"numbers": "results/numbers.json", "orbit_errors": "results/orbit_errors.csv", "config": "results/config.json",
            "siconos": "results/siconos.csv"}


def siconos_rows() -> list[dict]:
    """A synthetic Siconos comparison (states x* + 3h, both forms), as nofall.science.siconos_compare makes it."""
    runs, states = [], {}
    for form in sc.FORMS:
        for h in (1e-3, 1e-4):
            runs.append({"case": "c", "form": form, "h": h, "status": "survived", "n_stick": 1, "stick_times": "0.5",
                         "release_times": "", "exit_time": float("nan"), "newton_max_iter": 2, "newton_unconverged": 0})
            states[("c", form, h)] = (1.0 + 3.0 * h, 3.0 * h)
    ref = {"status": "survived", "stick_times": [0.5], "release_times": [], "exit_time": float("nan"),
           "t_compare": 2.0, "q": 1.0, "p": 0.0}
    return sc.compare_rows(runs, states, {"c": ref})


def run(tmp_path: Path, params: dict[str, str]):
    return papermill.execute_notebook(str(ROOT / "notebooks" / "validation.ipynb"), str(tmp_path / "out.ipynb"),
                                      parameters=params, kernel_name=notebook_kernel(), cwd=str(tmp_path),
                                      progress_bar=False, execution_timeout=300)


def test_validation_notebook_runs_and_catches_a_tampered_row(tmp_path):
    params = inputs(tmp_path)
    nb = run(tmp_path, params)
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))
    assert "OK: the live run reproduces the stored row" in text
    # the stored error of the event solver, changed by 1e-9 (the assertion allows 1e-12)
    table = tmp_path / "results" / "orbit_errors.csv"
    cols = io.read_table(table)
    rows = validation_family.rows_from_columns(cols)
    rows[0]["error"] = float(rows[0]["error"]) + 1e-9
    io.write_table(table, rows)
    with pytest.raises(papermill.PapermillExecutionError, match="AssertionError"):
        run(tmp_path, params)


def test_validation_notebook_catches_a_tampered_siconos_row(tmp_path):
    params = inputs(tmp_path)
    table = tmp_path / "results" / "siconos.csv"
    rows = validation_family.rows_from_columns(io.read_table(table))
    rows[-1]["status"] = "exit_left"  # one status that no longer agrees with numbers.json's count
    io.write_table(table, rows)
    with pytest.raises(papermill.PapermillExecutionError, match="siconos_status_agree"):
        run(tmp_path, params)


def test_a_notebook_figure_is_displayed_as_an_image_not_by_its_repr():
    # nofall.figures builds matplotlib Figures without pyplot, so a cell that ends with one shows the
    # text "<Figure size ...>" in the HTML (seen in wazewski.html); cells display its PNG instead
    import json
    import re

    checked = 0
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for cell in json.loads(nb.read_text())["cells"]:
            lines = [x.strip() for x in "".join(cell["source"]).splitlines() if x.strip()]
            if cell["cell_type"] != "code" or not lines:
                continue
            figures = {m.group(1) for x in lines if (m := re.match(r"(\w+)\s*=\s*[\w.]*(?:figure|plot)\w*\(", x))}
            assert lines[-1] not in figures, f"{nb.name}: a cell ends with the figure {lines[-1]!r}"
            checked += bool(figures)
    assert checked >= 3, checked  # not vacuous: several cells draw a figure
