"""CPU time of one winding subdivision on the sphere to tol = 1e-10, and the trajectories per level.

    .venv/bin/python benchmarks/bench_sphere_wazewski.py [--forcing circular|linear] [--t1 T] [--t1-max T]
        [--threads K]

The configured cases of the sphere family (config/config.yaml, sphere.wazewski): circular forcing
a = 8 (cos 3t, sin 3t, 0) with mu = 0.3, or linear forcing a = 8 sin(3t) e_x with mu = 0.5; l = 1 m,
g = 9.81 m/s^2; rest starts run to t1_max (default 16 s) at rtol 1e-12, survival counted against a
horizon that rises from t1 (default 8 s). One warm-up subdivision at tol 1e-3
compiles the kernels; the measured run is then timed with time.process_time (all threads' CPU).
Reported: CPU and wall time, trajectories in all, per cell level, the final cell size and how the
start was located, and the horizon each level's winding counts against.
"""

from __future__ import annotations

import argparse
import math
import time

import numba

from nofall import Forcing
from nofall.sphere import PivotForcing, SphericalPendulum, wazewski_sphere


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--forcing", choices=("circular", "linear"), default="circular")
    ap.add_argument("--t1", type=float, default=8.0)
    ap.add_argument("--t1-max", type=float, default=16.0)
    ap.add_argument("--threads", type=int, default=numba.get_num_threads())
    a = ap.parse_args()
    numba.set_num_threads(a.threads)
    if a.forcing == "circular":
        pend = SphericalPendulum(1.0, 9.81, 0.3)
        f = PivotForcing(Forcing.harmonic(8.0, 3.0, phase=math.pi / 2), Forcing.harmonic(8.0, 3.0))
    else:
        pend = SphericalPendulum(1.0, 9.81, 0.5)
        f = PivotForcing(Forcing.harmonic(8.0, 3.0), Forcing.constant(0.0))
    wazewski_sphere(pend, f, 2.0, tol=1e-3, rtol=1e-10)  # compile / load the kernels
    c, w = time.process_time(), time.perf_counter()
    r = wazewski_sphere(pend, f, a.t1, tol=1e-10, rtol=1e-12, t1_max=a.t1_max)
    cpu, wall = time.process_time() - c, time.perf_counter() - w
    print(f"{a.forcing}, t1 = {a.t1:g} s (t1_max {a.t1_max:g} s), {a.threads} thread(s): CPU {cpu:.2f} s, wall {wall:.2f} s, "
          f"{r.n_trajectories} trajectories, {len(r.cells)} cells, final cell {r.cell_size:.3g}, "
          f"located {r.located}, horizon {r.horizon:.4g} s, t_direct {r.t_direct:.4g} s")
    print("trajectories per level:", [c.n_new for c in r.cells])
    print("horizon per level [s]:", [round(c.t1, 4) for c in r.cells])


if __name__ == "__main__":
    main()
