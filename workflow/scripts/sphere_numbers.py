"""Snakemake script: the headline numbers of the sphere family for the paper (numbers.json)."""

import nofall
from nofall.artifact.job import job
from nofall.core import io
from nofall.core.io import provenance
from nofall.families import sphere as sf
from nofall.families import sphere_survivors as ss
from nofall.families import sphere_sweeps as fs

job(snakemake)
inp, p = snakemake.input, snakemake.params
numbers = sf.headline_numbers({item: io.read_rows(inp[item]) for item in sf.ITEMS}, p.section)
numbers.update(ss.numbers(io.read_rows(inp.wazewski), io.read_rows(inp.never_fall), p.section))
numbers.update(fs.numbers(io.read_rows(inp.sweeps), io.read_rows(inp.sweeps_horizon), p.section))
meta = provenance({"sphere": p.section, "pendulum": p.pendulum}, p.section["seed"], nofall_version=nofall.__version__)
io.write_json(snakemake.output.numbers, {"numbers": numbers, "metadata": meta})
print(numbers)
