"""Snakemake script: the three figures of the wazewski family (exit maps, survivors, family), PDF + PNG."""
import sys

from nofall import io
from nofall.figures import wazewski as fig
from nofall.validation import rows_from_columns

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)
inp, out, p = snakemake.input, snakemake.output, snakemake.params
survivors = rows_from_columns(io.read_table(inp.survivors))
fig.save_figure(fig.exit_maps_figure(io.read_table(inp.exit_maps), survivors, p.labels), [out.exit_maps, out.exit_maps_png])
fig.save_figure(fig.survivors_figure(io.read_table(inp.trajectories), survivors, p.labels), [out.survivors, out.survivors_png])
family = rows_from_columns(io.read_table(inp.family))
fig.save_figure(fig.family_figure(io.read_table(inp.family_trajectories), family), [out.family, out.family_png])
