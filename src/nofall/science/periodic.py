"""Periodic non-falling solutions: fixed points of the stroboscopic map of a periodic forcing.

For a T-periodic a(t) the stroboscopic map P: x(t0) -> x(t0 + T), x = (q [rad], p [rad/s]), is
continuous wherever the solution stays in [0, pi]; a fixed point whose period stays in [0, pi] is a
solution that never falls, for all time (the seed's "periodic solutions without falling").

Two kinds of orbit, two solvers:

* stick–slip: if the orbit sticks (p = 0, q frozen) during the period, every start near it that stops
  near the same angle continues alike, so P has rank <= 1 there. The unknown is the stick angle: at a
  time tau inside a stick episode the orbit is (q_s, 0), and R(q) = q(tau + T) from (q, 0, tau) is a
  1-D map whose fixed point is found by bracketing (``scipy.optimize.brentq``). Its slope R' is the
  nontrivial multiplier; the other is 0 (the collapsed p direction).
* slip only: 2-D Newton (``scipy.optimize.root``, MINPACK hybrid) on P(x) - x with a central
  finite-difference Jacobian; the multipliers are the eigenvalues of the monodromy matrix from the
  variational equations along the closed orbit (scipy DOP853, saltation at reversals).

Everything here is floating-point evidence: the orbit is re-simulated from its point for one period
with the event solver, ``residual`` is |P(x) - x| of that run and ``q_range`` / ``min_margin`` are
taken from its samples (every stop p = 0, hence every extremum of q, is a sample). It is not a proof
that a true orbit exists nearby (that needs validated integration). Unstable orbits are the point:
start from a Ważewski survivor's state, which shadows them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy import integrate, interpolate, optimize

from nofall.core import arguments
from nofall.core.forcing import Forcing
from nofall.core.model import STICK, Pendulum, viscous
from nofall.core.trajectory import Trajectory
from nofall.simulation import batch_from_trajectories, simulate, simulate_batch

#: Relative tolerance for ``period`` being an integer multiple of ``Forcing.period()``.
PERIOD_MULTIPLE_RTOL = 1e-9
#: Finite-difference step of the stick map's slope [rad] and of the 2-D Jacobian (scaled down for
#: strongly unstable maps so that h |DP| stays in the linear range, see ``_jacobian``).
FD_STEP = 1e-7
#: Batches smaller than this run serially (each trajectory is computed alike either way): a parallel
#: batch costs a thread-pool launch (~20 ms per call measured on a busy 2-core machine), more than the
#: 45 one-period runs of a bracket search, and sweeps already run jobs side by side.
SERIAL_BELOW = 64
#: Warm-up periods simulated from the start to look for stick episodes.
N_WARMUP = 2
#: Stick episodes tried as the stick–slip unknown (in time order).
MAX_CANDIDATES = 6
#: Offsets of the bracket search around a stick angle: 1e-13 * 4**j rad, j = 0 .. 21 (up to ~0.44 rad).
_BRACKET_OFFSETS = 1e-13 * 4.0 ** np.arange(22)


@dataclass(frozen=True)
class PeriodicOrbit:
    """A closed orbit of period ``period`` [s] through (q0 [rad], p0 [rad/s]) at time t0 [s].

    ``t0`` lies in [t0_start, t0_start + period) of the search; for a stick–slip orbit it is a time
    inside a stick episode and ``p0 == 0.0`` exactly. ``residual`` = |P(x) - x| (Euclidean in (q, p)) of
    the one-period re-simulation ``trajectory``; ``q_range`` = (min q, max q) and ``min_margin`` = min of
    min(q, pi - q) [rad] over its samples; ``n_stick`` stick episodes per period (a rest state held all
    period counts 1). ``multipliers``: eigenvalues of the monodromy (stick–slip: (R', 0.0), R' the slope
    of the stick-angle return map). ``stable``: every |multiplier| < 1, or ``neutral``. ``neutral``: a
    rest state inside a continuum of rest states (R(q) = q on both sides, multipliers (1, 0)): Lyapunov
    stable, not attracting. ``kind``: "rest", "stick_slip" or "slip". ``n_runs``: event-solver
    trajectories integrated by the search (its cost).
    """

    q0: float
    p0: float
    t0: float
    period: float
    residual: float
    multipliers: tuple
    q_range: tuple[float, float]
    min_margin: float
    n_stick: int
    stable: bool
    trajectory: Trajectory
    kind: str
    neutral: bool = False
    n_runs: int = 0

    @property
    def max_multiplier(self) -> float:
        """max |multiplier| (the growth of a perturbation per period)."""
        return float(max(abs(m) for m in self.multipliers))


class _Map:
    """End states after one period from a batch of starts, with fixed solver settings; counts runs."""

    def __init__(self, pend, forcing, period, rtol, atol, options):
        self.pend, self.forcing, self.period = pend, forcing, period
        self.rtol, self.atol, self.options = rtol, atol, options
        self.n = 0

    def ends(self, q, p, t0, stop_on_exit=True):
        q = np.atleast_1d(np.asarray(q, dtype=float))
        p = np.broadcast_to(np.asarray(p, dtype=float), q.shape)
        self.n += q.size
        if q.size < SERIAL_BELOW:
            trs = [simulate(self.pend, self.forcing, float(a), float(b), t0, t0 + self.period, solver="event",
                            rtol=self.rtol, atol=self.atol, stop_on_exit=stop_on_exit, **self.options)
                   for a, b in zip(q, p)]
            return batch_from_trajectories(trs, "event")
        return simulate_batch(self.pend, self.forcing, q, p, t0, t0 + self.period, rtol=self.rtol,
                              atol=self.atol, solver="event", stop_on_exit=stop_on_exit, **self.options)

    def run(self, q, p, t0, t1):
        self.n += 1
        return simulate(self.pend, self.forcing, q, p, t0, t1, solver="event", rtol=self.rtol,
                        atol=self.atol, stop_on_exit=True, **self.options)


def resolve_period(forcing: Forcing, period: float | None) -> float:
    """The period [s] to search: ``forcing.period()`` by default; a given one must be a positive
    integer multiple of it (any positive value for a constant law). Raises ValueError naming it."""
    if period is None:
        if forcing.is_constant:
            raise ValueError(f"period must be given for the constant forcing law {forcing.to_dict()}, got None")
        return forcing.period()
    T = arguments.positive("period", period)
    if forcing.is_constant:
        return T
    base = forcing.period()
    k = round(T / base)
    if k < 1 or abs(T - k * base) > PERIOD_MULTIPLE_RTOL * T:
        raise ValueError(f"period must be an integer multiple of the forcing's period {base!r} s, got {period!r}")
    return T


def _check(pend, forcing, q0, p0, t0, tol, rtol, atol):
    if not isinstance(pend, Pendulum):
        raise ValueError(f"pend must be a nofall.Pendulum, got {type(pend).__name__}")
    if not isinstance(forcing, Forcing):
        raise ValueError(f"forcing must be a nofall.Forcing, got {type(forcing).__name__}")
    q0 = arguments.finite("q0", q0)
    if not 0.0 <= q0 <= math.pi:
        raise ValueError(f"q0 must lie in [0, pi], got {q0!r}")
    return (q0, arguments.finite("p0", p0), arguments.finite("t0", t0), arguments.positive("tol", tol),
            arguments.positive("rtol", rtol), arguments.positive("atol", atol))


def stick_episodes(tr: Trajectory) -> list[tuple[float, float, float]]:
    """(t_begin, t_end, q) [s, s, rad] of every stick episode of ``tr`` (one running at an end is cut there)."""
    out, start = [], None
    if len(tr.mode) and int(tr.mode[0]) == STICK and tr.p[0] == 0.0:
        start = (float(tr.t[0]), float(tr.q[0]))
    for e in tr.events:
        if e.kind == "stick":
            start = (e.t, e.q)
        elif e.kind == "release" and start is not None:
            out.append((start[0], e.t, start[1]))
            start = None
    if start is not None and tr.mode_end == "stick":
        out.append((start[0], tr.t_end, start[1]))
    return out


def stick_start(pend: Pendulum, forcing: Forcing, q0: float, p0: float, t0: float, period: float, *,
                rtol: float = 1e-12, atol: float = 1e-14) -> tuple[float, float] | None:
    """(q_s [rad], tau [s]): the stick angle and the middle time, in [t0, t0 + period), of the longest
    stick episode of the orbit through (q0 [rad], p0 [rad/s]) at t0 [s]; None if it does not stick.

    The run from the point covers two periods so that an episode across t0 + period is seen whole;
    episodes that begin in [t0, t0 + period) and end before t0 + 2 period are taken. Floating point
    only: it chooses where a stick–slip proof starts, never what it proves.
    """
    period = arguments.positive("period", period)
    q0, p0, t0, _, rtol, atol = _check(pend, forcing, q0, p0, t0, period, rtol, atol)
    tr = simulate(pend, forcing, q0, p0, t0, t0 + 2.0 * period, rtol=rtol, atol=atol)
    if tr.status != "survived":
        return None
    whole = [ep for ep in stick_episodes(tr) if t0 <= ep[0] < t0 + period and ep[1] < tr.t_end]
    if not whole:
        return None
    t_b, t_e, q_s = max(whole, key=lambda ep: ep[1] - ep[0])
    tau = 0.5 * (t_b + t_e)
    return float(q_s), float(tau - math.floor((tau - t0) / period) * period)


def _stick_fixed_point(m: _Map, q_s: float, tau: float) -> float | None:
    """A root of g(q) = R(q) - q near q_s, R the angle at tau + T from (q, 0, tau); None if no bracket."""
    def g_batch(qs):
        res = m.ends(qs, 0.0, tau)
        g = res.q_end - qs
        g[res.status == "failed"] = np.nan
        return g

    g0 = g_batch([q_s])[0]
    if g0 == 0.0:
        return q_s
    qs = np.concatenate([q_s - _BRACKET_OFFSETS[::-1], [q_s], q_s + _BRACKET_OFFSETS])
    qs = qs[(qs >= 0.0) & (qs <= math.pi)]
    g = g_batch(qs)
    i0 = int(np.flatnonzero(qs == q_s)[0])
    exact = np.flatnonzero(g == 0.0)
    changes = [i for i in range(len(qs) - 1) if np.isfinite(g[i]) and np.isfinite(g[i + 1]) and g[i] * g[i + 1] < 0.0]
    if exact.size:
        return float(qs[exact[np.argmin(np.abs(exact - i0))]])
    if not changes:
        return None
    i = min(changes, key=lambda j: abs(j + 0.5 - i0))  # the sign change nearest the start
    return float(optimize.brentq(lambda q: g_batch([q])[0], qs[i], qs[i + 1], xtol=1e-16, rtol=4.0 * np.finfo(float).eps, maxiter=200))


def _stick_multipliers(m: _Map, q: float, tau: float) -> tuple[tuple, bool] | None:
    """((R', 0.0), neutral) by central differences, or None if the neighbours do not end stuck."""
    h = FD_STEP
    for _ in range(4):
        # one-sided at q = 0 or pi (a rest state lying flat, held by friction)
        qs = np.array([max(q - h, 0.0), min(q + h, math.pi)])
        if qs[1] == qs[0]:
            return None
        res = m.ends(qs, 0.0, tau)
        if np.all(res.status == "survived") and np.all(res.p_end == 0.0):
            slope = float((res.q_end[1] - res.q_end[0]) / (qs[1] - qs[0]))
            if abs(slope) * h <= 1e-4:
                neutral = bool(np.all(res.q_end == qs))  # R(q) = q exactly: a continuum of rest states
                return (1.0 if neutral else slope, 0.0), neutral
        h *= 0.01
    return None


def _jacobian(m: _Map, x: np.ndarray, t0: float) -> np.ndarray:
    """Central-difference Jacobian of P at x; the step shrinks until h |DP| <= 1e-4 (linear range)."""
    h = FD_STEP * 10.0
    for _ in range(6):
        dq = np.array([h, -h, 0.0, 0.0])
        dp = np.array([0.0, 0.0, h, -h])
        res = m.ends(x[0] + dq, x[1] + dp, t0, stop_on_exit=False)
        J = np.array([[res.q_end[0] - res.q_end[1], res.q_end[2] - res.q_end[3]],
                      [res.p_end[0] - res.p_end[1], res.p_end[2] - res.p_end[3]]]) / (2.0 * h)
        if not np.all(np.isfinite(J)) or np.any(res.status == "failed"):
            return np.full((2, 2), np.nan)
        if np.max(np.abs(J)) * h <= 1e-4:
            return J
        h = 1e-5 / np.max(np.abs(J))
    return J


def _slip_mu(pend: Pendulum, p: float) -> tuple[float, float]:
    """(mu(|p|), mu'(|p|) [s/rad]) of the pendulum's friction law on a slip arc."""
    if pend.friction is None:
        return pend.mu, 0.0
    v = abs(p)
    return float(pend.friction.mu_of(v)), float(pend.friction.dmu_dv(v))


def _slip_jacobian(pend: Pendulum, forcing: Forcing, t: float, q: float, p: float, s: float, sig: float) -> np.ndarray:
    """d(q', p')/d(q, p) of the slip branch (s = sign p, sig = sign N fixed) of p' = F - (mu(|p|)/l)|N| s
    - c p; units 1, s / 1/s^2, 1/s. d|N|/dp = -2 l p sig and d mu(|p|)/dp = mu'(|p|) s give
    dp'/dp = 2 mu sig s p - (mu'/l)|N| - c."""
    a = float(forcing(t))
    sq, cq = math.sin(q), math.cos(q)
    mu, dmu = _slip_mu(pend, p)
    k = mu * sig * s / pend.l
    n_abs = abs(a * cq + pend.g * sq - pend.l * p * p)
    return np.array([[0.0, 1.0],
                     [(a * cq + pend.g * sq) / pend.l - k * (pend.g * cq - a * sq),
                      2.0 * k * pend.l * p - dmu * n_abs / pend.l - viscous(pend)]])


def _arc_flow(pend, forcing, t_a, t_b, x, s, sig, rtol, atol) -> np.ndarray:
    """Fundamental matrix of the variational equation over one slip arc [t_a, t_b] from state x."""
    c = viscous(pend)

    def rhs(t, y):
        q, p = y[0], y[1]
        a = float(forcing(t))
        n = a * math.cos(q) + pend.g * math.sin(q) - pend.l * p * p
        dp = (a * math.sin(q) - pend.g * math.cos(q)) / pend.l - (_slip_mu(pend, p)[0] / pend.l) * sig * s * n - c * p
        A = _slip_jacobian(pend, forcing, t, q, p, s, sig)
        return np.concatenate([[p, dp], (A @ y[2:].reshape(2, 2)).ravel()])

    y0 = np.concatenate([x, np.eye(2).ravel()])
    sol = integrate.solve_ivp(rhs, (t_a, t_b), y0, method="DOP853", rtol=rtol, atol=atol)
    if not sol.success:
        raise ArithmeticError(sol.message)
    return sol.y[2:, -1].reshape(2, 2)


def variational_monodromy(pend: Pendulum, forcing: Forcing, tr: Trajectory, rtol: float = 1e-12,
                          atol: float = 1e-14) -> np.ndarray | None:
    """Monodromy of a slip-only run ``tr`` from the variational equations (scipy DOP853), or None.

    The equations are those of the pendulum's friction law (Coulomb, or Stribeck mu(|p|) with the
    viscous term -c p). Arcs are cut at the run's events; a reversal (p crossing 0 with mu > 0, where
    the field jumps) adds the saltation matrix diag(1, p'+/p'-), with mu(0+) = mu_s there; a normal
    flip needs none (|N| is continuous). With mu = 0 the field is smooth (the viscous term is too), so
    the whole run is one arc (a stick there is the solver's round-off hold at an equilibrium, not
    friction). Returns None if ``tr`` sticks with mu > 0 (then P has rank <= 1), or if it reverses
    under a Stribeck curve with delta < 1 (mu'(0+) = -inf: the variational equation is singular there).
    """
    frictionless = pend.mu == 0.0
    if not frictionless and any(e.kind in ("stick", "release") for e in tr.events):
        return None
    law = pend.law
    if not frictionless and law.delta < 1.0 and law.mu_s > law.mu_d and any(e.kind == "cross" for e in tr.events):
        return None
    cuts = [] if frictionless else [e for e in tr.events if e.kind in ("cross", "normal_flip")]
    t_a, x = float(tr.t[0]), np.array([tr.q[0], tr.p[0]])
    s = 1.0 if x[1] >= 0.0 else -1.0
    if x[1] == 0.0 and not frictionless:
        s = float(np.sign(tr.p[np.flatnonzero(tr.p != 0.0)[0]])) if np.any(tr.p != 0.0) else 1.0
    M = np.eye(2)
    for e in cuts + [None]:
        t_b = tr.t_end if e is None else e.t
        q_mid, p_mid = (float(v) for v in tr.sample(0.5 * (t_a + t_b)))
        a_mid = float(forcing(0.5 * (t_a + t_b)))
        sig = 1.0 if a_mid * math.cos(q_mid) + pend.g * math.sin(q_mid) - pend.l * p_mid ** 2 >= 0.0 else -1.0
        if t_b > t_a:
            M = _arc_flow(pend, forcing, t_a, t_b, x, s, sig, rtol, atol) @ M
        if e is None:
            break
        if e.kind == "cross":
            a = float(forcing(e.t))
            n0 = abs(a * math.cos(e.q) + pend.g * math.sin(e.q))
            F = (a * math.sin(e.q) - pend.g * math.cos(e.q)) / pend.l
            before, after = F - pend.mu * n0 * s / pend.l, F + pend.mu * n0 * s / pend.l
            M = np.diag([1.0, after / before]) @ M
            s = -s
        t_a, x = e.t, np.array([e.q, e.p])
    return M


def _slip_fixed_point(m: _Map, q0: float, p0: float, t0: float) -> np.ndarray | None:
    """2-D Newton (scipy's hybrid method) on P(x) - x from (q0, p0) at t0; None if it does not converge."""
    def F(x):
        res = m.ends([x[0]], [x[1]], t0, stop_on_exit=False)
        if res.status[0] == "failed":
            return np.array([np.nan, np.nan])
        return np.array([res.q_end[0] - x[0], res.p_end[0] - x[1]])

    def jac(x):
        return _jacobian(m, np.asarray(x, dtype=float), t0) - np.eye(2)

    try:
        # scipy-stubs spells hybr's maxfev option "maxffev"; scipy's _root_hybr takes maxfev
        sol = optimize.root(F, np.array([q0, p0]), jac=jac, method="hybr",  # type: ignore[call-overload]
                            options={"xtol": 1e-15, "maxfev": 60})
    except (ValueError, np.linalg.LinAlgError):
        return None
    x = np.asarray(sol.x, dtype=float)
    return x if np.all(np.isfinite(x)) and 0.0 <= x[0] <= math.pi else None


def _orbit(m: _Map, q: float, p: float, t0: float, tol: float, kind: str, mults, neutral: bool) -> PeriodicOrbit | None:
    """Re-simulate one period from (q, p, t0); the orbit if it closes to ``tol`` and stays in [0, pi]
    (closed: a rest state lying flat at q = 0 or pi, held by friction, has min_margin 0)."""
    tr = m.run(q, p, t0, t0 + m.period)
    if tr.status != "survived":
        return None
    residual = float(math.hypot(tr.q_end - q, tr.p_end - p))
    margin = float(np.min(np.minimum(tr.q, math.pi - tr.q)))
    if not (residual <= tol and margin >= 0.0):
        return None
    n_stick = tr.count("stick") or int(int(tr.mode[0]) == STICK and p == 0.0)
    if kind == "stick_slip" and not tr.events and int(tr.mode[0]) == STICK and p == 0.0:
        kind = "rest"  # held by friction all period (a slip orbit keeps "slip": mu = 0 holds nothing)
    orbit = PeriodicOrbit(q0=float(q), p0=float(p), t0=float(t0), period=m.period, residual=residual,
                          multipliers=(), q_range=(float(np.min(tr.q)), float(np.max(tr.q))), min_margin=margin,
                          n_stick=int(n_stick), stable=False, trajectory=tr, kind=kind, neutral=neutral, n_runs=m.n)
    return _with_multipliers(orbit, mults, neutral)


def _with_multipliers(orbit: PeriodicOrbit, mults, neutral: bool) -> PeriodicOrbit:
    """``orbit`` with these multipliers (real where they are) and the ``stable`` flag they imply."""
    mults = tuple(complex(z) if abs(complex(z).imag) > 0.0 else float(complex(z).real) for z in mults)
    stable = bool(max(abs(z) for z in mults) < 1.0) or neutral
    return replace(orbit, multipliers=mults, stable=stable, neutral=neutral)


def _warmup(m: _Map, q0: float, p0: float, t0: float) -> list[Trajectory]:
    """Up to N_WARMUP one-period runs, each from the previous one's end state (until one falls)."""
    pieces = [m.run(q0, p0, t0, t0 + m.period)]
    while len(pieces) < N_WARMUP and pieces[-1].status == "survived":
        last = pieces[-1]
        pieces.append(m.run(last.q_end, last.p_end, last.t_end, last.t_end + m.period))
    return pieces


def _try_stick(m: _Map, warm: list[Trajectory], t0: float, tol: float) -> PeriodicOrbit | None:
    """The stick–slip solve from each stick episode of the warm-up runs in turn."""
    T = m.period
    episodes: list[tuple[float, float, float]] = []
    for ep in (ep for piece in warm for ep in stick_episodes(piece)):
        if episodes and ep[0] == episodes[-1][1] and ep[2] == episodes[-1][2]:
            episodes[-1] = (episodes[-1][0], ep[1], ep[2])  # one episode across the join of two pieces
        else:
            episodes.append(ep)
    for t_b, t_e, q_s in episodes[:MAX_CANDIDATES]:
        tau = 0.5 * (t_b + t_e)
        tau -= math.floor((tau - t0) / T) * T  # the same phase, in [t0, t0 + T)
        q = _stick_fixed_point(m, q_s, tau)
        if q is None:
            continue
        fd = _stick_multipliers(m, q, tau)
        if fd is None:
            continue  # the stick is not robust (e.g. a round-off hold at mu = 0): not a stick–slip orbit
        mults, neutral = fd
        orbit = _orbit(m, q, 0.0, tau, tol, "stick_slip", mults, neutral)
        if orbit is not None:
            return orbit
    return None


def find_periodic(
    pend: Pendulum,
    forcing: Forcing,
    q0: float,
    p0: float,
    t0: float = 0.0,
    period: float | None = None,
    tol: float = 1e-12,
    *,
    rtol: float = 1e-12,
    atol: float = 1e-14,
    **solver_options,
) -> PeriodicOrbit | None:
    """A periodic orbit of period ``period`` [s] near the start (q0 [rad], p0 [rad/s]) at t0 [s], or None.

    ``period`` defaults to ``forcing.period()`` (period-k orbits: ``k * forcing.period()``; a constant
    law needs it given). The start is run ``N_WARMUP`` periods; if it sticks, the stick–slip solve runs
    from its stick episodes, else (or if that finds nothing) the 2-D Newton from the warm-up's states
    whole periods after t0, then from the start itself. The
    orbit is returned only if its one-period re-simulation closes to ``tol`` (``residual``) and stays
    in [0, pi] (see the module docstring for what that shows). The returned point is at
    ``orbit.t0`` in [t0, t0 + period): t0 itself for a slip orbit, the middle of a stick episode (p0 ==
    0.0) for a stick–slip orbit. ``tol`` cannot be met below ~|multiplier| * ulp(q) (the root is
    resolved to adjacent floats): ~2e-14 for the moving case, ~2e-12 for its period-2 orbit.
    ``multipliers`` are those of the pendulum's friction law (variational equations of its slip field,
    or finite differences of event-solver runs where those do not apply). ``rtol``/``atol`` and
    ``solver_options`` go to the event solver (``solver`` and ``stop_on_exit`` are not options here).
    Bad input raises ValueError naming the argument before any integration.
    """
    q0, p0, t0, tol, rtol, atol = _check(pend, forcing, q0, p0, t0, tol, rtol, atol)
    for key, why in (("solver", "it always runs the event solver"), ("stop_on_exit", "it sets it per run")):
        if key in solver_options:
            raise ValueError(f"find_periodic takes no argument {key} ({why}), got {key}={solver_options[key]!r}")
    T = resolve_period(forcing, period)
    m = _Map(pend, forcing, T, rtol, atol, solver_options)
    warm = _warmup(m, q0, p0, t0)
    orbit = _try_stick(m, warm, t0, tol)
    if orbit is not None:
        return orbit
    # A survivor nears an unstable orbit along its stable direction: its states whole periods later
    # (the same phase) are the better first guesses; the start itself is the fallback.
    guesses = [(tr.q_end, tr.p_end) for tr in warm if tr.status == "survived"]
    for guess in guesses + [(q0, p0)]:
        x = _slip_fixed_point(m, *guess, t0)
        if x is not None:
            break
    if x is None:
        return None
    orbit = _orbit(m, float(x[0]), float(x[1]), t0, tol, "slip", (math.nan, math.nan), False)
    if orbit is None:
        return None
    # The variational equations are accurate to the integrator's tolerance; the finite-difference
    # Jacobian (to ~1e-7 relative) is the fallback when the orbit sticks.
    M = variational_monodromy(pend, forcing, orbit.trajectory, rtol, atol)
    if M is None or not np.all(np.isfinite(M)):
        M = _jacobian(m, x, t0)
        if not np.all(np.isfinite(M)):
            return None
    return _with_multipliers(replace(orbit, n_runs=m.n), np.linalg.eigvals(M), False)


def orbit_state(orbit: PeriodicOrbit, t) -> tuple[np.ndarray, np.ndarray]:
    """(q, p) of the orbit at times t [s], by periodicity from its one-period ``trajectory``.

    q is a cubic Hermite interpolant with dq/dt = p at the samples (q is C^1 across events, which are
    samples), accurate to ~1e-9 rad at the solver's steps; p is interpolated linearly (~1e-4 rad/s).
    """
    t = np.asarray(t, dtype=float)
    tr = orbit.trajectory
    keep = np.append(np.diff(tr.t) > 0.0, True)  # an event sample may repeat a time: keep the last
    spline = interpolate.CubicHermiteSpline(tr.t[keep], tr.q[keep], tr.p[keep])
    phase = np.clip(orbit.t0 + np.mod(t - orbit.t0, orbit.period), tr.t[0], tr.t[-1])
    return spline(phase), np.interp(phase, tr.t, tr.p)


def shadowing_distance(orbit: PeriodicOrbit, tr: Trajectory) -> np.ndarray:
    """|q(t) - q_orbit(t)| [rad] at the sample times of ``tr`` (the orbit extended by periodicity)."""
    q, _ = orbit_state(orbit, tr.t)
    return np.abs(tr.q - q)


def orbit_row(orbit: PeriodicOrbit) -> dict:
    """The orbit's scalars as one table row (multipliers as moduli, largest first)."""
    mods = sorted((abs(z) for z in orbit.multipliers), reverse=True)
    return {
        "kind": orbit.kind, "q0": orbit.q0, "p0": orbit.p0, "t0": orbit.t0, "period": orbit.period,
        "residual": orbit.residual, "max_multiplier": mods[0], "min_multiplier": mods[-1],
        "q_min": orbit.q_range[0], "q_max": orbit.q_range[1], "min_margin": orbit.min_margin,
        "n_stick": orbit.n_stick, "stable": orbit.stable, "neutral": orbit.neutral, "n_runs": orbit.n_runs,
    }


def departure_time(orbit: PeriodicOrbit, tr: Trajectory, threshold: float = 1e-6) -> float:
    """Where ``tr`` leaves the orbit: the first sample time [s] at which |q - q_orbit| > ``threshold``
    [rad] after it has first come within ``threshold``; NaN if it never comes close or never leaves.

    A Ważewski survivor approaches an unstable orbit along its stable direction and, computed in double
    precision, leaves it once round-off has grown by the multiplier to ``threshold``.
    """
    threshold = arguments.positive("threshold", threshold)
    far = shadowing_distance(orbit, tr) > threshold
    near = np.flatnonzero(~far)
    if not near.size:
        return math.nan
    after = np.flatnonzero(far[near[0]:])
    return float(tr.t[near[0] + after[0]]) if after.size else math.nan
