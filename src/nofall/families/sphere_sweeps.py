"""The sphere family's sweeps over (mu, A/g): the glue of its ``sweeps`` subsection (cross-key checks, one
chunk per (forcing, mu), the merge, and their numbers). The computations are
``nofall.science.sphere_sweeps`` (imported inside the run functions: a dry run compiles no kernel).
Units: t [s], a [m/s^2], angles [rad].
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

from nofall.core.survivor_classes import CLASSES, NEAR_REST_MOTION
from nofall.families.sphere_survivors import CONE_MATCH_TOL, _truth, at_tol


def n_chunks(sec: Mapping[str, Any]) -> int:
    """Chunks of the section ``sphere.sweeps``: one per (forcing, mu)."""
    return len(sec["sweeps"]["forcings"]) * len(sec["sweeps"]["mus"])


def check_section(sec: Mapping[str, Any]) -> None:
    """Cross-key checks of the (schema-validated) subsection ``sweeps``; ValueError naming the key and value."""
    sw = sec["sweeps"]
    for key in ("forcings", "mus", "ratios", "horizons"):
        if len(set(sw[key])) != len(sw[key]):
            raise ValueError(f"config sphere.sweeps.{key} must not repeat a value, got {sw[key]!r}")
    if not sw["tol"] * (1.0 + 1e-9) >= 100.0 * sw["rtol"]:
        raise ValueError(f"config sphere.sweeps.tol must be at least 100 rtol = {100.0 * sw['rtol']!r} (a cell must "
                         f"be wider than the exit azimuth's integration error), got {sw['tol']!r}")
    if not sw["t1_max"] >= sw["t1"]:
        raise ValueError(f"config sphere.sweeps.t1_max must be >= t1 = {sw['t1']!r}, got {sw['t1_max']!r}")
    if any(not h > sw["t1_max"] for h in sw["horizons"]):
        raise ValueError(f"config sphere.sweeps.horizons must all exceed t1_max = {sw['t1_max']!r}, "
                         f"got {sw['horizons']!r}")


def chunk_section(sec: Mapping[str, Any]) -> dict[str, Any]:
    """The settings the sweep's chunks read (a rule's params: editing another subsection reruns none)."""
    return {"sweeps": dict(sec["sweeps"])}


def run_chunk(pendulum: Mapping[str, float], sec: Mapping[str, Any], i: int, progress=None):
    """(rows, horizon rows) of chunk ``i`` (``science.sphere_sweeps.run_chunk``)."""
    from nofall.science import sphere_sweeps as S

    return S.run_chunk(pendulum, sec["sweeps"], i, progress)


def numbers(rows: Sequence[Mapping[str, Any]], horizon: Sequence[Mapping[str, Any]],
            sec: Mapping[str, Any]) -> dict[str, Any]:
    """The numbers.json entries of the sweeps (``sweep_...``): counts per forcing and class, the rest region
    A <= mu g against the classes, the cones the circular survivors shadow, and the horizon check."""
    from nofall.sphere.wazewski import H_MIN_RTOL, cell_floor

    sw = sec["sweeps"]
    out: dict[str, Any] = {"sweep_points": len(rows), "sweep_t1": float(sw["t1"]), "sweep_tol": float(sw["tol"]),
                           "sweep_t1_max": float(sw["t1_max"]),
                           "sweep_omega": float(sw["omega"]), "sweep_n_mu": len(sw["mus"]),
                           "sweep_n_ratio": len(sw["ratios"]), "sweep_mu_min": min(sw["mus"]),
                           "sweep_mu_max": max(sw["mus"]), "sweep_ratio_min": min(sw["ratios"]),
                           "sweep_ratio_max": max(sw["ratios"])}
    for kind in ("linear", "circular"):
        rs = [r for r in rows if r["forcing"] == kind]
        p = f"sweep_{kind}_"
        out[p + "points"] = len(rs)
        for c in CLASSES:
            out[p + c] = sum(1 for r in rs if r["survivor_class"] == c)
        rest = [r for r in rs if float(r["amp_over_g"]) <= float(r["mu"])]
        out[p + "rest_region"] = len(rest)
        out[p + "rest_region_equilibria"] = sum(1 for r in rest if r["survivor_class"] == "permanent_equilibrium")
        per = [r for r in rs if r["survivor_class"] == "periodic"]
        near = [r for r in per if float(r["orbit_motion"]) <= NEAR_REST_MOTION]
        out[p + "near_rest"] = len(near)
        moving = [r for r in per if float(r["orbit_motion"]) > NEAR_REST_MOTION]
        out[p + "moving_orbits"] = len(moving)
        out[p + "stick_slip"] = sum(1 for r in moving if r["orbit_kind"] == "stick_slip")
        mults = [float(r["orbit_multiplier_1"]) for r in moving]
        if mults:
            out[p + "multiplier_min"], out[p + "multiplier_max"] = min(mults), max(mults)
        out[p + "at_tol"] = sum(1 for r in rs if at_tol(r["cell_size"], sw["tol"]))
        out[p + "raised"] = sum(1 for r in rs if float(r["horizon"]) > float(sw["t1"]))
        # against the cell floor of orbits with distinct moduli (equal moduli, as at a cone, give h itself)
        m12 = [(float(r["orbit_multiplier_1"]), float(r["orbit_multiplier_2"]), float(r["cell_size"])) for r in moving]
        ratios = [c / floor for m1, m2, c in m12 if not math.isclose(m1, m2, rel_tol=1e-6)
                  and math.isfinite(floor := cell_floor(m1, m2, H_MIN_RTOL * float(sw["rtol"])))]
        if ratios:
            out[p + "floor_ratio_min"], out[p + "floor_ratio_max"] = min(ratios), max(ratios)
        out[p + "errors"] = sum(1 for r in rs if r["located"] == "error")
        out[p + "unresolved"] = sum(1 for r in rs if r["located"] == "unresolved_jump")
    cones = [r for r in rows if r["forcing"] == "circular" and math.isfinite(float(r["cone_theta"]))]
    out["sweep_cone_points"] = len(cones)
    out["sweep_cone_shadowed"] = sum(1 for r in cones if float(r["cone_theta_diff"]) <= CONE_MATCH_TOL)
    out["sweep_cone_all_unstable"] = all(float(r["cone_max_multiplier"]) > 1.0 for r in cones) if cones else False
    hz = sorted(float(T) for T in sw["horizons"])
    at = {T: [h for h in horizon if float(h["horizon"]) == T] for T in hz}
    out["sweep_horizons"] = ", ".join(f"{T:g}" for T in hz)
    out["sweep_horizon_runs"] = len(at[hz[0]])
    for name, T in (("first", hz[0]), ("last", hz[-1])):
        out[f"sweep_horizon_{name}_survived"] = sum(1 for h in at[T] if _truth(h["survived"]))
        out[f"sweep_horizon_{name}_changed"] = sum(1 for h in at[T] if h["survivor_class"] != h["class_at_t1"])
    out["sweep_horizon_last_all_rest"] = all(h["survivor_class"] in ("permanent_equilibrium", "boundary")
                                             for h in at[hz[-1]] if _truth(h["survived"]))
    t_up = [float(h["t_up"]) for h in horizon if not _truth(h["survived"]) and math.isfinite(float(h["t_up"]))]
    if t_up:
        out["sweep_fall_time_min"], out["sweep_fall_time_max"] = min(t_up), max(t_up)
    return out
