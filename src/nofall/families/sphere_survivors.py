"""The sphere family's motions that never fall: the glue of its ``wazewski`` and ``never_fall`` subsections
(cross-key checks, one run per Ważewski case, the rest/cone table, their numbers).

The computations are ``nofall.science.sphere_never_fall`` (imported inside the run functions: a dry run
of the workflow compiles no kernel). Units: t [s], a [m/s^2], angles [rad].
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

#: The columns of the table results/sphere/wazewski.csv (one row per case).
SUMMARY_COLUMNS = ("case", "forcing", "mu", "amplitude", "omega", "theta", "phi", "x", "y", "cell_size", "n_cells",
                   "rim_winding", "final_winding", "n_trajectories", "t_direct", "t1", "t1_max", "horizon", "survived", "survivor_class",
                   "located", "reason", "rim_check", "orbit_kind", "orbit_residual", "orbit_theta_min",
                   "orbit_theta_max", "orbit_multiplier_1", "orbit_multiplier_2", "orbit_y_max", "orbit_runs",
                   "orbit_motion", "cone_theta_diff", "cone_multiplier", "planar_multiplier")


#: Largest polar-angle difference [rad] from the cone's closed form at which a shadowed orbit is the cone.
CONE_MATCH_TOL = 1e-8


def at_tol(cell_size: Any, tol: Any) -> bool:
    """Whether a table's final cell size is no larger than tol (to the table's 1e-9 relative rounding)."""
    return float(cell_size) <= float(tol) * (1.0 + 1e-9)


def case_names(sec: Mapping[str, Any]) -> list[str]:
    """The names of the Ważewski cases of the section ``sphere``."""
    return [c["name"] for c in sec["wazewski"]["cases"]]


def check_section(sec: Mapping[str, Any]) -> None:
    """Cross-key checks of the (schema-validated) subsections ``wazewski`` and ``never_fall``; ValueError
    naming the key and its value."""
    names = case_names(sec)
    if len(set(names)) != len(names):
        raise ValueError(f"config sphere.wazewski.cases names must be unique, got {names!r}")
    w = sec["wazewski"]
    if not w["tol"] * (1.0 + 1e-9) >= 100.0 * w["rtol"]:
        raise ValueError(f"config sphere.wazewski.tol must be at least 100 rtol = {100.0 * w['rtol']!r} (a cell must "
                         f"be wider than the exit azimuth's integration error), got {w['tol']!r}")
    if not w["t1_max"] >= w["t1"]:
        raise ValueError(f"config sphere.wazewski.t1_max must be >= t1 = {w['t1']!r}, got {w['t1_max']!r}")


def case_section(sec: Mapping[str, Any], name: str) -> dict[str, Any]:
    """The settings one Ważewski case reads (a rule's params: editing one case reruns that case only)."""
    w = sec["wazewski"]
    case = next((c for c in w["cases"] if c["name"] == name), None)
    if case is None:
        raise ValueError(f"case must be one of {case_names(sec)}, got {name!r}")
    return {**{k: v for k, v in w.items() if k != "cases"}, "case": case}


def run_case(pendulum: Mapping[str, float], cs: Mapping[str, Any]):
    """(summary row, cell rows, exit-map rows) of the case section ``cs`` (``case_section``)."""
    from nofall.science.sphere_never_fall import wazewski_case
    from nofall.sphere import SphericalPendulum

    c = cs["case"]
    pend = SphericalPendulum(pendulum["l"], pendulum["g"], c["mu"])
    summary, cells, emap = wazewski_case(pend, c["forcing"], c["amplitude"], c["omega"], cs["t1"], cs["tol"],
                                         cs["rtol"], cs["n_edge"], cs["map_n"], cs["map_rtol"], cs["t1_max"])
    head = {"case": c["name"], "forcing": c["forcing"], "mu": c["mu"], "amplitude": c["amplitude"], "omega": c["omega"]}
    return {**head, **summary}, cells, emap


def survivor_run(pendulum: Mapping[str, float], cs: Mapping[str, Any], summary: Mapping[str, Any]):
    """(forcing, run) of the located start of the summary row ``summary`` (results/sphere/wazewski/
    <case>_summary.csv) of the case section ``cs`` (``case_section``): the run that gave its t_direct
    (``science.sphere_never_fall.located_run``). ValueError naming the case if it located no start."""
    from nofall.science.sphere_never_fall import forcing, located_run
    from nofall.sphere import SphericalPendulum

    c = cs["case"]
    x, y = float(summary["x"]), float(summary["y"])
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"case {c['name']!r} located no start (class {summary['survivor_class']!r})")
    pend = SphericalPendulum(pendulum["l"], pendulum["g"], c["mu"])
    run = located_run(pend, c["forcing"], c["amplitude"], c["omega"], x, y, float(summary["horizon"]), cs["rtol"])
    return forcing(c["forcing"], c["amplitude"], c["omega"]), run


def never_fall_rows(pendulum: Mapping[str, float], sec: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The rows of results/sphere/never_fall.csv (``science.sphere_never_fall.never_fall_rows``)."""
    from nofall.science import sphere_never_fall as N
    from nofall.sphere import SphericalPendulum

    nf = sec["never_fall"]
    pend = SphericalPendulum(pendulum["l"], pendulum["g"], nf["mu"])
    return N.never_fall_rows(pend, nf["omega"], nf["ratios"], nf["n_phi"], nf["rtol"])


def _finite(rows: Sequence[Mapping[str, Any]], key: str) -> list[float]:
    return [float(r[key]) for r in rows if math.isfinite(float(r[key]))]


def _truth(v: Any) -> bool:
    """A table cell read back as a bool ("True"/"False" strings or bools)."""
    return v is True or str(v) == "True"


def _orbit_numbers(p: str, s: Mapping[str, Any]) -> dict[str, Any]:
    """The numbers of the orbit a case's located start shadows; the counts ``orbit_found``, ``orbit_in_plane``
    (the planar search found it from its rest point) and ``orbit_on_cone`` (within CONE_MATCH_TOL of the
    cone's polar angle) are 0 or 1 and always present, for the paper's branches."""
    if not str(s.get("orbit_kind", "")) or str(s["orbit_kind"]) == "nan":
        return {p + "orbit_found": 0, p + "orbit_in_plane": 0, p + "orbit_on_cone": 0}
    cone_diff = float(s["cone_theta_diff"])
    out: dict[str, Any] = {p + "orbit_found": 1, p + "orbit_kind": str(s["orbit_kind"]).replace("_", "-"),
                           p + "orbit_runs": int(float(s["orbit_runs"])),
                           p + "orbit_in_plane": int(math.isfinite(float(s["planar_multiplier"]))),
                           p + "orbit_on_cone": int(cone_diff <= CONE_MATCH_TOL)}
    for k in ("orbit_residual", "orbit_theta_min", "orbit_theta_max", "orbit_multiplier_1", "orbit_multiplier_2",
              "orbit_y_max", "cone_theta_diff", "cone_multiplier", "planar_multiplier"):
        out[p + k] = float(s[k])
    m = float(s["orbit_multiplier_1"])
    for k in ("planar_multiplier", "cone_multiplier"):
        out[p + k + "_rel_diff"] = abs(m - float(s[k])) / float(s[k])
    return out


def numbers(summaries: Sequence[Mapping[str, Any]], nf: Sequence[Mapping[str, Any]],
            sec: Mapping[str, Any]) -> dict[str, Any]:
    """The numbers.json entries of the Ważewski cases (``wazewski_<case>_...``) and of the rest/cone table
    (``nf_...``): keys [a-z0-9_]+."""
    w = sec["wazewski"]
    from nofall.sphere.wazewski import H_MIN_RTOL, cell_floor

    out: dict[str, Any] = {"wazewski_t1": float(w["t1"]), "wazewski_t1_max": float(w["t1_max"]),
                           "wazewski_tol": float(w["tol"]),
                           "wazewski_rtol": float(w["rtol"]), "wazewski_map_n": int(w["map_n"])}
    for s in summaries:
        p = f"wazewski_{s['case']}_"
        for k in ("mu", "amplitude", "omega", "theta", "phi", "cell_size", "t_direct", "horizon"):
            out[p + k] = float(s[k])
        out[p + "at_tol"] = int(at_tol(s["cell_size"], w["tol"]))  # a count (the paper branches on it)
        h = H_MIN_RTOL * float(w["rtol"])
        floor = cell_floor(float(s["orbit_multiplier_1"]), float(s["orbit_multiplier_2"]), h)
        if math.isfinite(floor):  # floor = h**e; a cell of tol would need the sampling limit tol**(1/e)
            out[p + "cell_floor"] = floor
            out[p + "h_needed"] = float(w["tol"]) ** (math.log(h) / math.log(floor))
        for k in ("n_cells", "rim_winding", "final_winding", "n_trajectories"):
            out[p + k] = int(float(s[k]))
        out[p + "survived"] = _truth(s["survived"])
        out[p + "class"] = str(s["survivor_class"]).replace("_", " ")
        out[p + "located"] = str(s["located"]).replace("_", " ")
        out.update(_orbit_numbers(p, s))
    rest = [r for r in nf if _truth(r["rest_circular"])]
    cones = [r for r in nf if _truth(r["cone_proved"])]
    below = [r for r in nf if float(r["ratio"]) <= 1.0]
    out.update({
        "nf_mu": float(sec["never_fall"]["mu"]), "nf_omega": float(sec["never_fall"]["omega"]),
        "nf_rows": len(nf), "nf_rest_rows": len(rest), "nf_cone_rows": len(cones),
        "nf_ratio_min": min(float(r["ratio"]) for r in nf), "nf_ratio_max": max(float(r["ratio"]) for r in nf),
        "nf_every_amplitude": all(str(r["motion"]) != "none" for r in nf),
        "nf_rest_iff_below": all(_truth(r["rest_circular"]) == _truth(r["rest_linear"]) == (float(r["ratio"]) <= 1.0)
                                 for r in nf),
        "nf_cone_iff_above": all(_truth(r["cone_proved"]) == (float(r["ratio"]) > 1.0) for r in nf),
        "nf_band_max_diff": max(_finite(nf, "band_diff"), default=math.nan),
        "nf_all_unstable": all(not _truth(r["stable"]) for r in cones) if cones else False,
    })
    if below:
        out["nf_rest_cap_min"] = min(_finite(below, "rest_cap_theta"), default=math.nan)
    if cones:
        mult, dev = _finite(cones, "max_multiplier"), _finite(cones, "cone_deviation")
        out.update(nf_multiplier_min=min(mult), nf_multiplier_max=max(mult), nf_cone_deviation_max=max(dev),
                   nf_theta_width_max=max(float(r["theta_hi"]) - float(r["theta_lo"]) for r in cones),
                   nf_cone_theta_min=min(float(r["theta_lo"]) for r in cones),
                   nf_cone_theta_max=max(float(r["theta_hi"]) for r in cones))
    return {k: v for k, v in out.items() if not (isinstance(v, float) and math.isnan(v))}
