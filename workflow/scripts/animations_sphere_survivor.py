"""Snakemake script: the located start of a sphere Ważewski case, run again to its horizon, in 3-D."""

from nofall.artifact.job import job
from nofall.core import io
from nofall.families import sphere_survivors
from nofall.figures import animation_sphere
from nofall.sphere.wazewski import time_up

job(snakemake)
inp, out, p = snakemake.input, snakemake.output, snakemake.params
sec, cs = p.section, p.case_section
(summary,) = io.read_rows(inp.summary)
forcing, run = sphere_survivors.survivor_run(p.pendulum, cs, summary)
T = float(summary["horizon"])  # the last horizon of the subdivision: the run's end
t_direct = time_up(run, T)
if not abs(t_direct - float(summary["t_direct"])) <= 1e-9:
    raise RuntimeError(f"the run from the located start stays up to {t_direct!r} s, the summary says "
                       f"{summary['t_direct']!r} s ({run.status} {run.message})")
frames = animation_sphere.sphere_frames(run.t, run.u, run.mode, forcing, sec["fps"], sec["speed"], run.exit_time)
c = cs["case"]
fate = f"stays up to T = {T:g} s" if run.status == "survived" else f"falls at t = {run.exit_time:.3f} s"
title = (f"{c['name']}: {c['forcing']} forcing, μ = {c['mu']:g}, A = {c['amplitude']:g} m/s², ω = {c['omega']:g} rad/s"
         f"\nlocated start θ = {float(summary['theta']):.6f}, φ = {float(summary['phi']):.6f} rad; {fate}")
animation_sphere.write_sphere_animation(out.animation, frames, p.pendulum["l"], title, sec["fps"], sec["trail"],
                                        sec["speed"], sec["dpi"])
print(f"{run.status} to t = {float(run.t[-1])!r}; {len(frames.t)} frames, {sec['fps']} fps -> {out.animation}")
