"""The periodic family: periodic orbits shadowed by Ważewski survivors, and the horizon study.

Pure functions over plain data for ``workflow/scripts/periodic_*.py``: the orbits of the config's cases
(each found from the state of the shooting's survivor, ``nofall.science.periodic.find_periodic``), how long the
double-precision survivor shadows its orbit, and the sweeps' survivors re-shot at longer horizons.
Units: SI; q [rad] from the horizontal, p [rad/s], t [s].
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Mapping, Sequence

import numpy as np

from nofall.core import arguments, io
from nofall.core.forcing import Forcing
from nofall.core.model import Pendulum

#: Columns of results/sweeps/horizon.csv, then the extras the figure needs.
HORIZON_COLUMNS = ("sweep", "mu", "amp_over_g", "horizon", "survivor_class", "kind", "survival_fraction", "t_direct",
                   "t_resolved", "interval_width", "reached_horizon", "n_trajectories", "sweep_horizon", "sweep_class")
#: Columns of results/periodic/orbits.csv: the case, its survivor, its orbit (nofall.science.periodic.orbit_row).
ORBIT_COLUMNS = ("name", "mu", "forcing", "slope", "offset", "survivor_class", "survivor_q0", "survivor_p0",
                 "t_direct", "t_resolved", "found", "kind", "q0", "p0", "t0", "period", "residual",
                 "max_multiplier", "min_multiplier", "q_min", "q_max", "min_margin", "n_stick", "stable",
                 "t_departure", "min_distance")


def check_section(sec: Mapping[str, Any], sweep_names: Sequence[str] = ()) -> None:
    """Cross-key checks of the config section ``periodic`` the schema cannot express (ValueError naming the key)."""
    names = [c["name"] for c in sec.get("cases", [])]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"config periodic.cases names must be unique, got duplicates {dup!r}")
    for c in sec.get("cases", []):
        Forcing.from_dict(dict(c["forcing"]))
    hs = dict(sec.get("horizon_study", {}))
    names = list(hs.get("sweeps", []))
    if len(set(names)) != len(names):
        raise ValueError(f"config periodic.horizon_study.sweeps must be distinct, got {names!r}")
    for s in names:
        if sweep_names and s not in sweep_names:
            raise ValueError(f"config periodic.horizon_study.sweeps must name grids of sweeps.grids "
                             f"{sorted(sweep_names)}, got {s!r}")
    hz = list(hs.get("horizons", []))
    if hz != sorted(set(hz)):
        raise ValueError(f"config periodic.horizon_study.horizons must be increasing and distinct, got {hz!r}")


def case_orbit(pendulum: Mapping[str, Any], case: Mapping[str, Any], horizon: float, threshold: float,
               shoot_options: Mapping[str, Any] | None = None) -> tuple[dict, dict | None]:
    """Shoot along the case's line, find the orbit from the survivor; (table row, figure panel or None)."""
    from nofall.science import periodic
    from nofall.science.wazewski import LinearCurve, ShootOptions, shoot

    pend = Pendulum(l=pendulum.get("l", 1.0), g=pendulum.get("g", 9.81), mu=case["mu"])
    f = Forcing.from_dict(dict(case["forcing"]))
    sv = shoot(pend, f, LinearCurve(case.get("slope", 1.0), case.get("offset", 0.0)), 0.0, horizon,
               options=ShootOptions.from_mapping(shoot_options or {}, confirm=False))
    row: dict[str, Any] = {k: math.nan for k in ORBIT_COLUMNS}
    row.update(name=case["name"], mu=float(case["mu"]), forcing=_text(case["forcing"]),
               slope=float(case.get("slope", 1.0)), offset=float(case.get("offset", 0.0)),
               survivor_class=sv.survivor_class, survivor_q0=sv.q0, survivor_p0=sv.p0, t_direct=sv.t_direct,
               t_resolved=sv.t_resolved, found=False, kind="", stable=False)
    if not sv.orbit_point:
        return row, None
    q, p, t, T = sv.orbit_point
    orbit = periodic.find_periodic(pend, f, q, p, t0=t, period=T)
    if orbit is None:  # the classification found it from the same state: a change would be a bug
        raise RuntimeError(f"case {case['name']!r}: find_periodic did not reproduce the orbit of the classification")
    direct = _direct_run(pend, f, sv, horizon, shoot_options)
    dist = periodic.shadowing_distance(orbit, direct)
    row.update(periodic.orbit_row(orbit), found=True,
               t_departure=periodic.departure_time(orbit, direct, threshold), min_distance=float(np.min(dist)))
    panel = {"label": case.get("label") or case["name"], "orbit_t": orbit.trajectory.t,
             "orbit_q": orbit.trajectory.q, "orbit_p": orbit.trajectory.p,
             "survivor_t": direct.t, "survivor_q": direct.q, "survivor_p": direct.p,
             "t_departure": row["t_departure"], "distance": dist, "threshold": threshold}
    return row, panel


#: Columns of results/periodic/orbit_trajectories.csv: one period of each orbit and the survivor's run,
#: with the survivor's distance |q - q_orbit| [rad] (NaN on the orbit's own rows).
TRAJECTORY_COLUMNS = ("name", "what", "t", "q", "p", "distance")


def trajectory_columns(panels: Sequence[Mapping[str, Any]], names: Sequence[str]) -> dict[str, list]:
    """The figure panels of ``case_orbit`` (case ``names[i]`` for ``panels[i]``) as table columns."""
    if len(panels) != len(names):
        raise ValueError(f"one name per panel: {len(panels)} panels, {len(names)} names")
    out: dict[str, list] = {c: [] for c in TRAJECTORY_COLUMNS}
    for name, panel in zip(names, panels):
        for what in ("orbit", "survivor"):
            t = np.asarray(panel[f"{what}_t"], float)
            dist = np.asarray(panel["distance"], float) if what == "survivor" else np.full(t.shape, math.nan)
            out["name"] += [name] * t.size
            out["what"] += [what] * t.size
            for k, v in (("t", t), ("q", panel[f"{what}_q"]), ("p", panel[f"{what}_p"]), ("distance", dist)):
                out[k] += [float(x) for x in np.asarray(v, float)]
    return out


def panels_from_tables(orbits: Sequence[Mapping[str, Any]], trajectories: Mapping[str, np.ndarray],
                       cases: Sequence[Mapping[str, Any]], threshold: float) -> list[dict]:
    """Rebuild the figure panels from orbits.csv rows and orbit_trajectories.csv columns.

    Panels come in the order of ``orbits`` (cases with ``found`` only); ``cases`` (the config's)
    give the labels. The figure job draws from the tables, so a change of style reruns no numerics.
    """
    labels = {c["name"]: c.get("label") or c["name"] for c in cases}
    names = np.asarray(trajectories["name"]).astype(str)
    what = np.asarray(trajectories["what"]).astype(str)
    panels = []
    for row in orbits:
        if not io.flag(row["found"]):
            continue
        name = str(row["name"])
        panel: dict[str, Any] = {"label": labels.get(name, name), "t_departure": float(row["t_departure"]),
                                 "threshold": float(threshold)}
        for w in ("orbit", "survivor"):
            sel = (names == name) & (what == w)
            if not sel.any():
                raise ValueError(f"orbit_trajectories has no {w} rows for case {name!r}")
            for k in ("t", "q", "p"):
                panel[f"{w}_{k}"] = np.asarray(trajectories[k], float)[sel]
            if w == "survivor":
                panel["distance"] = np.asarray(trajectories["distance"], float)[sel]
        panels.append(panel)
    return panels




def _direct_run(pend, f, sv, horizon, shoot_options):
    from nofall.simulation import simulate

    opts = dict(shoot_options or {})
    return simulate(pend, f, sv.q0, sv.p0, 0.0, horizon, solver="event", rtol=opts.get("rtol", 1e-12),
                    atol=opts.get("atol", 1e-14), stop_on_exit=True)


def _text(spec: Mapping[str, Any]) -> str:
    d = dict(spec)
    return d.pop("family") + ":" + ",".join(f"{k}={v!r}" for k, v in sorted(d.items()))


def select_points(rows: Sequence[Mapping[str, Any]], per_sweep: int, seed: int, index: int = 0,
                  survivor_class: str = "finite_horizon") -> list[tuple[float, float]]:
    """Up to ``per_sweep`` grid points (mu, A/g) of one sweep table whose survivor class at the sweep's
    horizon is ``survivor_class`` (status ok): a sample without replacement, seeded by (seed, index) so
    that each sweep of the study draws its own, in the order of the table."""
    per_sweep = arguments.integer("per_sweep", per_sweep, minimum=1)
    pool = [(float(r["mu"]), float(r["amp_over_g"])) for r in rows
            if r["survivor_class"] == survivor_class and r["status"] == "ok"]
    if len(pool) <= per_sweep:
        return pool
    pick = np.random.default_rng([int(seed), int(index)]).choice(len(pool), size=per_sweep, replace=False)
    return [pool[i] for i in sorted(pick)]


def horizon_rows(sweep, points: Sequence[tuple[float, float]], horizons: Sequence[float],
                 sweep_class: str = "") -> list[dict]:
    """Each grid point (mu, A/g) of ``points`` shot to every horizon T [s]; ``sweep_class`` is its class
    in the sweep table (at the sweep's own horizon), recorded with every row."""
    from nofall.science.sweeps import run_point

    rows = []
    for T in horizons:
        for mu, r in points:
            # exact=None: the one-point grid's rationals come from these (config decimal) values
            sw = dataclasses.replace(sweep, mu=(float(mu),), amp_over_g=(float(r),), exact=None,
                                     horizon=arguments.positive("horizon", T))
            row, _ = run_point(sw, 0, 0)
            width = row["interval_hi"] - row["interval_lo"]
            rows.append({"sweep": sweep.name, "mu": float(mu), "amp_over_g": float(r), "horizon": float(T),
                         "survivor_class": row["survivor_class"], "kind": row["kind"],
                         "survival_fraction": row["survival_fraction"], "t_direct": row["t_direct"],
                         "t_resolved": row["t_resolved"], "interval_width": width if math.isfinite(width) else 0.0,
                         "reached_horizon": row["reached_horizon"], "n_trajectories": row["n_trajectories"],
                         "sweep_horizon": float(sweep.horizon), "sweep_class": sweep_class})
    return rows


def headline_numbers(orbit_rows: Sequence[Mapping[str, Any]], horizon: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """numbers.json of the family (keys [a-z][a-z0-9_]*): the orbits and the horizon study."""
    from nofall.science.survivors import ALL_TIME

    out: dict[str, Any] = {"n_cases": len(orbit_rows), "n_orbits": sum(io.flag(r["found"]) for r in orbit_rows)}
    for r in orbit_rows:
        key = r["name"]
        for col in ("residual", "max_multiplier", "q_min", "q_max", "n_stick", "period", "t_departure", "t_direct"):
            v = r[col]
            out[f"{key}_{col}"] = float(v) if v != "" else math.nan
        if math.isfinite(out[f"{key}_n_stick"]):  # a count: "sticks twice per period", not "2.00 times"
            out[f"{key}_n_stick"] = int(out[f"{key}_n_stick"])
        out[f"{key}_class"] = str(r["survivor_class"]).replace("_", " ")
        out.update(_case_parameters(r))
    hz = sorted({float(r["horizon"]) for r in horizon})
    out["horizon_points"] = len({(r["sweep"], float(r["mu"]), float(r["amp_over_g"])) for r in horizon})
    out["horizon_min"] = hz[0] if hz else math.nan
    out["horizon_max"] = hz[-1] if hz else math.nan
    for label, T in (("first", hz[0] if hz else None), ("last", hz[-1] if hz else None)):
        at = [r for r in horizon if float(r["horizon"]) == T]
        out[f"horizon_{label}_all_time"] = sum(r["survivor_class"] in ALL_TIME for r in at)
        out[f"horizon_{label}_reached"] = sum(io.flag(r["reached_horizon"]) for r in at)
        out[f"horizon_{label}_interval_width"] = float(sum(float(r["interval_width"]) for r in at))
    out.update(_class_changes(horizon))
    return out


def _case_parameters(row: Mapping[str, Any]) -> dict[str, float]:
    """A case's friction coefficient ``<name>_mu`` and the scalar parameters of its forcing spec
    (``<name>_forcing_<param>``, e.g. amplitude [m/s^2] and omega [rad/s]), for the text to print."""
    key = row["name"]
    mu = row.get("mu", "")
    out = {f"{key}_mu": float(mu) if mu != "" else math.nan}
    spec = row.get("forcing", "")
    if isinstance(spec, str) and spec:
        for name, value in Forcing.from_spec(spec).params.items():
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                out[f"{key}_forcing_{name}"] = float(value)
    return out


def _class_changes(horizon: Sequence[Mapping[str, Any]]) -> dict[str, int]:
    """Counts over grid points: the class differs between two horizons (``horizon_class_changes``),
    finite_horizon at every horizon (``horizon_stay_finite``), and, of the points finite_horizon at the
    shortest horizon, those in each other class at the longest (``horizon_finite_to_<class>``)."""
    from nofall.science.survivors import ALL_TIME, CLASSES

    by: dict[tuple, list] = {}
    for r in sorted(horizon, key=lambda r: float(r["horizon"])):
        by.setdefault((r["sweep"], float(r["mu"]), float(r["amp_over_g"])), []).append(r["survivor_class"])
    out = {"horizon_class_changes": sum(len(set(v)) > 1 for v in by.values()),
           "horizon_first_finite": sum(v[0] == "finite_horizon" for v in by.values()),
           "horizon_stay_finite": sum(set(v) == {"finite_horizon"} for v in by.values())}
    for c in CLASSES:
        if c != "finite_horizon":
            out[f"horizon_finite_to_{c}"] = sum(v[0] == "finite_horizon" and v[-1] == c for v in by.values())
    out["horizon_finite_to_all_time"] = sum(out[f"horizon_finite_to_{c}"] for c in ALL_TIME)
    return out
