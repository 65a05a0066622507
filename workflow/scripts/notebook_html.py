"""Snakemake script: render an executed notebook to HTML (nbconvert, the default "lab" template)."""
import sys

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821 (snakemake global)
import nbformat  # noqa: E402
from nbconvert import HTMLExporter  # noqa: E402

from nofall import io  # noqa: E402

nb = nbformat.read(snakemake.input.notebook, as_version=4)  # noqa: F821
html, _ = HTMLExporter().from_notebook_node(nb)
with io.atomic_write(snakemake.output.html) as fh:  # noqa: F821
    fh.write(html)
