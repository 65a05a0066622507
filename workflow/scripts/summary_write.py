"""Snakemake script: results/summary.md, every family's headline numbers in one table (nofall.summary)."""
import os
import sys

from nofall import io
from nofall import papernumbers as pn
from nofall.summary import summary_markdown

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
out, p = snakemake.output, snakemake.params
numbers = pn.load_numbers(p.numbers)
text = summary_markdown(numbers, p.figures, base=os.path.dirname(out.summary), animations=p.animations)
with io.atomic_write(out.summary) as fh:
    fh.write(text)
print(f"{sum(len(v) for v in numbers.values())} numbers of {len(numbers)} families -> {out.summary}")
