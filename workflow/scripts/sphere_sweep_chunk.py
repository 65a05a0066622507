"""Snakemake script: one (forcing, mu) chunk of the sphere's sweep, tqdm progress in the log."""
import sys

import nofall
from nofall.artifact.job import job
from nofall.core import io
from nofall.core.io import provenance
from nofall.families import sphere_sweeps as fs
from nofall.science import sphere_sweeps as S

job(snakemake)
p, out = snakemake.params, snakemake.output
i = int(snakemake.wildcards.i)
rows, horizon = fs.run_chunk(p.pendulum, p.section, i, progress=sys.stderr)
meta = provenance({"sphere.sweeps": p.section["sweeps"], "pendulum": p.pendulum}, p.seed,
                  nofall_version=nofall.__version__, chunk=i, chunk_of=fs.n_chunks(p.section))
io.write_table(out.table, rows, meta, columns=list(S.COLUMNS))
io.write_table(out.horizon, horizon, meta, columns=list(S.HORIZON_COLUMNS))
print(f"{len(rows)} points, {len(horizon)} horizon runs")
