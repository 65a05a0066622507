"""Ważewski's argument on the sphere: a winding-number subdivision of the disk of rest starts.

If every rest start in a closed cell fell before t1, its exit azimuth E would be continuous on the cell
(right-uniqueness, continuous dependence), so E along the cell's boundary would wind 0 times. A cell
whose boundary winds a non-zero number of times therefore holds a start that stays up to t1. The disk D
of rest starts (``nofall.sphere.winding``) has winding 1 on its rim when mu sup|a| < g (a start on the
horizontal then falls at once at its own azimuth; checked here on the samples). The subdivision splits
such a cell into four, keeps a child of non-zero winding, and repeats down to a size <= tol.

Survival is counted against a horizon that may rise from t1 to t1_max, one forcing period at a time,
when every split of a cell larger than tol meets a start that survives to it: the set of starts that
stay up to the horizon shrinks around an unstable orbit as the horizon rises, so the split lines can pass
beside it. Raising the horizon keeps every winding already found: a start that fell before the old
horizon falls before the new one, at the same time and azimuth (``winding.Sampler``).
Units: t [s], angles [rad]; (x, y) = sin theta (cos phi, sin phi). docs/sphere.md §9.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from nofall.core import arguments
from nofall.core.survivor_classes import CLASSES, PERIODIC_RESIDUAL
from nofall.sphere.model import PivotForcing, SphericalPendulum
from nofall.sphere.periodic import SpherePeriodicOrbit, find_periodic_sphere
from nofall.sphere.rest import all_time_forcing, holds_forever, sup_accel
from nofall.sphere.solve import SphereTrajectory, simulate_sphere
from nofall.sphere.winding import CurveWinding, Point, Sampler, disk_start, loop_winding, rim, segment

#: Fractions of a cell's width and height at which it is split, tried in turn: the first is the golden
#: section (no split line falls on a symmetry line of the forcing, x = 0 or y = 0, where the exit azimuth
#: may jump by pi); the others are tried when a child's edge passes through a jump of E that sampling
#: cannot resolve (a long-lived start next to the edge), so the edge is moved off it.
GOLDEN = 0.5 * (math.sqrt(5.0) - 1.0)
SPLITS = (GOLDEN, 1.0 - GOLDEN, 0.5 + 0.5 * GOLDEN * GOLDEN, 0.5 - 0.5 * GOLDEN * GOLDEN)
#: How far [rad] an exit azimuth on the rim may lie from the start's own azimuth for the rim check.
RIM_AZIMUTH_TOL = 1e-9
#: An edge is refined down to this many times rtol [in (x, y)] before a jump of E counts as unresolved:
#: along a run that stays up long, the amplified integration error of E is ~ rtol / spacing of its change.
H_MIN_RTOL = 100.0
#: Levels tried below the first cell of size <= tol for a start that survives to the horizon (its centre
#: may fall a little before it: the cell holds a survivor, not necessarily at its centre).
SMALL_LEVELS = 8


@dataclass(frozen=True)
class Cell:
    """A square-ish cell [x0, x1] x [y0, y1] of the (x, y) plane, the winding of E along its boundary
    (counter-clockwise), the trajectories newly run to decide this level and the horizon ``t1`` [s] the
    winding counts survival against (it holds for every later horizon too)."""

    x0: float
    x1: float
    y0: float
    y1: float
    winding: int
    n_new: int
    t1: float = math.nan

    @property
    def size(self) -> float:
        return max(self.x1 - self.x0, self.y1 - self.y0)


@dataclass(frozen=True)
class SphereWazewski:
    """The located rest start ``start`` = (theta, phi) [rad] (NaN if none) and ``start_xy``; the final
    cell's ``cell_size``; ``cells`` from the initial square down (each with its winding); the rim's
    ``rim_winding``; ``n_trajectories`` run; ``t_direct`` [s], the time up to which the run from the
    located start stays up (t1 if it survives); ``survivor_class`` (one of CLASSES) and its ``reason``;
    ``rim_check``: what was checked on the rim (its winding is 1 when mu sup|a| < g; else as computed);
    ``located``: how the start was found: "survivor_sample" (a sample on a cell boundary that survived to
    t1), "unresolved_jump" (the longer-lived start of a jump of E that sampling at 100 rtol does not
    resolve: E's integration error is as large as its change there; the start fell before t1) or
    "cell_centre" (the centre of a cell of size <= tol whose boundary winds non-zero). ``orbit``: for
    class ``periodic``, the numerically closed orbit found from the located start's run
    (``nofall.sphere.periodic``), which that run shadows. ``t1`` is the horizon asked for; ``horizon``
    [s] the one the last winding counts against (t1 <= horizon <= ``t1_max``); the located start is run
    to the horizon and ``t_direct`` is the time it stays up (so it survives to t1 if t_direct >= t1)."""

    start: tuple[float, float]
    start_xy: Point
    cell_size: float
    cells: tuple[Cell, ...]
    rim_winding: int
    n_trajectories: int
    t_direct: float
    survivor_class: str
    reason: str
    located: str
    t1: float
    rim_check: str = ""
    orbit: SpherePeriodicOrbit | None = None
    horizon: float = math.nan
    t1_max: float = math.nan


def cell_floor(m1: float, m2: float, h_min: float) -> float:
    """The smallest cell [in (x, y)] around the stable set of an orbit with unstable multipliers of moduli
    m1, m2 (> 1) whose boundary winding sampling at spacing h_min can decide: h_min ** (ln m_w / ln m_s),
    m_s >= m_w the two moduli; NaN unless both exceed 1.

    A start at distance d from that set along the weak direction stays near the orbit for
    n = ln(1/d) / ln m_w periods, while the strong direction grows m_s**n; across the line through the
    set along the weak direction E turns by about pi within a layer of width d (m_w / m_s)**n
    = d ** (ln m_s / ln m_w). A cell's boundary crosses that line, so the layer must be wider than h_min.
    Equal moduli (a complex pair, as at a cone) give h_min itself."""
    ms, mw = max(abs(m1), abs(m2)), min(abs(m1), abs(m2))
    if not (math.isfinite(ms) and mw > 1.0 and h_min > 0.0):
        return math.nan
    return float(h_min ** (math.log(mw) / math.log(ms)))


def _boundary(x0: float, x1: float, y0: float, y1: float):
    c = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    return [segment(c[i], c[(i + 1) % 4]) for i in range(4)]


def _children(x0: float, x1: float, y0: float, y1: float, frac: float) -> list[tuple[float, float, float, float]]:
    xm, ym = x0 + frac * (x1 - x0), y0 + frac * (y1 - y0)
    return [(x0, xm, y0, ym), (xm, x1, y0, ym), (xm, x1, ym, y1), (x0, xm, ym, y1)]


def _check_rim(sampler: Sampler, held: bool, w: CurveWinding) -> str:
    """What the rim check shows. With mu sup|a| < g (not ``held``) every rim start must fall at t0 at its
    own azimuth and the rim wind once (RuntimeError otherwise); with mu sup|a| >= g lying flat can be
    held, so the rim's winding is only what the samples give."""
    if held:
        return ("mu sup|a| >= g: lying flat can be held, so the rim need not wind once; its winding is as "
                "computed" + ("" if w.survivor is None else ", a rim start stays up"))
    bad = [(k, v) for k, v in sampler.cache.items() if k[2] == 0.0 and
           (abs(float(np.asarray(v[1]) - math.atan2(k[1], k[0]))) > RIM_AZIMUTH_TOL or v[2] != sampler.t0)]
    if w.survivor is not None or bad or w.winding != 1:
        raise RuntimeError(f"mu sup|a| < g, yet the rim winds {w.winding} times or a start on it does not fall "
                           f"at once at its own azimuth: {bad[:3]!r}, survivor {w.survivor!r}")
    return f"mu sup|a| < g: the rim winds once, each of its {len(sampler.cache)} starts falls at t0 at its own azimuth"


#: Fractions of [t0, t1] at whose samples the orbit search starts, best first: a survivor nears an
#: unstable orbit along its stable directions and leaves it along the unstable ones before t1.
ORBIT_STARTS = (0.5, 0.25, 0.75, 1.0)


def _rest_class(pend: SphericalPendulum, f: PivotForcing, u: np.ndarray, t_stick: float,
                boundary_tol: float) -> tuple[str, str] | None:
    """The class of a rest at u from t_stick if it lies in the all-time stick set, else None."""
    if all_time_forcing(f) is None or not holds_forever(pend, f, u):
        return None
    where = f"rests at u={np.round(u, 12).tolist()} from t={t_stick:.6g} s"
    if u[2] <= boundary_tol:
        return "boundary", where + " lying flat, held by friction for all time (closed form)"
    return "permanent_equilibrium", where + " inside the all-time stick set (closed form)"


def _period(f: PivotForcing) -> float | None:
    try:
        return f.period()
    except ValueError:  # constant, or incommensurate frequencies: no stroboscopic map
        return None


def _orbit_class(pend: SphericalPendulum, f: PivotForcing, tr: SphereTrajectory, rtol: float, boundary_tol: float,
                 ) -> tuple[str, str, SpherePeriodicOrbit | None] | None:
    """``periodic`` with the numerically closed orbit found from a state of ``tr`` (a rest among rests is
    the rest's class instead), or None if the forcing has no period or no search closes."""
    T = _period(f)
    if T is None:
        return None
    t0, t1 = float(tr.t[0]), float(tr.t[-1])
    for frac in ORBIT_STARTS:
        i = min(int(np.searchsorted(tr.t, t0 + frac * (t1 - t0))), tr.t.size - 1)
        orbit = find_periodic_sphere(pend, f, tr.u[i], tr.v[i], t0=float(tr.t[i]), period=T, rtol=rtol)
        if orbit is None or not (orbit.residual <= PERIODIC_RESIDUAL and orbit.min_height >= 0.0):
            continue
        if orbit.kind == "rest":
            rest = _rest_class(pend, f, orbit.u0, orbit.t0, boundary_tol)
            if rest is not None:
                return (*rest, None)
            continue
        ms = ", ".join(f"{abs(z):.6g}" for z in orbit.multipliers[:2])
        return "periodic", (f"numerically closed {orbit.kind} orbit of period {T:.6g} s from the state at "
                            f"t={float(tr.t[i]):.6g} s: residual {orbit.residual:.2g}, theta in "
                            f"[{orbit.theta_range[0]:.6g}, {orbit.theta_range[1]:.6g}] rad, moves by at most "
                            f"{orbit.motion:.2g}, |multipliers| {ms}; "
                            "nothing is certified"), orbit
    return None


def classify_run(pend: SphericalPendulum, f: PivotForcing, tr: SphereTrajectory, boundary_tol: float, rtol: float,
                 ) -> tuple[str, str, SpherePeriodicOrbit | None]:
    """(survivor_class, reason, orbit) of the run ``tr`` from a located start: ``failed`` is "none", a fall
    "finite_horizon"; a final rest in the all-time stick set "permanent_equilibrium" (or "boundary" lying
    flat); a survivor that shadows a numerically closed orbit (``ORBIT_STARTS``) "periodic"; else
    "finite_horizon". ``rtol`` is the orbit search's."""
    if tr.status == "failed":
        return "none", f"the run from the located start failed: {tr.message}", None
    if tr.status == "exit":
        return "finite_horizon", (f"the located start falls at t={tr.exit_time:.6g} s; its cell's boundary "
                                  "winds non-zero, so some start in the cell stays up to t1"), None
    if int(tr.mode[-1]) == 0:
        t_stick = max((t for t, kind in tr.events if kind == "stick"), default=float(tr.t[0]))
        rest = _rest_class(pend, f, tr.u[-1], t_stick, boundary_tol)
        if rest is not None:
            return (*rest, None)
    found = _orbit_class(pend, f, tr, rtol, boundary_tol)
    if found is not None:
        return found
    return "finite_horizon", "survives to t1; no closed form or closed orbit shows more", None


def _how(w: CurveWinding) -> str:
    return "unresolved_jump" if w.jump else "survivor_sample"


def _split(sampler: Sampler, cell: tuple[float, float, float, float], n_edge: int, h_min: float):
    """(children, their windings) of the first split fraction (SPLITS) whose children's edges all have a
    winding (no sample survives to t1, every jump of E resolved). If every fraction's edges meet a
    survivor or a jump, the first fraction's result with a sample that survives, else the first one's
    (the last winding then has its ``survivor``)."""
    tries = []
    for frac in SPLITS:
        kids, ws = _children(cell[0], cell[1], cell[2], cell[3], frac), []
        for k in kids:
            ws.append(loop_winding(sampler, _boundary(*k), n_edge, h_min))
            if ws[-1].survivor is not None:
                break
        if ws[-1].survivor is None:
            return kids, ws
        tries.append((kids, ws))
    return next((t for t in tries if not t[1][-1].jump), tries[0])


def time_up(tr: SphereTrajectory, t1: float) -> float:
    """How long [s] the run ``tr`` to t1 stays up: its exit time if it falls, t1 if it survives, NaN if it
    failed (the located start's ``t_direct``)."""
    return tr.exit_time if tr.status == "exit" else (float(t1) if tr.status == "survived" else math.nan)


def _survivor(sampler, pend, f, cells, rim_w, xy, located, size, boundary_tol, t1, horizon) -> SphereWazewski:
    tr = simulate_sphere(pend, f, disk_start(*xy), t0=sampler.t0, t1=horizon, rtol=sampler.rtol)
    cls, why, orbit = classify_run(pend, f, tr, boundary_tol, sampler.rtol)
    assert cls in CLASSES
    r = min(1.0, math.hypot(*xy))
    t_direct = time_up(tr, horizon)
    return SphereWazewski((math.asin(r), math.atan2(xy[1], xy[0])), xy, size, tuple(cells), rim_w,
                          sampler.n_trajectories + 1, float(t_direct), cls, f"{located}: {why}", located, t1,
                          orbit=orbit, horizon=float(horizon), t1_max=sampler.t1)


def _horizon_step(f: PivotForcing, t0: float, t1: float) -> float:
    """How far [s] the horizon rises at a time: one forcing period, else a quarter of [t0, t1]."""
    T = _period(f)
    return 0.25 * (t1 - t0) if T is None else T


def _check_args(pend, f, t1, tol, t0, rtol, n_edge, max_levels, t1_max):
    if not isinstance(pend, SphericalPendulum) or not isinstance(f, PivotForcing):
        raise ValueError(f"pend must be a SphericalPendulum and f a PivotForcing, got {pend!r}, {f!r}")
    t0, t1 = arguments.finite("t0", t0), arguments.finite("t1", t1)
    if not t1 > t0:
        raise ValueError(f"t1 must be > t0, got t0={t0!r}, t1={t1!r}")
    t1_max = t1 if t1_max is None else arguments.finite("t1_max", t1_max)
    if not t1_max >= t1:
        raise ValueError(f"t1_max must be >= t1, got t1={t1!r}, t1_max={t1_max!r}")
    tol = arguments.positive("tol", tol)
    if not tol >= 1e-14:
        raise ValueError(f"tol must be >= 1e-14 (a cell must hold distinct floats), got tol={tol!r}")
    return (t0, t1, tol, arguments.positive("rtol", rtol), arguments.integer("n_edge", n_edge, 2),
            arguments.integer("max_levels", max_levels, 1), t1_max)


def wazewski_sphere(pend: SphericalPendulum, f: PivotForcing, t1: float, tol: float = 1e-10, *, t0: float = 0.0,
                    rtol: float = 1e-12, n_edge: int = 4, max_levels: int = 200,
                    boundary_tol: float = 1e-8, t1_max: float | None = None) -> SphereWazewski:
    """Locate a rest start that stays up to t1 by the winding subdivision (module docstring).

    Rest starts run from t0 to ``t1_max`` (t1 if None) at ``rtol`` (far below tol: the exit azimuth of
    starts tol apart must be resolved) and count as survivors against a horizon that starts at t1 and
    rises towards t1_max while every split of a cell larger than tol meets a survivor; each cell edge
    starts with ``n_edge`` samples. Once a cell is no larger than tol, its centre is the located start if
    it survives to the horizon; else the subdivision goes on at that horizon (down to a survivor on a
    child's edge, a centre that survives, or an unresolved jump). A split left undecided after a rise
    falls back on the survivor that made the horizon rise last. RuntimeError if the windings of four
    children do not sum to their parent's with no such survivor to fall back on (sampling too coarse).
    """
    t0, t1, tol, rtol, n_edge, max_levels, t1_max = _check_args(pend, f, t1, tol, t0, rtol, n_edge, max_levels,
                                                                t1_max)
    sampler = Sampler(pend, f, t0, t1_max, rtol, horizon=t1)
    step = _horizon_step(f, t0, t1)
    h_min = H_MIN_RTOL * rtol
    w_rim = loop_winding(sampler, rim(), 4 * n_edge, h_min)
    rim_check = _check_rim(sampler, pend.mu * sup_accel(f) >= pend.g, w_rim)
    rim_w = 0 if w_rim.winding is None else w_rim.winding

    def found(cells, xy, located, size, horizon=None):
        horizon = sampler.horizon if horizon is None else horizon
        return replace(_survivor(sampler, pend, f, cells, rim_w, xy, located, size, boundary_tol, t1, horizon),
                       rim_check=rim_check)

    def settle(cells, first_small):
        """The first cell no larger than tol and its centre (below it, nothing better was found)."""
        kept = cells[:first_small[0]]
        return found(kept, first_small[1], "cell_centre", kept[-1].size)

    if w_rim.survivor is not None:
        return found([], w_rim.survivor, _how(w_rim), 2.0)
    cell, cells, first_small, before_rise = (-1.0, 1.0, -1.0, 1.0), list[Cell](), None, None
    w = loop_winding(sampler, _boundary(*cell), n_edge, h_min)
    if w.survivor is None and w.winding != rim_w:  # E outside D is E on the rim: the windings agree
        raise RuntimeError(f"the square [-1, 1]^2 winds {w.winding} times, the rim {rim_w} times")
    for _ in range(max_levels):
        if w.survivor is not None:
            return found(cells, w.survivor, _how(w), Cell(*cell, 0, 0).size)
        cells.append(Cell(*cell, int(w.winding or 0), sampler.n_trajectories - sum(c.n_new for c in cells),
                          float(sampler.horizon)))
        if w.winding == 0:
            return SphereWazewski((math.nan, math.nan), (math.nan, math.nan), cells[-1].size, tuple(cells), rim_w,
                                  sampler.n_trajectories, math.nan, "none", "the boundary winds 0 times: the "
                                  "argument locates nothing", "none", t1, rim_check, horizon=float(sampler.horizon),
                                  t1_max=t1_max)
        small = cells[-1].size <= tol
        if small:
            xy = (0.5 * (cell[0] + cell[1]), 0.5 * (cell[2] + cell[3]))
            first_small = first_small or (len(cells), xy)
            if sampler.run([xy])[0][0] == "survived":
                return found(cells, xy, "cell_centre", cells[-1].size)
            if len(cells) - first_small[0] >= SMALL_LEVELS:
                return settle(cells, first_small)
        kids, ws = _split(sampler, cell, n_edge, h_min)
        while not small and ws[-1].survivor is not None and not ws[-1].jump and sampler.horizon < t1_max:
            # the survivor that made the horizon rise, kept in case the later horizon decides nothing better
            before_rise = (list(cells), ws[-1].survivor, "survivor_sample", cells[-1].size, sampler.horizon)
            sampler.raise_horizon(min(sampler.horizon + step, t1_max))
            kids, ws = _split(sampler, cell, n_edge, h_min)
        undecided = ws[-1].jump or (ws[-1].survivor is None and sum(int(c.winding or 0) for c in ws) != w.winding)
        if undecided and small:
            return settle(cells, first_small)
        if undecided and before_rise is not None:
            # a start that stays up to an earlier horizon says more than one that falls before this one
            return found(*before_rise)
        if ws[-1].survivor is not None:
            return found(cells, ws[-1].survivor, _how(ws[-1]), cells[-1].size)
        if undecided:
            raise RuntimeError(f"the children of cell {cell!r} wind {[c.winding for c in ws]} times, which does not "
                               f"sum to its {w.winding}: sampling too coarse (raise n_edge or lower rtol)")
        i = next(j for j, c in enumerate(ws) if c.winding)
        cell, w = kids[i], ws[i]
    raise RuntimeError(f"no cell of size <= tol={tol!r} within max_levels={max_levels} levels")
