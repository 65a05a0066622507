"""Snakemake script: the sphere family's steady cone on its moving pivot in 3-D, from trajectories.csv."""

import numpy as np

from nofall.artifact.job import job
from nofall.core import io
from nofall.figures import animation_sphere
from nofall.science.sphere_validation import circular

job(snakemake)
inp, out, p = snakemake.input, snakemake.output, snakemake.params
sec, c = p.section, p.cones
tr = io.read_table(inp.trajectories)
sel = np.asarray(tr["case"]).astype(str) == "cone"
if not sel.any():
    raise ValueError(f"{inp.trajectories} holds no run of case 'cone'")
t = np.asarray(tr["t"], float)[sel]
u = np.stack([np.asarray(tr[k], float)[sel] for k in ("u_x", "u_y", "u_z")], axis=-1)
mode = np.asarray(tr["mode"], float)[sel].astype(int)
forcing = circular(c["amplitude"], c["omega"])
frames = animation_sphere.sphere_frames(t, u, mode, forcing, sec["fps"], sec["speed"])
title = (f"steady cone, μ = {c['mu']:g}, a = {c['amplitude']:g} (cos {c['omega']:g}t, sin {c['omega']:g}t, 0) m/s²"
         f"\nstarted on the cone, {c['periods']} periods")
animation_sphere.write_sphere_animation(out.animation, frames, p.l, title, sec["fps"], sec["trail"], sec["speed"],
                                        sec["dpi"])
print(f"{len(frames.t)} frames, {sec['fps']} fps -> {out.animation}")
