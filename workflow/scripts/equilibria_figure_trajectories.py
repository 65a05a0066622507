"""Snakemake script: trajectories starting inside and just outside the equilibrium set (figures/trajectories.pdf, .png)."""
import sys

import matplotlib

matplotlib.use("Agg")
from nofall import Forcing, io  # noqa: E402
from nofall.figures import equilibria as fe  # noqa: E402
from nofall.validation import rows_from_columns  # noqa: E402

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
inp = snakemake.input
ivs = [r for r in rows_from_columns(io.read_table(inp.intervals)) if r["source"] == "closed" and r["central"] == "true"]
samples = rows_from_columns(io.read_table(inp.samples))
summary = rows_from_columns(io.read_table(inp.summary))
interval = (ivs[0]["lo"], ivs[0]["hi"]) if ivs else (float("nan"), float("nan"))
f = Forcing.from_dict(snakemake.params.default["forcing"])
fe.plot_trajectories(samples, summary, interval, f, [snakemake.output.pdf, snakemake.output.png])
