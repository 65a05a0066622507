"""Snakemake script: energy drift (mu = 0) and energy rise (mu > 0) figure."""
import sys

import matplotlib

matplotlib.use("Agg")
from nofall import io  # noqa: E402
from nofall.figures import validation as fv  # noqa: E402

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
rows = io.read_rows(snakemake.input.table)
fv.plot_energy(rows, [snakemake.output.pdf, snakemake.output.png])
