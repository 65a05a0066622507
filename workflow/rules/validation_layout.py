"""Output layout of the validation family (workflow/rules/validation.smk): paths under its folder.

``directory`` is the family's results folder (``<results_dir>/validation``), relative to the run's
working directory. Imported by validation.smk (common.smk puts this folder on ``sys.path``).
"""

from __future__ import annotations

#: Work-precision cases: (a) constant a against the closed form, (b) harmonic forcing with stick-slip.
WP_CASES = ("constant", "forced")
#: Figures of the validation family (each one PDF and one PNG), all in the paper.
FIGURES = ("orbit_errors", "work_precision", "energy", "apriori")


def output_path(directory: str, name: str) -> str:
    """Path of a validation output, e.g. output_path(d, "orbit_errors.csv")."""
    return f"{directory}/{name}"


def figure_path(directory: str, name: str, ext: str) -> str:
    """Path of a validation figure ``name`` in format ``ext`` ("pdf" or "png")."""
    return f"{directory}/figures/{name}.{ext}"
