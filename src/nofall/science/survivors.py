"""Survivor classes: what a computed survivor shows beyond its horizon.

A survivor of the shooting stays in [0, pi] up to some time; that alone says nothing about later
times. A class says what else is known:

- ``permanent_equilibrium``: it comes to rest (p = 0, sticking) at a q inside the permanent stick set
  computed from the range of a(t) over *all* time (:func:`all_time_range`), so it never moves again
  (the rest its computed run ends in, or a rest the orbit search from one of its states returns);
  (the upright q = pi/2 also where the caller decided exactly that mu > 0 and sup|a| <= mu g: see
  ``upright_status``); the transient up to the rest is a floating-point run, the permanence after it
  is closed form;
- ``periodic``: a *numerically closed* periodic orbit: a fixed point of the stroboscopic map with
  floating-point residual <= ``PERIODIC_RESIDUAL`` was found from its state
  (``nofall.science.periodic.find_periodic``), and that orbit stays in [0, pi]; nothing is certified;
- ``boundary``: it comes to rest lying flat (within ``boundary_tol`` of q = 0 or pi, i.e. on the
  horizontal only up to round-off) where friction holds it for all time (mu |a(t)| >= g for every t);
- ``finite_horizon``: only the computed survival up to the shown time is known;
- ``none``: nothing was found (a failed run).
Units: SI; q [rad] from the horizontal, p [rad/s], t [s], a [m/s^2].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from nofall.core.forcing import Forcing
from nofall.core.model import STICK, Pendulum
from nofall.core.survivor_classes import CLASSES, PERIODIC_RESIDUAL  # noqa: F401  (re-exported from here)

#: What each class shows, as the text names it.
CLASS_NAMES = {"permanent_equilibrium": "permanent equilibrium", "periodic": "numerically closed periodic orbit",
               "boundary": "lying flat to round-off", "finite_horizon": "finite horizon only", "none": "none"}
#: Classes that indicate survival for all time (not only up to a horizon); of these only the
#: permanence after the rest of ``permanent_equilibrium`` is a closed-form argument.
ALL_TIME = ("permanent_equilibrium", "periodic", "boundary")
#: Period [s] used for a constant law (every positive period is one; this one keeps the map cheap).
CONSTANT_PERIOD = 1.0


@dataclass(frozen=True)
class AllTimeRange:
    """An enclosure [a_min, a_max] [m/s^2] of {a(t) : t real}, and how it was obtained.

    ``method``: "constant"; "harmonic" (one mode: offset -+ |A|, exact); "periodic" (commensurate
    modes: the enclosure of ``nofall.science.equilibria.forcing_range`` over one period, outward by at most
    its sampling error); "incommensurate" (offset -+ sum |A_k|: for rationally independent
    frequencies the closure of the values a takes, by Kronecker's theorem; for dependent ones an
    upper bound). ``period`` [s] is the common period, NaN where there is none.
    """

    a_min: float
    a_max: float
    method: str
    period: float


def common_period(f: Forcing) -> float | None:
    """``f.period()`` [s], or None for a law without one (constant, incommensurate frequencies)."""
    try:
        return float(f.period())
    except (ValueError, AttributeError):
        return None


def all_time_range(f: Forcing) -> AllTimeRange:
    """Range of a(t) over all t (see :class:`AllTimeRange`); never the range on a finite window."""
    from nofall.core.forcing import _modes, forcing_range

    off, modes = _modes(f)
    if not modes:
        return AllTimeRange(off, off, "constant", math.nan)
    if len(modes) == 1:
        A = abs(modes[0][0])
        return AllTimeRange(off - A, off + A, "harmonic", 2.0 * math.pi / modes[0][1])
    T = common_period(f)
    if T is not None:
        # dense enough that the enclosure's pad M2 h^2 / 8 is ~1e-10 of the bound (one period only)
        m2 = float(sum(abs(A) * w * w for A, w, _ in modes))
        h = math.sqrt(8.0 * 1e-10 * f.bound() / m2)
        r = forcing_range(f, 0.0, T, n_samples=int(min(max(1025, math.ceil(T / h) + 1), 4_000_000)))
        return AllTimeRange(r.a_min, r.a_max, "periodic", T)
    s = float(sum(abs(A) for A, _, _ in modes))
    return AllTimeRange(off - s, off + s, "incommensurate", math.nan)


def permanent_set(pend: Pendulum, f: Forcing) -> list[tuple[float, float]]:
    """Closed q-intervals [rad] whose rest states stick for every t (all branches, all time)."""
    from nofall.core.analytic import permanent_stick_set

    r = all_time_range(f)
    return permanent_stick_set(pend, r.a_min, r.a_max)


def flat_is_permanent(pend: Pendulum, f: Forcing) -> bool:
    """mu |a(t)| >= g for all t (by the all-time range): lying flat at q = 0 and q = pi holds forever."""
    r = all_time_range(f)
    low = r.a_min if r.a_min > 0.0 else (-r.a_max if r.a_max < 0.0 else 0.0)
    return pend.mu * low >= pend.g


#: What the caller decided exactly about the upright rest state q = pi/2 (``upright_status``).
UPRIGHT = ("unknown", "held", "tangent")


def upright_status(mu: Fraction, sup_over_g: Fraction, *, attained: bool) -> str:
    """Exact decision (rationals) on the upright rest state q = pi/2 under friction ``mu``.

    At q = pi/2 the stick margin is mu g - |a(t)|, so for mu > 0 and sup|a|/g = ``sup_over_g`` <= mu
    the rest state pi/2 is a solution for all time (right-uniqueness): "held". "tangent" where moreover
    sup|a| = mu g and ``attained`` (a takes both -sup|a| and sup|a|, e.g. one harmonic mode without
    offset): the all-time stick set is then the single point {pi/2}. Else "unknown".
    """
    mu, sup = Fraction(mu), Fraction(sup_over_g)
    if mu < 0 or sup < 0:
        raise ValueError(f"mu and sup_over_g must be >= 0, got mu={mu}, sup_over_g={sup}")
    if mu == 0 or sup > mu:
        return "unknown"
    return "tangent" if attained and sup == mu else "held"


def _in(intervals, q: float) -> bool:
    """q lies in an interval of positive width. A single point (mu = 0, or the tangency A = mu g) is
    not claimed: a rest state there is held by the stick test's round-off band, not by friction (the
    frictionless upright is an unstable equilibrium; the orbit search then reports it as a saddle)."""
    return any(lo <= q <= hi and hi > lo for lo, hi in intervals)


@dataclass(frozen=True)
class Classification:
    """survivor_class (one of CLASSES), the orbit's residual and largest |multiplier| (NaN if none), why."""

    survivor_class: str
    period_residual: float = math.nan
    max_multiplier: float = math.nan
    reason: str = ""
    orbit: object = None


def rest_state(traj, t_shown: float) -> tuple[float, float] | None:
    """(q [rad], t [s]) of the stick the trajectory ends in, if that stick begins by ``t_shown``."""
    if len(traj.t) == 0 or int(traj.mode[-1]) != STICK or traj.status != "survived":
        return None
    moving = np.flatnonzero(traj.mode != STICK)
    # the sample that ends the last slip is the stop itself (samples carry the mode that led to them)
    t_stick = float(traj.t[0] if moving.size == 0 else traj.t[moving[-1]])
    return (float(traj.q[-1]), t_stick) if t_stick <= t_shown else None


def classify(pend: Pendulum, f: Forcing, traj, t_shown: float, *, boundary_tol: float = 1e-8,
             periodic_start=None, find_orbit: bool = True, upright: str = "unknown") -> Classification:
    """Class of a survivor whose computed trajectory ``traj`` is shown in [0, pi] up to ``t_shown`` [s].

    ``periodic_start`` is a callable returning (q, p, t) states of the survivor (best first) from which
    ``find_periodic`` is tried, with the law's period (``CONSTANT_PERIOD`` for a constant law); an orbit
    that is a rest inside the all-time stick set is a permanent equilibrium instead, as a final rest is. A
    law without a period (incommensurate frequencies) is never ``periodic``. ``upright`` (one of UPRIGHT,
    from ``upright_status``): "held" makes a rest at the double nearest pi/2 a permanent equilibrium;
    "tangent" makes it the only one (a stick set widened by round-off is not claimed).
    """
    if upright not in UPRIGHT:
        raise ValueError(f"upright must be one of {UPRIGHT}, got {upright!r}")
    perm: list[tuple[float, float]] | None = None

    def at_rest(q: float, t_stick: float) -> Classification | None:
        nonlocal perm
        if upright != "unknown" and q == 0.5 * math.pi:
            return Classification("permanent_equilibrium", reason=f"rests at q=pi/2 from t={t_stick:.6g} s; "
                                  f"mu > 0 and sup|a| <= mu g decided exactly ({upright})")
        if perm is None:
            perm = [] if upright == "tangent" else permanent_set(pend, f)
        if not _in(perm, q):
            return None
        if min(q, math.pi - q) <= boundary_tol:
            return Classification("boundary", reason=f"rests flat at q={q:.6g} rad from t={t_stick:.6g} s; "
                                  "mu |a(t)| >= g for all t")
        return Classification("permanent_equilibrium",
                              reason=f"rests at q={q:.6g} rad from t={t_stick:.6g} s inside the all-time stick set")

    rest = rest_state(traj, t_shown)
    if rest is not None and (cls := at_rest(*rest)) is not None:
        return cls
    if not find_orbit or periodic_start is None:
        return Classification("finite_horizon", reason="no orbit search")
    T = common_period(f) if not f.is_constant else CONSTANT_PERIOD
    if T is None:
        return Classification("finite_horizon", reason="the law has no period (incommensurate frequencies)")
    from nofall.science.periodic import find_periodic

    for q, p, t in periodic_start(T):
        orbit = find_periodic(pend, f, q, p, t0=t, period=T)
        if orbit is not None and orbit.residual <= PERIODIC_RESIDUAL and orbit.min_margin >= 0.0:
            # an "orbit" that never moves is the run from this state at rest or coming to rest: a rest inside
            # the stick set stays there (right-uniqueness), a permanent equilibrium (map the identity, multiplier 1)
            if orbit.p0 == 0.0 and orbit.q_range[0] == orbit.q_range[1]:
                if (cls := at_rest(float(orbit.q0), float(orbit.t0))) is not None:
                    return cls
            mult = float(np.max(np.abs(np.asarray(orbit.multipliers)))) if len(orbit.multipliers) else math.nan
            return Classification("periodic", float(orbit.residual), mult,
                                  f"orbit of period {T:.6g} s from the state at t={t:.6g} s, "
                                  f"q in [{orbit.q_range[0]:.6g}, {orbit.q_range[1]:.6g}], {orbit.n_stick} sticks",
                                  orbit)
    return Classification("finite_horizon", reason=f"no periodic orbit (period {T:.6g} s) found from the survivor")
