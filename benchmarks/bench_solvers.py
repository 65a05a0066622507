"""Speed of the compiled event solver against the scipy reference, measured in one run.

    .venv/bin/python benchmarks/bench_solvers.py [--n N] [--ref-sample M] [--json PATH]

The standard batch: N = 10000 starts, q0 evenly spaced in [0.2, 2.9] rad, p0 = 0.5 rad/s, l = 1 m,
g = 9.81 m/s^2, mu = 0.3, a(t) = A sin(3 t) with A = 5 m/s^2 (most starts fall) and, as a second
regime, A = 2 m/s^2 (sticky: A <= mu g, long stick episodes), t in [0, 20] s, rtol 1e-8, atol 1e-10.

For each regime:
- ``nofall.simulate_batch(..., solver="event")`` is called once to warm up (numba compile or cache
  load, timed and reported separately), then timed on a second, identical call;
- an evenly spread sample of M starts (default 100) runs through ``nofall.simulate(..., solver=
  "reference")``, timed;
- trajectories per second of both and their ratio are printed, and the batch is checked against the
  reference sample: the same status for every sampled start and exit times within 1e-5 s.

Finally a fresh Python process imports nofall and runs a 10-start batch; the time of import + first
call is what every later process (a Snakemake job, a test) pays with numba's on-disk cache warm
(target < 1 s). The script exits with status 1 if the agreement check fails.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import nofall

#: Scientific parameters of the standard batch (see the module docstring).
PENDULUM = {"l": 1.0, "g": 9.81, "mu": 0.3}
REGIMES = {"falling": 5.0, "sticky": 2.0}  # harmonic amplitude A [m/s^2]
OMEGA = 3.0  # [rad/s]
Q0_RANGE = (0.2, 2.9)  # [rad]
P0 = 0.5  # [rad/s]
T1 = 20.0  # [s]
RTOL, ATOL = 1e-8, 1e-10
#: Exit times located by two solvers at these tolerances should agree to well below this [s]:
#: both localise the exit on an interpolant of local error ~ rtol, and q' = p is O(1) at an exit.
EXIT_TIME_TOL = 1e-5
FRESH_N = 10

_FRESH_CODE = r"""
import json, sys, time
t_start = time.perf_counter()
import numpy as np
import nofall
t_import = time.perf_counter()
pend = nofall.Pendulum(l={l!r}, g={g!r}, mu={mu!r})
forcing = nofall.Forcing.harmonic(amplitude={A!r}, omega={omega!r})
res = nofall.simulate_batch(pend, forcing, np.linspace({qa!r}, {qb!r}, {n!r}), {p0!r}, 0.0, {t1!r},
                            rtol={rtol!r}, atol={atol!r}, solver={solver!r})
t_call = time.perf_counter()
print(json.dumps({{"import_s": t_import - t_start, "first_call_s": t_call - t_import, "total_s": t_call - t_start}}))
"""


def _starts(n: int) -> tuple[np.ndarray, np.ndarray]:
    q0s = np.linspace(*Q0_RANGE, n)
    return q0s, np.full(n, P0)


def sample_indices(n: int, m: int) -> np.ndarray:
    """``m`` indices evenly spread over range(n), first and last included (fewer if m > n)."""
    return np.unique(np.linspace(0, n - 1, min(m, n)).round().astype(int))


def agreement(batch: nofall.BatchResult, q0s: np.ndarray, idx: np.ndarray, refs: list[nofall.Trajectory]) -> dict:
    """Compare the batch at ``idx`` (starts ``q0s``) with reference trajectories: statuses and exit times."""
    status_ok = np.array([batch.status[i] == tr.status for i, tr in zip(idx, refs)])
    te_b = batch.exit_time[idx]
    te_r = np.array([tr.exit_time for tr in refs])
    both = np.isfinite(te_b) & np.isfinite(te_r)
    dt = np.abs(te_b - te_r)
    time_ok = np.where(both, dt <= EXIT_TIME_TOL, np.isfinite(te_b) == np.isfinite(te_r))
    bad = np.flatnonzero(~(status_ok & time_ok))
    return {
        "n_sampled": int(len(idx)),
        "n_status_agree": int(status_ok.sum()),
        "n_exit_time_agree": int(time_ok.sum()),
        "max_exit_time_diff_s": float(dt[both].max()) if both.any() else 0.0,
        "ok": bool(bad.size == 0),
        "disagreements": [  # the first few, for the report
            {"q0": float(q0s[idx[k]]), "batch": str(batch.status[idx[k]]), "reference": refs[k].status,
             "batch_exit_time": float(batch.exit_time[idx[k]]), "reference_exit_time": refs[k].exit_time}
            for k in bad[:10]
        ],
    }


def run_regime(name: str, amplitude: float, n: int, m: int, batch_solver: str, repeat: int) -> dict:
    pend = nofall.Pendulum(**PENDULUM)
    forcing = nofall.Forcing.harmonic(amplitude=amplitude, omega=OMEGA)
    q0s, p0s = _starts(n)
    kw = dict(t0=0.0, t1=T1, rtol=RTOL, atol=ATOL, solver=batch_solver)

    t = time.perf_counter()
    nofall.simulate_batch(pend, forcing, q0s, p0s, **kw)
    warmup = time.perf_counter() - t
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        batch = nofall.simulate_batch(pend, forcing, q0s, p0s, **kw)
        times.append(time.perf_counter() - t)
    t_batch = min(times)

    idx = sample_indices(n, m)
    t = time.perf_counter()
    refs = [nofall.simulate(pend, forcing, q0s[i], p0s[i], 0.0, T1, solver="reference", rtol=RTOL, atol=ATOL) for i in idx]
    t_ref = time.perf_counter() - t

    statuses, counts = np.unique(batch.status, return_counts=True)
    batch_rate = n / t_batch
    ref_rate = len(idx) / t_ref
    return {
        "regime": name,
        "amplitude": amplitude,
        "n": n,
        "batch_solver": batch_solver,
        "warmup_s": warmup,
        "batch_s": t_batch,
        "batch_s_all": times,
        "batch_traj_per_s": batch_rate,
        "reference_n": int(len(idx)),
        "reference_s": t_ref,
        "reference_traj_per_s": ref_rate,
        "speedup": batch_rate / ref_rate,
        "status_counts": {str(s): int(c) for s, c in zip(statuses, counts)},
        "mean_events": float(np.mean(batch.n_events)),
        "mean_sticks": float(np.mean(batch.n_stick)),
        "mean_steps": float(np.mean(batch.n_steps)),
        "agreement": agreement(batch, q0s, idx, refs),
    }


def fresh_process(batch_solver: str, runs: int) -> dict:
    """Import + first-call time of ``runs`` fresh interpreters (the on-disk numba cache already warm)."""
    code = _FRESH_CODE.format(
        l=PENDULUM["l"], g=PENDULUM["g"], mu=PENDULUM["mu"], A=REGIMES["falling"], omega=OMEGA,
        qa=Q0_RANGE[0], qb=Q0_RANGE[1], n=FRESH_N, p0=P0, t1=T1, rtol=RTOL, atol=ATOL, solver=batch_solver,
    )
    results, walls = [], []
    for _ in range(runs):
        t = time.perf_counter()
        proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
        walls.append(time.perf_counter() - t)
        if proc.returncode != 0:
            raise RuntimeError(f"fresh process failed (status {proc.returncode}):\n{proc.stderr}")
        results.append(json.loads(proc.stdout.strip().splitlines()[-1]))
    total = [r["total_s"] for r in results]
    return {
        "runs": runs,
        "n": FRESH_N,
        "import_s": statistics.median(r["import_s"] for r in results),
        "first_call_s": statistics.median(r["first_call_s"] for r in results),
        "import_plus_first_call_s": statistics.median(total),
        "import_plus_first_call_s_max": max(total),
        "process_wall_s": statistics.median(walls),
        "target_s": 1.0,
        "ok": statistics.median(total) < 1.0,
    }


def environment() -> dict:
    env = {
        "python": platform.python_version(),
        "machine": platform.machine(),
        "cpu_count": os.cpu_count(),
        "nofall": nofall.__version__,
        "numpy": np.__version__,
    }
    try:
        import numba

        env.update(numba=numba.__version__, numba_threads=numba.get_num_threads())
    except ImportError:  # pragma: no cover - numba is a hard dependency
        pass
    return env


def print_report(rows: list[dict], fresh: dict | None, env: dict) -> None:
    print(f"nofall {env['nofall']}, Python {env['python']}, {env['cpu_count']} CPUs, "
          f"numba threads {env.get('numba_threads', '?')}")
    print(f"l={PENDULUM['l']} m, g={PENDULUM['g']} m/s^2, mu={PENDULUM['mu']}, a(t)=A sin({OMEGA} t), "
          f"q0 in [{Q0_RANGE[0]}, {Q0_RANGE[1]}] rad, p0={P0} rad/s, t1={T1} s, rtol={RTOL}, atol={ATOL}")
    head = f"{'regime':<8} {'A':>4} {'N':>6} {'warm-up s':>9} {'batch s':>8} {'batch traj/s':>12} " \
           f"{'M':>4} {'ref s':>7} {'ref traj/s':>10} {'speed-up':>9}  statuses"
    print(head)
    print("-" * len(head))
    for r in rows:
        st = ", ".join(f"{k} {v}" for k, v in sorted(r["status_counts"].items()))
        print(f"{r['regime']:<8} {r['amplitude']:>4g} {r['n']:>6d} {r['warmup_s']:>9.3f} {r['batch_s']:>8.3f} "
              f"{r['batch_traj_per_s']:>12.1f} {r['reference_n']:>4d} {r['reference_s']:>7.2f} "
              f"{r['reference_traj_per_s']:>10.2f} {r['speedup']:>8.1f}x  {st}")
    print()
    for r in rows:
        a = r["agreement"]
        print(f"agreement ({r['regime']}): status {a['n_status_agree']}/{a['n_sampled']}, exit time within "
              f"{EXIT_TIME_TOL:g} s {a['n_exit_time_agree']}/{a['n_sampled']}, max |dt_exit| = "
              f"{a['max_exit_time_diff_s']:.3g} s -> {'OK' if a['ok'] else 'MISMATCH'}")
        for d in a["disagreements"]:
            print(f"    q0={d['q0']!r}: batch {d['batch']} (exit {d['batch_exit_time']!r}), "
                  f"reference {d['reference']} (exit {d['reference_exit_time']!r})")
    if fresh is not None:
        print()
        print(f"fresh process ({fresh['runs']} runs, {fresh['n']}-start batch, cache warm): import "
              f"{fresh['import_s']:.3f} s + first call {fresh['first_call_s']:.3f} s = "
              f"{fresh['import_plus_first_call_s']:.3f} s (max {fresh['import_plus_first_call_s_max']:.3f} s; "
              f"process wall {fresh['process_wall_s']:.3f} s; target < {fresh['target_s']:g} s -> "
              f"{'OK' if fresh['ok'] else 'SLOW'})")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=10000, help="batch size N (default: %(default)s)")
    ap.add_argument("--ref-sample", type=int, default=100, metavar="M",
                    help="starts run through the reference solver, evenly spread (default: %(default)s)")
    ap.add_argument("--repeat", type=int, default=1, help="timed batch calls after the warm-up; the best is reported (default: 1)")
    ap.add_argument("--fresh-runs", type=int, default=3, help="fresh processes timed, median reported; 0 skips (default: 3)")
    ap.add_argument("--regime", choices=sorted(REGIMES), action="append", help="run only this regime (repeatable)")
    ap.add_argument("--batch-solver", default="event",
                    help="solver of the batch; 'reference' loops (for development only) (default: %(default)s)")
    ap.add_argument("--json", type=Path, default=None, metavar="PATH", help="also write the results as JSON")
    args = ap.parse_args(argv)
    for name in ("n", "ref_sample", "repeat"):
        if getattr(args, name) < 1:
            ap.error(f"--{name.replace('_', '-')} must be >= 1, got {getattr(args, name)}")

    env = environment()
    rows = [
        run_regime(name, REGIMES[name], args.n, args.ref_sample, args.batch_solver, args.repeat)
        for name in (args.regime or list(REGIMES))
    ]
    # after the regimes, so the on-disk cache is warm, as it is for every process after the first
    fresh = fresh_process(args.batch_solver, args.fresh_runs) if args.fresh_runs > 0 else None
    print_report(rows, fresh, env)
    if args.json is not None:
        from nofall.io import write_json

        write_json(args.json, {
            "environment": env,
            "parameters": {"pendulum": PENDULUM, "omega": OMEGA, "q0_range": Q0_RANGE, "p0": P0, "t1": T1,
                           "rtol": RTOL, "atol": ATOL, "exit_time_tol": EXIT_TIME_TOL},
            "regimes": rows,
            "fresh_process": fresh,
            "command": [sys.executable, *sys.argv],
        })
        print(f"\nwrote {args.json}")
    return 0 if all(r["agreement"]["ok"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
