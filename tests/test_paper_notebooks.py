"""notebooks/validation.ipynb runs under papermill on a small result set, and fails on a tampered table.

The inputs are made here with the same library calls as the workflow (one orbit case, the event
solver), so the test needs no DAG run. Executed on the "python3" kernel of the venv when the "nofall"
spec is not installed (``make`` installs it).
"""

from __future__ import annotations

from pathlib import Path

import pytest

papermill = pytest.importorskip("papermill")
from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel  # noqa: E402

from nofall import io  # noqa: E402
from nofall import validation as v  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CASE = {"name": "stop_and_stick", "mu": 0.5, "a": 0.0, "q0": 1.2, "p0": 1.0, "t1": 2.0}


def kernel() -> str:
    try:
        KernelSpecManager().get_kernel_spec("nofall")
        return "nofall"
    except NoSuchKernel:
        return "python3"


def inputs(tmp_path: Path) -> dict[str, str]:
    cfg = {"pendulum": {"l": 1.0, "g": 9.81}, "validation": {"orbit": {"cases": [CASE], "regularized_tol": 1e-10}}}
    rows = v.orbit_errors([CASE], [v.Setting("event", 1e-12)])
    (tmp_path / "results").mkdir()
    io.write_table(tmp_path / "results" / "orbit_errors.csv", rows)
    io.write_json(tmp_path / "results" / "numbers.json", {"numbers": v.headline_numbers(rows, [], [], [])})
    io.write_json(tmp_path / "results" / "config.json", cfg)
    return {"numbers": "results/numbers.json", "orbit_errors": "results/orbit_errors.csv", "config": "results/config.json"}


def run(tmp_path: Path, params: dict[str, str]):
    return papermill.execute_notebook(str(ROOT / "notebooks" / "validation.ipynb"), str(tmp_path / "out.ipynb"),
                                      parameters=params, kernel_name=kernel(), cwd=str(tmp_path),
                                      progress_bar=False, execution_timeout=300)


def test_validation_notebook_runs_and_catches_a_tampered_row(tmp_path):
    params = inputs(tmp_path)
    nb = run(tmp_path, params)
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))
    assert "OK: the live run reproduces the stored row" in text
    # the stored error of the event solver, changed by 1e-9 (the assertion allows 1e-12)
    table = tmp_path / "results" / "orbit_errors.csv"
    cols = io.read_table(table)
    rows = v.rows_from_columns(cols)
    rows[0]["error"] = float(rows[0]["error"]) + 1e-9
    io.write_table(table, rows)
    with pytest.raises(papermill.PapermillExecutionError, match="AssertionError"):
        run(tmp_path, params)
