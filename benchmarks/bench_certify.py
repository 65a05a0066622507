"""Time of the computer-assisted proof of the stick-slip orbit and of its re-check.

    .venv/bin/python benchmarks/bench_certify.py [--repeat N] [--json PATH]

Case: l = 1, g = 9.81, mu = 0.5, a(t) = 8 sin 3t, t0 = 0.1875 s, guess q0 = 1.4435, J radius 1e-9,
128 bits (the certificates family's stick_slip case). Each repetition times ``certify_periodic`` (float
refinement of the guess with the event solver, then the proof in arb) and ``check_certificate`` (the
proof redone from the JSON) in this process, after one warm-up (numba compile or cache load). Prints
best and median wall times; the target is <= 60 s for each on one core. Nothing is asserted.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    from nofall import Forcing, Pendulum
    from nofall.rigorous import certify_periodic, check_certificate

    pend, f = Pendulum(l=1.0, g=9.81, mu=0.5), Forcing.harmonic(8.0, 3.0)
    certify_periodic(pend, f, q0=1.4435, t0=0.1875)  # warm-up
    prove, check = [], []
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "orbit.json"
        for _ in range(args.repeat):
            t = time.perf_counter()
            cert = certify_periodic(pend, f, q0=1.4435, t0=0.1875)
            prove.append(time.perf_counter() - t)
            cert.to_json(path)
            t = time.perf_counter()
            check_certificate(path)
            check.append(time.perf_counter() - t)
    out = {"certify_best_s": min(prove), "certify_median_s": statistics.median(prove),
           "check_best_s": min(check), "check_median_s": statistics.median(check), "repeat": args.repeat}
    for k, v in out.items():
        print(f"{k:>18}: {v:.3f}" if isinstance(v, float) else f"{k:>18}: {v}")
    if args.json:
        args.json.write_text(json.dumps(out, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
