"""Output layout of the sweeps family (workflow/rules/sweeps.smk): pure functions of the parsed sweeps.

Paths are relative to the run's working directory; ``directory`` is the family's results folder
(``<results_dir>/sweeps``). Imported by sweeps.smk (common.smk puts this folder on ``sys.path``) and by
the tests, so the layout the DAG builds is checked without building it.
"""

from __future__ import annotations

from typing import Iterable

from nofall.sweeps import Sweep

#: The sweep whose phase diagram the paper shows: paper/sections/sweeps.tex includes
#: ``figures/phase_<PAPER_SWEEP>.pdf`` and quotes that sweep's omega as ``phase_omega``.
PAPER_SWEEP = "harmonic_w1"

#: Figures of the family besides one phase diagram per sweep (``phase_<name>``).
FIGURES = ("overview", "scaling")


def chunk_paths(sweep: Sweep, directory: str, timing: bool = False) -> list[str]:
    """Chunk tables of ``sweep`` under ``directory``, one per mu row, in row order."""
    suffix = "_timing.csv" if timing else ".csv"
    return [f"{directory}/chunks/{sweep.name}/mu{i}{suffix}" for i in range(sweep.n_chunks)]


def target_paths(sweeps: Iterable[Sweep], directory: str) -> list[str]:
    """Every output of the sweeps family under ``directory`` (tables, timing tables, figures, numbers)."""
    out: list[str] = []
    for sw in sweeps:
        out += [f"{directory}/{sw.name}.csv", f"{directory}/{sw.name}_timing.csv"]
        out += [f"{directory}/figures/phase_{sw.name}.{ext}" for ext in ("pdf", "png")]
    out += [f"{directory}/figures/{f}.{ext}" for f in FIGURES for ext in ("pdf", "png")]
    return out + [f"{directory}/scaling_timing.csv", f"{directory}/numbers.json"]
