"""Snakemake script: the (mu, A/g) sweep maps (figures/sweep.pdf, .png)."""
import sys

import matplotlib

matplotlib.use("Agg")
from nofall import io  # noqa: E402
from nofall.figures import equilibria as fe  # noqa: E402

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
rows = io.read_rows(snakemake.input.table)
fe.plot_sweep(rows, [snakemake.output.pdf, snakemake.output.png])
