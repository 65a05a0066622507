"""Snakemake script: certificate attempts at the periodic points of one sweep chunk; rows and CPU times."""
import nofall
from nofall.artifact.job import job
from nofall.core import io
from nofall.core.io import provenance
from nofall.families import sweeps as sweeps_family
from nofall.science import atlas, sweeps

job(snakemake)
p, w, out = snakemake.params, snakemake.wildcards, snakemake.output
sweep = sweeps_family.get_sweep(p.section, p.pendulum, w.sweep)
a = p.atlas
rows, timing = atlas.run_chunk(sweep, sweeps.read_rows(snakemake.input.table), radii=a["radii"],
                               slip_radii=a["slip_radii"], fine_radii=a["fine_radii"], budget=a["budget"],
                               prec=p.precision_bits)
meta = provenance({"sweeps": p.section, "pendulum": p.pendulum, "atlas": a}, 0, nofall_version=nofall.__version__,
                  sweep=sweep.name, i_mu=int(w.i_mu), precision_bits=p.precision_bits)
io.write_table(out.table, rows, meta, columns=list(atlas.COLUMNS))
io.write_table(out.timing, timing, {**meta, "cpu_time": "CPU seconds per attempt (time.process_time)"},
               columns=list(atlas.TIMING_COLUMNS))
print(f"{sum(r['attempted'] for r in rows)} attempted, {sum(r['certified'] for r in rows)} certified, "
      f"{sum(t['cpu_time'] for t in timing):.2f} s CPU")
