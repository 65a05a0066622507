"""Snakemake script: the sphere's sweep chunks as results/sphere/sweeps.csv and sweeps_horizon.csv."""

from nofall.artifact.job import job
from nofall.core import io
from nofall.science import sphere_sweeps as S

job(snakemake)
inp, out = snakemake.input, snakemake.output
rows = [r for path in inp.chunks for r in io.read_rows(path)]
horizon = [r for path in inp.horizons for r in io.read_rows(path)]
meta = {"chunks": len(inp.chunks)}
io.write_table(out.table, rows, meta, columns=list(S.COLUMNS))
io.write_table(out.horizon, horizon, meta, columns=list(S.HORIZON_COLUMNS))
print(f"{len(rows)} points, {len(horizon)} horizon runs")
