"""``simulate_sphere`` and ``simulate_sphere_batch``: the spherical event solver's Python entry points.

Order-5 Dormand–Prince with dense output on slip arcs, events (stop, stick, release, exit) located on
the dense output, stick arcs scanned on the margin (docs/sphere.md). Caps: ``max_steps`` (accepted +
rejected steps + stick-scan intervals) and ``max_events``; a run that hits one returns status "failed"
with a message, never NaN silently.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np

from nofall.core import arguments, limits
from nofall.solvers import _event_kernel as K
from nofall.sphere import _kernel
from nofall.sphere import _record as R
from nofall.sphere.model import PivotForcing, SphericalPendulum, check_start, check_starts


@dataclass(frozen=True)
class SphereTrajectory:
    """Samples t (n,) [s], u (n, 3), v (n, 3) [1/s], mode (n,) (1 slip, 0 stick); events [(t, kind)]."""

    t: np.ndarray
    u: np.ndarray
    v: np.ndarray
    mode: np.ndarray
    events: list[tuple[float, str]]
    status: str
    exit_time: float
    exit_azimuth: float
    message: str = ""
    stats: dict = field(default_factory=dict)


def kernel_args(pend: SphericalPendulum, forcing: PivotForcing, t0: float, t1: float, rtol: float, atol: float,
                v_max: float = 0.0):
    """(t0, t1, par, frc, eta, lip, dt, rtol, atol) for the compiled kernels, arguments checked.

    The limits are the planar solver's (``nofall.core.limits``): rtol and atol in their ranges, |t0|,
    |t1| <= T_MAX, and doubles near t0..t1 fine enough for the motion's shortest time scale (angular
    speed up to ``v_max`` [1/s]); beyond that a step could not advance t and a run could report its
    start as its state at t1."""
    if not isinstance(pend, SphericalPendulum) or not isinstance(forcing, PivotForcing):
        raise ValueError(f"pend must be a SphericalPendulum and forcing a PivotForcing, got {pend!r}, {forcing!r}")
    t0, t1 = arguments.finite("t0", t0), arguments.finite("t1", t1)
    if not t1 >= t0:
        raise ValueError(f"t1 must be >= t0, got t0={t0!r}, t1={t1!r}")
    rtol = arguments.within("rtol", arguments.positive("rtol", rtol), limits.RTOL_MIN, limits.RTOL_MAX)
    atol = arguments.within("atol", arguments.positive("atol", atol), limits.ATOL_MIN, limits.ATOL_MAX)
    tau = limits.time_scale(pend.l, pend.g, pend.mu, forcing.scale(), forcing.max_omega(), float(v_max),
                            0.0 if pend.friction is None else pend.friction.viscous)
    limits.check_time_resolution(t0, t1, tau)
    arguments.magnitude("t0", t0, limits.T_MAX)
    arguments.magnitude("t1", t1, limits.T_MAX)
    par = np.array([pend.l, pend.g, pend.mu, *pend.friction_args()], dtype=np.float64)
    eta = K.margin_band(pend.g, pend.mu, forcing.x.bound(), np.array([forcing.y.bound()]))
    lip = (pend.mu + 1.0) * forcing.lipschitz()
    dt = 2.0 * math.pi / max(forcing.max_omega(), 1e-300) / K.STICK_SAMPLES_PER_PERIOD
    return t0, t1, par, forcing.packed(), eta, lip, dt, rtol, atol


def simulate_sphere(pend: SphericalPendulum, forcing: PivotForcing, u0, v0=(0.0, 0.0, 0.0), t0: float = 0.0,
                    t1: float = 20.0, rtol: float = 1e-10, atol: float | None = None,
                    max_steps: int = 1_000_000, max_events: int = 100_000, stop_on_exit: bool = True,
                    ) -> SphereTrajectory:
    """One trajectory from u0 (unit, u_z >= 0) with du/dt = v0 (tangent) at t0, sampled at every step and
    event; atol defaults to 1e-3 rtol. With ``stop_on_exit=False`` it goes on below the horizontal."""
    u, v = check_start("u0", u0, "v0", v0)
    args = kernel_args(pend, forcing, t0, t1, rtol, 1e-3 * rtol if atol is None else atol,
                       float(np.linalg.norm(v)))
    caps = arguments.integer("max_steps", max_steps, 1), arguments.integer("max_events", max_events, 1)
    cap, ecap = 4096, 256
    cnt, wk = np.empty(R.N_COUNTERS, dtype=np.int64), _kernel.work()
    while True:
        tb, yb, mb = np.empty(cap), np.empty((cap, 6)), np.empty(cap, dtype=np.int64)
        et, ek = np.empty(ecap), np.empty(ecap, dtype=np.int64)
        # numba's Dispatcher stub declares no parameters for a call with unpacked tuples
        status, _, t_exit, fail = _kernel.integrate(cnt, wk, u, v, *args, *caps,  # type: ignore[call-arg]
                                                        arguments.boolean("stop_on_exit", stop_on_exit), True,
                                                        tb, yb, mb, et, ek)
        if fail != R.FAIL_BUFFER:
            break
        cap, ecap = cap * 8, ecap * 8
    n, ne = int(cnt[R.C_REC]), int(cnt[R.C_EV])
    ue = yb[n - 1, :3]
    return SphereTrajectory(
        t=tb[:n].copy(), u=yb[:n, :3].copy(), v=yb[:n, 3:].copy(), mode=mb[:n].copy(),
        events=[(float(et[i]), R.EVENT_KINDS[int(ek[i])]) for i in range(ne)], status=R.STATUSES[status],
        exit_time=float(t_exit), exit_azimuth=math.atan2(ue[1], ue[0]) if status == R.ST_EXIT else math.nan,
        message=R.FAIL_MESSAGES[fail],
        stats={"n_steps": int(cnt[R.C_STEPS]), "n_rejected": int(cnt[R.C_REJ]), "n_rhs": int(cnt[R.C_RHS]),
               "n_stick_scan": int(cnt[R.C_SCAN])})


def simulate_sphere_batch(pend: SphericalPendulum, forcing: PivotForcing, U0, V0, t0: float, t1: float,
                          rtol: float = 1e-10, atol: float | None = None, max_steps: int = 1_000_000,
                          max_events: int = 100_000) -> dict[str, np.ndarray]:
    """End states of every start (rows of U0, V0: (n, 3)), in parallel: status, exit_time, exit_azimuth,
    u_end, v_end, n_steps, n_rhs, n_events, fail_code."""
    U, V = np.asarray(U0, dtype=np.float64), np.asarray(V0, dtype=np.float64)
    if U.ndim != 2 or U.shape[1:] != (3,) or V.shape != U.shape:
        raise ValueError(f"U0 and V0 must both have shape (n, 3), got {U.shape} and {V.shape}")
    check_starts("U0", U, "V0", V)
    args = kernel_args(pend, forcing, t0, t1, rtol, 1e-3 * rtol if atol is None else atol,
                       float(np.linalg.norm(V, axis=1).max()) if V.shape[0] else 0.0)
    caps = arguments.integer("max_steps", max_steps, 1), arguments.integer("max_events", max_events, 1)
    n = U.shape[0]
    status, exit_time, y_end = np.empty(n, dtype=np.int64), np.empty(n), np.empty((n, 6))
    n_steps, n_rhs, n_events, fail = (np.empty(n, dtype=np.int64) for _ in range(4))
    _kernel.integrate_batch(np.ascontiguousarray(U), np.ascontiguousarray(V), *args, *caps,  # type: ignore[call-arg]
                            numba.get_num_threads(),
                            status, exit_time, y_end, n_steps, n_rhs, n_events, fail)
    names = np.array(R.STATUSES)[status]
    az = np.where(status == R.ST_EXIT, np.arctan2(y_end[:, 1], y_end[:, 0]), np.nan)
    return {"status": names, "exit_time": exit_time, "exit_azimuth": az, "u_end": y_end[:, :3],
            "v_end": y_end[:, 3:], "n_steps": n_steps, "n_rhs": n_rhs, "n_events": n_events, "fail_code": fail}
