"""CPU time of one bench_solvers batch on one numba thread: min and median over rounds, for A/B runs.

    .venv/bin/python benchmarks/bench_batch_cpu.py [--rounds R] [--regime standard|sticky]

Same batch as ``bench_solvers.py`` (10000 starts, q0 = 0.2 + 2.7 i/(N-1), p0 = 0.5, a = A sin 3t,
t in [0, 20], rtol 1e-8, atol 1e-10). On a loaded machine the *minimum* CPU time over many rounds is
the steadiest per-core figure. To compare two versions of the kernel, run this script alternately with
PYTHONPATH pointing at each tree's src/ (e.g. a ``git archive`` of the base commit unpacked in /tmp)
and compare the minima; the accepted-step count printed last must agree.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numba
import numpy as np

import nofall

REGIMES = {"standard": (0.3, 5.0), "sticky": (1.0, 2.0)}  # (mu, A [m/s^2]) as in bench_solvers


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument("--regime", choices=sorted(REGIMES), default="standard")
    args = ap.parse_args()
    numba.set_num_threads(1)
    n = 10000
    q0 = 0.2 + 2.7 * np.arange(n) / (n - 1)
    p0 = np.full(n, 0.5)
    mu, amp = REGIMES[args.regime]
    pend, forcing = nofall.Pendulum(1.0, 9.81, mu), nofall.Forcing.harmonic(amp, 3.0)
    nofall.simulate_batch(pend, forcing, q0[:10], p0[:10], 0.0, 20.0, rtol=1e-8, atol=1e-10)  # compile / load
    times = []
    for _ in range(args.rounds):
        c = time.process_time()
        res = nofall.simulate_batch(pend, forcing, q0, p0, 0.0, 20.0, rtol=1e-8, atol=1e-10)
        times.append(time.process_time() - c)
    print(f"{nofall.__file__}: {args.regime}, CPU s per batch min {min(times):.4f} median "
          f"{statistics.median(times):.4f} over {args.rounds} rounds; accepted steps {int(res.n_steps.sum())}")


if __name__ == "__main__":
    main()
