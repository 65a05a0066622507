"""Motions of the spherical pendulum that never fall, as rows of plain data (docs/sphere.md §9-10).

- Ważewski's winding subdivision (``nofall.sphere.wazewski_sphere``) on a linear or circular forcing:
  a summary row, one row per cell, and the exit map over a grid of the disk of rest starts;
- for circular forcing at amplitudes on both sides of mu g: the all-time stick set (rest) or the
  steady cone, proved in arb, with its multipliers as measured and its deviation from a simulated run.

The ``sphere`` family writes the rows under ``results/sphere/``; the tests assert on them.
Per unit mass; t [s], a [m/s^2], angles [rad]; (x, y) = sin theta (cos phi, sin phi).
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from nofall.core.analytic import permanent_stick_set
from nofall.core.forcing import Forcing
from nofall.core.model import Pendulum
from nofall.rigorous.cone import prove_cone
from nofall.science.periodic import find_periodic
from nofall.science.sphere_validation import ZERO, circular, cone_rows
from nofall.sphere import PivotForcing, SphereTrajectory, SphereWazewski, SphericalPendulum, exit_map, wazewski_sphere
from nofall.sphere.closed import cone
from nofall.sphere.cones import cone_multipliers
from nofall.sphere.rest import meridian_stick_set, plane_y0_band
from nofall.sphere.solve import simulate_sphere
from nofall.sphere.winding import disk_start

#: The forcings the family runs: a = A sin(wt) e_x, or a = A (cos wt, sin wt, 0).
FORCINGS = ("linear", "circular")


def forcing(kind: str, A: float, omega: float) -> PivotForcing:
    """The pivot forcing ``kind`` (one of FORCINGS) of amplitude A [m/s^2] and frequency omega [rad/s]."""
    if kind not in FORCINGS:
        raise ValueError(f"kind must be one of {FORCINGS}, got {kind!r}")
    return PivotForcing(Forcing.harmonic(A, omega), ZERO) if kind == "linear" else circular(A, omega)


#: |u_y| [1] below which an orbit under linear forcing along x counts as lying in the plane y = 0.
IN_PLANE_TOL = 1e-12


def cone_reference(pend: SphericalPendulum, kind: str, A: float, omega: float,
                   rtol: float = 1e-12) -> tuple[float, float] | None:
    """(polar angle [rad], largest |multiplier|) of the steady cone (closed form; ``cone_multipliers`` from
    its state) under circular forcing above mu g, else None (no cone)."""
    if not (kind == "circular" and A > pend.mu * pend.g):
        return None
    return cone(pend, A, omega)[0], float(np.abs(cone_multipliers(pend, A, omega, rtol=rtol).multipliers).max())


def orbit_summary(pend: SphericalPendulum, kind: str, A: float, omega: float, orbit,
                  cone_ref: tuple[float, float] | None) -> dict[str, Any]:
    """The numerically closed orbit the located start shadows (NaN columns if none): its kind, residual,
    polar-angle range, the two largest |multipliers|, max |u_y| over a period, how far it moves; against the
    cone ``cone_ref`` (``cone_reference``; None: no cone) the difference of polar angles and the cone's
    largest |multiplier|; for an orbit in the plane y = 0 the planar orbit search's multiplier from the
    same rest point and time (``planar_multiplier``)."""
    row: dict[str, Any] = dict.fromkeys(ORBIT_COLUMNS, math.nan)
    row["orbit_kind"] = "" if orbit is None else orbit.kind
    if orbit is None:
        return row
    mods = sorted((abs(z) for z in orbit.multipliers), reverse=True)
    row.update(orbit_residual=orbit.residual, orbit_theta_min=orbit.theta_range[0],
               orbit_theta_max=orbit.theta_range[1], orbit_multiplier_1=mods[0], orbit_multiplier_2=mods[1],
               orbit_y_max=float(np.abs(orbit.trajectory.u[:, 1]).max()), orbit_runs=orbit.n_runs,
               orbit_motion=orbit.motion)
    if cone_ref is not None:
        theta, row["cone_multiplier"] = cone_ref
        row["cone_theta_diff"] = max(abs(orbit.theta_range[0] - theta), abs(orbit.theta_range[1] - theta))
    if kind == "linear" and orbit.kind == "stick_slip" and row["orbit_y_max"] <= IN_PLANE_TOL:
        u = orbit.u0
        planar = find_periodic(Pendulum(pend.l, pend.g, friction=pend.law), Forcing.harmonic(A, omega),
                               math.atan2(u[2], u[0]), 0.0, t0=orbit.t0, period=orbit.period)
        if planar is not None:
            row["planar_multiplier"] = float(max(abs(z) for z in planar.multipliers))
    return row


#: The orbit columns of the Ważewski summary (``orbit_summary``).
ORBIT_COLUMNS = ("orbit_kind", "orbit_residual", "orbit_theta_min", "orbit_theta_max", "orbit_multiplier_1",
                 "orbit_multiplier_2", "orbit_y_max", "orbit_runs", "orbit_motion", "cone_theta_diff", "cone_multiplier", "planar_multiplier")


def wazewski_summary(r: SphereWazewski) -> dict[str, Any]:
    """The located start and how it was found, as one row."""
    return {"theta": r.start[0], "phi": r.start[1], "x": r.start_xy[0], "y": r.start_xy[1],
            "cell_size": r.cell_size, "n_cells": len(r.cells), "rim_winding": r.rim_winding,
            "final_winding": r.cells[-1].winding if r.cells else 0, "n_trajectories": r.n_trajectories,
            "t_direct": r.t_direct, "t1": r.t1, "t1_max": r.t1_max, "horizon": r.horizon,
            "survived": bool(r.t_direct >= r.t1),
            "survivor_class": r.survivor_class, "located": r.located, "reason": r.reason, "rim_check": r.rim_check}


def cell_rows(r: SphereWazewski) -> list[dict[str, Any]]:
    """One row per cell of the subdivision, from the initial square down: bounds, size, winding, new runs."""
    return [{"level": i, "x0": c.x0, "x1": c.x1, "y0": c.y0, "y1": c.y1, "size": c.size, "winding": c.winding,
             "n_new": c.n_new, "t1": c.t1} for i, c in enumerate(r.cells)]


def located_run(pend: SphericalPendulum, kind: str, A: float, omega: float, x: float, y: float, t1: float,
                rtol: float = 1e-12) -> SphereTrajectory:
    """The run from the located rest start (x, y) of a summary row (``wazewski_summary``) under the forcing
    ``kind``, from t0 = 0 to t1 [s] at ``rtol``: the run ``wazewski_sphere`` makes for ``t_direct``
    (its exit time, or t1 if it survives). ValueError if (x, y) is not finite (no start was located)."""
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"x, y must be the finite located start of a case, got x={x!r}, y={y!r} (none located)")
    return simulate_sphere(pend, forcing(kind, A, omega), disk_start(x, y), t0=0.0, t1=t1, rtol=rtol)


def exit_map_rows(pend: SphericalPendulum, f: PivotForcing, n: int, t1: float, rtol: float) -> list[dict[str, Any]]:
    """The exit map over the n x n grid of [-1, 1]^2, starts inside the closed disk only:
    x, y, status ("exit" or "survived"), exit_azimuth [rad] and exit_time [s] (NaN if survived)."""
    g = np.linspace(-1.0, 1.0, n)
    X, Y = np.meshgrid(g, g)
    inside = np.hypot(X, Y) <= 1.0
    m = exit_map(pend, f, X[inside], Y[inside], t1, rtol=rtol)
    return [{"x": float(m.x[i]), "y": float(m.y[i]), "status": str(m.status[i]),
             "exit_azimuth": float(m.exit_azimuth[i]), "exit_time": float(m.exit_time[i])} for i in range(m.x.size)]


def wazewski_case(pend: SphericalPendulum, kind: str, A: float, omega: float, t1: float, tol: float, rtol: float,
                  n_edge: int, map_n: int, map_rtol: float, t1_max: float | None = None):
    """(summary row, cell rows, exit-map rows) of one configured case (the exit map to t1)."""
    f = forcing(kind, A, omega)
    r = wazewski_sphere(pend, f, t1, tol=tol, rtol=rtol, n_edge=n_edge, t1_max=t1_max)
    cone_ref = None if r.orbit is None else cone_reference(pend, kind, A, omega)
    summary = {**wazewski_summary(r), **orbit_summary(pend, kind, A, omega, r.orbit, cone_ref)}
    return summary, cell_rows(r), exit_map_rows(pend, f, map_n, t1, map_rtol)


def _band_diff(pend: SphericalPendulum, A: float, omega: float) -> float:
    """max endpoint difference [rad] between the sphere's all-time set in the plane y = 0 and the planar
    band under linear forcing of amplitude A (0 if both are empty, inf if their pieces differ in number)."""
    sphere, planar = plane_y0_band(pend, forcing("linear", A, omega)), permanent_stick_set(pend, -A, A)
    if len(sphere) != len(planar):
        return math.inf
    return float(np.abs(np.subtract(sphere, planar)).max()) if sphere else 0.0


def never_fall_rows(pend: SphericalPendulum, omega: float, ratios: Sequence[float], n_phi: int = 73,
                    rtol: float = 1e-12) -> list[dict[str, Any]]:
    """For A = ratio mu g under circular forcing: the rest cap's top polar angle (NaN if empty), whether
    linear forcing of amplitude A has a rest state (meridians at n_phi azimuths), its band in y = 0 against
    the plane, and for A > mu g the proved cone (theta, beta enclosures, the bounds of h), its multipliers'
    largest modulus and stability as measured, and its deviation from a run started on it over one period.
    ``motion``: "rest", "cone" or "none" (a non-falling solution of each kind found)."""
    rows = []
    for ratio in ratios:
        A = float(ratio) * pend.mu * pend.g
        cap = meridian_stick_set(pend, forcing("circular", A, omega), 0.0)
        lin = any(meridian_stick_set(pend, forcing("linear", A, omega), phi)
                  for phi in np.linspace(-math.pi, math.pi, n_phi))
        row: dict[str, Any] = {"ratio": float(ratio), "amplitude": A, "rest_circular": bool(cap),
                               "rest_cap_theta": cap[0][1] if cap else math.nan, "rest_linear": bool(lin),
                               "band_diff": _band_diff(pend, A, omega)}
        cone_cols = ("theta_lo", "theta_hi", "beta_lo", "beta_hi", "h_lo_upper", "h_hi_lower", "max_multiplier",
                     "stable", "cone_deviation")
        row.update(dict.fromkeys(cone_cols, math.nan))
        row["cone_proved"] = False
        if A > pend.mu * pend.g:
            p = prove_cone(pend, A, omega)
            m = cone_multipliers(pend, A, omega, rtol=rtol)
            row.update(theta_lo=p.theta_lo, theta_hi=p.theta_hi, beta_lo=p.beta_lo, beta_hi=p.beta_hi,
                       h_lo_upper=p.h_lo_upper, h_hi_lower=p.h_hi_lower, cone_proved=True,
                       max_multiplier=float(np.abs(m.multipliers).max()), stable=bool(m.stable),
                       cone_deviation=float(cone_rows(pend, A, omega, 1, rtol)[0]["max_deviation"]))
        row["motion"] = "rest" if row["rest_circular"] else ("cone" if row["cone_proved"] else "none")
        rows.append(row)
    return rows
