"""Snakemake script: figure of the orbit errors per case and solver."""
import sys

import matplotlib

matplotlib.use("Agg")
from nofall import io  # noqa: E402
from nofall.figures import validation as fv  # noqa: E402

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
rows = io.read_rows(snakemake.input.table)
fv.plot_orbit_errors(rows, [snakemake.output.pdf, snakemake.output.png])
