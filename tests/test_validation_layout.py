"""Tests of workflow/rules/validation_layout.py: the validation family's output paths."""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("validation_layout", ROOT / "workflow/rules/validation_layout.py")
layout = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(layout)


def test_target_paths_every_figure_table_and_the_numbers_once():
    paths = layout.target_paths("r/validation")
    assert len(paths) == len(set(paths))
    for f in layout.FIGURES:
        assert {f"r/validation/figures/{f}.pdf", f"r/validation/figures/{f}.png"} <= set(paths)
    for c in layout.WP_CASES:
        assert {f"r/validation/work_precision_{c}.csv", f"r/validation/work_precision_{c}_timing.csv"} <= set(paths)
    assert paths[-1] == "r/validation/numbers.json" and all(p.startswith("r/validation/") for p in paths)

