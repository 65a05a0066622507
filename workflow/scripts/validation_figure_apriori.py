"""Snakemake script: scatter of the a-priori bound's samples and margins."""
import sys

import matplotlib

matplotlib.use("Agg")
from nofall import io  # noqa: E402
from nofall.figures import validation as fv  # noqa: E402

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
inp = snakemake.input
summary = io.read_rows(inp.table)
samples = io.read_rows(inp.samples)
fv.plot_apriori(samples, summary, [snakemake.output.pdf, snakemake.output.png])
