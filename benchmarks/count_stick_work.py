"""Work inside stick arcs per trajectory: stick scans, margin evaluations, release solves.

    NUMBA_DISABLE_JIT=1 .venv/bin/python benchmarks/count_stick_work.py [--n N] [--regime standard|sticky]

Runs N starts (default 100) spread evenly over bench_solvers' batch (q0 = 0.2 + 2.7 i/(N_b-1) of
N_b = 10000, p0 = 0.5, a = A sin 3t, t in [0, 20], rtol 1e-8, atol 1e-10) through the event kernel
in plain Python, with ``stick_scan``, ``frozen_margin`` (one sin and one cos per harmonic) and
``release_time`` wrapped by counters, and prints their calls per trajectory and the statuses. The
compiled kernel runs the same code, so the counts are its counts; the run takes a minute or two. To
compare two versions, run it with PYTHONPATH pointing at each tree's src/.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections import Counter

import numpy as np

import nofall
from nofall.solvers import _event_kernel as K

REGIMES = {"standard": (0.3, 5.0), "sticky": (1.0, 2.0)}  # (mu, A [m/s^2]) as in bench_solvers
COUNTED = ("stick_scan", "frozen_margin", "release_time")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--regime", choices=sorted(REGIMES), default="sticky")
    args = ap.parse_args()
    if os.environ.get("NUMBA_DISABLE_JIT") != "1":
        sys.exit("run with NUMBA_DISABLE_JIT=1: compiled functions cannot be counted")
    calls = Counter()
    for name in COUNTED:  # the kernel calls these through its module globals in plain Python
        def counted(*a, _f=getattr(K, name), _name=name):
            calls[_name] += 1
            return _f(*a)
        setattr(K, name, counted)
    q_all = np.linspace(0.2, 2.9, 10000)
    q0 = q_all[np.linspace(0, q_all.size - 1, args.n).astype(int)]
    mu, amp = REGIMES[args.regime]
    pend, forcing = nofall.Pendulum(1.0, 9.81, mu), nofall.Forcing.harmonic(amp, 3.0)
    status = Counter(nofall.simulate(pend, forcing, q, 0.5, 0.0, 20.0, rtol=1e-8, atol=1e-10).status for q in q0)
    per = ", ".join(f"{name} {calls[name] / args.n:.2f}" for name in COUNTED)
    print(f"{args.regime}, {args.n} starts: calls per trajectory: {per}; statuses {dict(sorted(status.items()))}")


if __name__ == "__main__":
    main()
