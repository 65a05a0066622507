"""Snakemake script: the sphere's class diagrams over (mu, A/g)."""

from nofall.artifact.job import job
from nofall.core import io
from nofall.figures import sphere_sweeps as fig

job(snakemake)
fig.plot_class_diagrams(io.read_rows(snakemake.input.table), [snakemake.output.pdf, snakemake.output.png])
