"""Snakemake script: the headline numbers of the continuity family for the paper (numbers.json)."""

import nofall
from nofall.artifact.job import job
from nofall.core import io
from nofall.core.io import provenance
from nofall.families import continuity as continuity_family

job(snakemake)
inp, p = snakemake.input, snakemake.params
t = {k: io.read_rows(getattr(inp, k)) for k in ("table", "slopes", "summary", "jumps")}
numbers = {**continuity_family.headline_numbers(t["table"], t["slopes"], t["summary"], t["jumps"]),
           **continuity_family.setup_numbers(p.section)}
meta = provenance({"pendulum": p.pendulum, "continuity": p.section}, p.seed, nofall_version=nofall.__version__)
io.write_json(snakemake.output.numbers, {"numbers": numbers, "metadata": meta})
print(numbers)
