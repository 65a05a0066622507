"""Snakemake script: render an executed notebook to HTML (nbconvert, the default "lab" template)."""
import sys

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
import nbformat  # noqa: E402
from nbconvert import HTMLExporter  # noqa: E402

from nofall import io  # noqa: E402

nb = nbformat.read(snakemake.input.notebook, as_version=4)
html, _ = HTMLExporter().from_notebook_node(nb)
with io.atomic_write(snakemake.output.html) as fh:
    fh.write(html)
