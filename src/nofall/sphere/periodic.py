"""Periodic motions of the spherical pendulum: fixed points of the stroboscopic map (docs/sphere.md §11).

For a T-periodic pivot forcing the stroboscopic map P: (u, v)(t0) -> (u, v)(t0 + T) is continuous
wherever the motion stays above the horizontal (right-uniqueness, continuous dependence); a fixed point
whose period stays up is a motion that never falls, for all time. Two kinds of orbit, as on the plane:

* stick–slip: at a time tau inside a stick episode the orbit rests at u_s, and every nearby start that
  sticks again at tau + T continues alike, so the velocity directions collapse (multipliers 0, 0). The
  unknown is the rest position, in the chart (x, y) = (u_x, u_y) of the upper hemisphere: the stick map
  R(x, y) = (u_x, u_y)(tau + T) from rest at (x, y) at tau, solved for R(x, y) = (x, y) by scipy's
  hybrid Newton (``scipy.optimize.root``) with a central-difference Jacobian DR. Its eigenvalues are the
  nontrivial multipliers (for an orbit in the plane y = 0: the in-plane one, which is the planar map's
  slope, and the transverse one).
* slip only: the same Newton on P in the chart (x, y, v_x, v_y) (u_z = sqrt(1 - x^2 - y^2) > 0,
  v_z = -(x v_x + y v_y) / u_z): regular at the upright, where the interesting motion is, and on every
  orbit that stays above the horizontal. The multipliers are the eigenvalues of the 4 x 4
  central-difference Jacobian of P.

Everything here is floating-point evidence: the orbit is re-simulated from its point for one period;
``residual`` is |(u, v)(t0 + T) - (u, v)(t0)| of that run and ``min_height`` its lowest u_z over the
samples. It is not a proof that a true orbit exists nearby.
Units: t [s], u dimensionless, v = du/dt [1/s]; theta is the polar angle from the upright [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from nofall.core import arguments
from nofall.sphere.model import PivotForcing, SphericalPendulum, check_start
from nofall.sphere.solve import SphereTrajectory, simulate_sphere

#: Finite-difference step of the Jacobians in the chart (x, y[, v_x, v_y]).
FD_STEP = 1e-7
#: Warm-up periods run from the start to look for stick episodes.
N_WARMUP = 2
#: Stick episodes tried as the stick–slip unknown (in time order).
MAX_CANDIDATES = 6
#: Function evaluations of one Newton solve (scipy's hybr ``maxfev``).
MAX_FEV = 60
KINDS = ("rest", "stick_slip", "slip")


@dataclass(frozen=True)
class SpherePeriodicOrbit:
    """A closed orbit of period ``period`` [s] through (u0, v0) at time t0 [s].

    For a stick–slip orbit t0 lies inside a stick episode and v0 = 0. ``residual``: the 6-vector norm of
    (u, v)(t0 + T) - (u0, v0) of the one-period re-simulation ``trajectory``; ``theta_range`` (min, max
    polar angle) and ``min_height`` (min u_z) over its samples; ``n_stick`` stick episodes per period (a
    rest held all period counts 1). ``multipliers``: eigenvalues of the monodromy, largest modulus first
    (stick–slip: those of DR, then 0, 0; rest: 1, 1, 0, 0 — a rest inside a continuum of rests).
    ``stable``: every |multiplier| < 1, or a rest (Lyapunov stable, not attracting). ``kind``: "rest", "stick_slip" or "slip". ``n_runs``: one-period
    runs of the search (its cost).
    """

    u0: np.ndarray
    v0: np.ndarray
    t0: float
    period: float
    residual: float
    multipliers: tuple
    theta_range: tuple[float, float]
    min_height: float
    n_stick: int
    stable: bool
    kind: str
    n_runs: int
    trajectory: SphereTrajectory

    @property
    def motion(self) -> float:
        """max |u(t) - u0| over the samples of the period: how far the orbit moves (0 for a rest)."""
        return float(np.linalg.norm(self.trajectory.u - self.u0, axis=1).max())

    @property
    def max_multiplier(self) -> float:
        """The largest |multiplier|."""
        return float(max(abs(z) for z in self.multipliers))


def chart_u(x: float, y: float) -> np.ndarray:
    """u of the upper-hemisphere chart point (x, y), x^2 + y^2 < 1."""
    return np.array([x, y, math.sqrt(max(0.0, (1.0 - math.hypot(x, y)) * (1.0 + math.hypot(x, y))))])


def chart_state(c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(u, v) of the chart point c = (x, y, v_x, v_y): v_z makes v tangent at u."""
    u = chart_u(float(c[0]), float(c[1]))
    return u, np.array([c[2], c[3], -(c[0] * c[2] + c[1] * c[3]) / u[2]])


class _Map:
    """One-period runs of a fixed pendulum, forcing and tolerance, counted."""

    def __init__(self, pend: SphericalPendulum, f: PivotForcing, period: float, rtol: float) -> None:
        self.pend, self.f, self.period, self.rtol, self.n = pend, f, period, rtol, 0

    def run(self, u: np.ndarray, v: np.ndarray, t0: float) -> SphereTrajectory:
        """One period from (u, v) at t0."""
        self.n += 1
        return simulate_sphere(self.pend, self.f, u, v, t0=t0, t1=t0 + self.period, rtol=self.rtol)

    def stick_map(self, xy: np.ndarray, tau: float) -> np.ndarray:
        """R(x, y) - (x, y); NaN where the run from rest falls, fails or is not at rest at tau + T."""
        if not math.hypot(xy[0], xy[1]) < 1.0:
            return np.full(2, np.nan)
        tr = self.run(chart_u(*xy), np.zeros(3), tau)
        if tr.status != "survived" or int(tr.mode[-1]) != 0:
            return np.full(2, np.nan)
        return tr.u[-1, :2] - xy

    def strobe(self, c: np.ndarray, t0: float) -> np.ndarray:
        """P(c) - c in the chart (x, y, v_x, v_y); NaN where the run falls or fails."""
        if not math.hypot(c[0], c[1]) < 1.0:
            return np.full(4, np.nan)
        tr = self.run(*chart_state(c), t0)
        if tr.status != "survived":
            return np.full(4, np.nan)
        return np.concatenate([tr.u[-1, :2], tr.v[-1, :2]]) - c


def _jacobian(F, x: np.ndarray) -> np.ndarray:
    """Central differences of F (which returns G(x) - x) plus the identity: the Jacobian of G at x."""
    n = x.size
    J = np.empty((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = FD_STEP
        J[:, j] = (F(x + e) - F(x - e)) / (2.0 * FD_STEP)
    return J + np.eye(n)


def _newton(F, x0: np.ndarray) -> np.ndarray | None:
    """A root of F near x0 (scipy's hybr with the central-difference Jacobian), None if none converged."""
    try:
        # scipy-stubs spells hybr's maxfev option "maxffev"; scipy's _root_hybr takes maxfev
        sol = optimize.root(F, x0, jac=lambda x: _jacobian(F, x) - np.eye(x.size), method="hybr",  # type: ignore[call-overload]
                            options={"xtol": 1e-15, "maxfev": MAX_FEV})
    except (ValueError, np.linalg.LinAlgError):
        return None
    x = np.asarray(sol.x, dtype=float)
    return x if np.all(np.isfinite(x)) and np.all(np.isfinite(F(x))) else None


def stick_episodes(tr: SphereTrajectory) -> list[tuple[float, float, np.ndarray]]:
    """(t_begin, t_end, u) of each stick episode of ``tr`` (a run that starts at rest starts in one)."""
    out: list[tuple[float, float, np.ndarray]] = []
    begin, u = (float(tr.t[0]), tr.u[0].copy()) if int(tr.mode[0]) == 0 else (None, tr.u[0])
    for t, kind in tr.events:
        if kind == "stick":
            i = min(int(np.searchsorted(tr.t, t, side="right")), tr.t.size - 1)
            begin, u = t, tr.u[i].copy()
        elif kind == "release" and begin is not None:
            out.append((begin, t, u))
            begin = None
    if begin is not None:
        out.append((begin, float(tr.t[-1]), u))
    return out


def _orbit(m: _Map, u: np.ndarray, v: np.ndarray, t0: float, tol: float, kind: str,
           mults: np.ndarray) -> SpherePeriodicOrbit | None:
    """Re-simulate one period from (u, v, t0); the orbit if it closes to ``tol`` and stays up."""
    tr = m.run(u, v, t0)
    if tr.status != "survived":
        return None
    residual = float(np.linalg.norm(np.concatenate([tr.u[-1] - u, tr.v[-1] - v])))
    height = float(np.min(tr.u[:, 2]))
    if not (residual <= tol and height >= 0.0):
        return None
    n_stick = sum(1 for _, k in tr.events if k == "stick") or int(int(tr.mode[0]) == 0 and not np.any(v))
    if not tr.events and not np.any(tr.mode) and not np.any(v):
        # held all period, whichever search found it: a rest among rests (DR = I), not a moving orbit
        kind, mults = "rest", np.array([1.0, 1.0, 0.0, 0.0])
    mults = mults[np.argsort(-np.abs(mults), kind="stable")]
    ms = tuple(complex(z) if abs(complex(z).imag) > 0.0 else float(complex(z).real) for z in mults)
    theta = np.arctan2(np.hypot(tr.u[:, 0], tr.u[:, 1]), tr.u[:, 2])
    return SpherePeriodicOrbit(u0=np.asarray(u, dtype=float).copy(), v0=np.asarray(v, dtype=float).copy(),
                               t0=float(t0), period=m.period, residual=residual, multipliers=ms,
                               theta_range=(float(theta.min()), float(theta.max())), min_height=height,
                               n_stick=int(n_stick), stable=bool(max(abs(z) for z in ms) < 1.0) or kind == "rest",
                               kind=kind, n_runs=m.n, trajectory=tr)


def _try_stick(m: _Map, warm: list[SphereTrajectory], t0: float, tol: float) -> SpherePeriodicOrbit | None:
    T = m.period
    for t_b, t_e, u_s in [ep for tr in warm for ep in stick_episodes(tr)][:MAX_CANDIDATES]:
        tau = 0.5 * (t_b + t_e)
        tau -= math.floor((tau - t0) / T) * T  # the same phase, in [t0, t0 + T)
        xy = _newton(lambda z, tau=tau: m.stick_map(z, tau), np.asarray(u_s[:2], dtype=float))
        if xy is None:
            continue
        DR = _jacobian(lambda z, tau=tau: m.stick_map(z, tau), xy)
        if not np.all(np.isfinite(DR)):
            continue  # a neighbour does not stick again at tau + T: the stick is not robust
        mults = np.concatenate([np.linalg.eigvals(DR), np.zeros(2)])
        orbit = _orbit(m, chart_u(*xy), np.zeros(3), tau, tol, "stick_slip", mults)
        if orbit is not None:
            return orbit
    return None


def find_periodic_sphere(pend: SphericalPendulum, f: PivotForcing, u0, v0=(0.0, 0.0, 0.0), t0: float = 0.0,
                         period: float | None = None, tol: float = 1e-10, *, rtol: float = 1e-12,
                         ) -> SpherePeriodicOrbit | None:
    """A periodic orbit of period ``period`` [s] (default ``f.period()``) near the start (u0, v0) at t0, or None.

    The start is run ``N_WARMUP`` periods; if it sticks, the stick–slip solve runs from its stick episodes,
    else (or if that finds nothing) the 4-D Newton from the warm-up's states whole periods after t0, then
    from the start itself. The orbit is returned only if its one-period re-simulation at ``rtol`` closes to
    ``tol`` and stays above the horizontal (module docstring: what that shows). Bad input raises ValueError
    naming the argument before any integration.
    """
    if not isinstance(pend, SphericalPendulum) or not isinstance(f, PivotForcing):
        raise ValueError(f"pend must be a SphericalPendulum and f a PivotForcing, got {pend!r}, {f!r}")
    u, v = check_start("u0", u0, "v0", v0)
    t0, tol, rtol = arguments.finite("t0", t0), arguments.positive("tol", tol), arguments.positive("rtol", rtol)
    if period is None:
        period = f.period()
    T = arguments.positive("period", period)
    m = _Map(pend, f, T, rtol)
    warm = [m.run(u, v, t0)]
    while len(warm) < N_WARMUP and warm[-1].status == "survived":
        warm.append(m.run(warm[-1].u[-1], warm[-1].v[-1], float(warm[-1].t[-1])))
    orbit = _try_stick(m, warm, t0, tol)
    if orbit is not None:
        return orbit
    # A survivor nears an unstable orbit along its stable directions: its states whole periods later are
    # the better first guesses.
    guesses = [np.concatenate([tr.u[-1, :2], tr.v[-1, :2]]) for tr in warm if tr.status == "survived"]
    for c0 in guesses + [np.concatenate([u[:2], v[:2]])]:
        c = _newton(lambda z: m.strobe(z, t0), c0)
        if c is None:
            continue
        M = _jacobian(lambda z: m.strobe(z, t0), c)
        if not np.all(np.isfinite(M)):
            continue
        orbit = _orbit(m, *chart_state(c), t0, tol, "slip", np.linalg.eigvals(M))
        if orbit is not None:
            return orbit
    return None
