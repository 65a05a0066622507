"""Sweeps of the spherical pendulum over (mu, A/g): the winding subdivision at each grid point, as rows.

Each point runs ``nofall.sphere.wazewski_sphere`` under linear (a = A sin(wt) e_x) or circular
(a = A (cos wt, sin wt, 0)) forcing and records the survivor class, how the start was located, the
subdivision's cost, and the numerically closed orbit the located run shadows (``orbit_summary``); for
circular forcing above mu g, the steady cone's polar angle and its largest |multiplier| as measured.

The horizon check runs the located start alone to each horizon T and classes that run: survival to T
shows survival to T. A start located to a cell of size tol departs from an unstable orbit of largest
multiplier m after about log(1 / tol) / log(m) periods, so past that time only the classes that rest
(closed form) or an orbit found before the departure can say more.
Per unit mass; t [s], a [m/s^2], angles [rad].
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

from nofall.science.sphere_never_fall import ORBIT_COLUMNS, cone_reference, forcing, located_run, orbit_summary
from nofall.sphere import SphericalPendulum, wazewski_sphere
from nofall.sphere.wazewski import classify_run, time_up

#: The columns of one grid point's row.
COLUMNS = ("forcing", "mu", "amp_over_g", "amplitude", "omega", "mu_sup_over_g", "survivor_class", "located",
           "reason", "cell_size", "n_cells", "final_winding", "n_trajectories", "t_direct", "horizon", "x", "y",
           *ORBIT_COLUMNS, "cone_theta", "cone_max_multiplier")
#: The columns of the horizon check (one row per grid point and horizon).
HORIZON_COLUMNS = ("forcing", "mu", "amp_over_g", "horizon", "t_up", "survived", "survivor_class", "class_at_t1")


def run_point(pend: SphericalPendulum, kind: str, ratio: float, omega: float, t1: float, tol: float, rtol: float,
              n_edge: int, horizons: Sequence[float], boundary_tol: float = 1e-8, t1_max: float | None = None,
              ) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """(row, horizon rows) of the grid point A = ratio g under forcing ``kind`` (see the module docstring).

    A subdivision that cannot decide (its RuntimeError: a sampling too coarse for the map) is recorded as
    class "none" with the error as its reason, so that a sweep reports it instead of stopping."""
    A = float(ratio) * pend.g
    f = forcing(kind, A, omega)
    head = {"forcing": kind, "mu": pend.mu, "amp_over_g": float(ratio), "amplitude": A, "omega": float(omega),
            "mu_sup_over_g": pend.mu * A / pend.g}
    cone_ref = cone_reference(pend, kind, A, omega, rtol)
    cone_cols = dict(zip(("cone_theta", "cone_max_multiplier"), cone_ref or (math.nan, math.nan)))
    try:
        r = wazewski_sphere(pend, f, t1, tol=tol, rtol=rtol, n_edge=n_edge, boundary_tol=boundary_tol, t1_max=t1_max)
    except RuntimeError as e:
        row = {**head, "survivor_class": "none", "located": "error", "reason": f"the subdivision stopped: {e}",
               **dict.fromkeys(("cell_size", "t_direct", "horizon", "x", "y"), math.nan),
               **dict.fromkeys(("n_cells", "final_winding", "n_trajectories"), 0),
               **orbit_summary(pend, kind, A, omega, None, cone_ref), **cone_cols}
        return {k: row[k] for k in COLUMNS}, []
    row = {**head, "survivor_class": r.survivor_class, "located": r.located, "reason": r.reason,
           "cell_size": r.cell_size, "n_cells": len(r.cells), "final_winding": r.cells[-1].winding if r.cells else 0,
           "n_trajectories": r.n_trajectories, "t_direct": r.t_direct, "horizon": r.horizon,
           "x": r.start_xy[0], "y": r.start_xy[1],
           **orbit_summary(pend, kind, A, omega, r.orbit, cone_ref), **cone_cols}
    hz = []
    if math.isfinite(r.start_xy[0]):
        for T in horizons:
            tr = located_run(pend, kind, A, omega, *r.start_xy, float(T), rtol)
            cls = classify_run(pend, f, tr, boundary_tol, rtol)[0]
            t_up = time_up(tr, T)
            hz.append({"forcing": kind, "mu": pend.mu, "amp_over_g": float(ratio), "horizon": float(T),
                       "t_up": float(t_up), "survived": tr.status == "survived", "survivor_class": cls,
                       "class_at_t1": r.survivor_class})
    return row, hz


def grid(section: Mapping[str, Any]) -> list[tuple[str, float]]:
    """The chunks of the sweep section (``sphere.sweeps``): one per (forcing, mu), in config order."""
    return [(kind, float(mu)) for kind in section["forcings"] for mu in section["mus"]]


def run_chunk(pendulum: Mapping[str, float], section: Mapping[str, Any], i: int, progress=None,
              ) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """The rows and horizon rows of chunk ``i`` of ``grid(section)``, a tqdm bar on ``progress`` if given."""
    from tqdm import tqdm

    chunks = grid(section)
    if not 0 <= i < len(chunks):
        raise ValueError(f"chunk must lie in [0, {len(chunks)}), got {i!r}")
    kind, mu = chunks[i]
    pend = SphericalPendulum(pendulum["l"], pendulum["g"], mu)
    rows, hz = [], []
    for ratio in tqdm(section["ratios"], desc=f"{kind} mu={mu:g}", file=progress, disable=progress is None):
        row, h = run_point(pend, kind, ratio, section["omega"], section["t1"], section["tol"], section["rtol"],
                           section["n_edge"], section["horizons"], t1_max=section["t1_max"])
        rows.append(row)
        hz.extend(h)
    return rows, hz
