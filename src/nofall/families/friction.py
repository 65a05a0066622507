"""The friction result family: pure functions over plain data for ``workflow/scripts/friction_*.py``.

Four studies of the laws of ``nofall.core.friction`` (docs/friction.md):

- the Coulomb limit (Stribeck with mu_s = mu_d, c = 0 against Coulomb, every solver, every arc) and the
  agreement of the four solvers on one Stribeck case;
- the right-uniqueness bound L of ``nofall.science.stribeck_uniqueness`` against sampled rho per law;
- Ważewski shooting under a Stribeck law along p = slope (q - pi/2) + offset, and a sweep of it over
  (mu_s/mu_d, v_s, A/g) for a(t) = A sin(omega t), each survivor classified (``nofall.science.survivors``).

A periodic class needs an orbit that closes under the Stribeck law itself (``find_periodic`` runs the
event solver, which has the law). Its multipliers: a stick-slip orbit's come from finite differences
of the stick map (law-agnostic); for an orbit that only slips ``find_periodic``'s variational equations
are Coulomb's, so they are replaced here by a central-difference Jacobian of the stroboscopic map
(``fd_multipliers``). Units: SI; q [rad] from the horizontal, p [rad/s], t [s], v_s [rad/s], c [1/s].
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

from nofall.core.forcing import Forcing
from nofall.core.friction import Friction
from nofall.core.model import Pendulum

LAW_KEYS = ("mu_s", "mu_d", "v_s", "delta", "viscous")
#: Columns of results/friction/coulomb_limit.csv.
LIMIT_COLUMNS = ("arc", "solver", "mu", "forcing", "q0", "p0", "t1", "status", "same_status", "same_events",
                 "max_dq", "max_dp", "max_dt")
#: The edge slip branch of a law with delta < 1 (``stribeck_uniqueness.edge_slip_branch`` at a = 0), as
#: columns branch_<key> of uniqueness.csv (NaN for the other laws).
BRANCH_KEYS = ("a", "exponent", "exponent_predicted", "max_rel_dev", "rel_dev_first", "p_start", "p_stop")
#: Columns of results/friction/uniqueness.csv (one row per law).
UNIQUENESS_COLUMNS = ("name", "mu_s", "mu_d", "v_s", "delta", "viscous", "L", "max_ratio_same",
                      "max_ratio_straddle", "max_ratio_near", "max_rho_near", "violated", "growth_exponent_near",
                      "n_pairs", *(f"branch_{k}" for k in BRANCH_KEYS))
#: Where a survivor's multiplier comes from (its row's multiplier_method), as the paper's text names it.
MULTIPLIER_SOURCES = {"stick_map": "the slope of the stick-angle map",
                      "fd_map": "central differences of the period map", "": "no computed multiplier"}
#: Columns of results/friction/shooting.csv and sweep.csv.
SHOOT_COLUMNS = ("name", "ratio", "mu_s", "mu_d", "v_s", "delta", "viscous", "amp_over_g", "amplitude", "omega",
                 "horizon", "survival_fraction", "kind", "q0", "p0", "t_survived", "t_resolved", "survivor_class",
                 "period_residual", "max_multiplier", "multiplier_method", "orbit_q", "orbit_p", "orbit_t",
                 "reason")


def law_from(spec: Mapping[str, Any], where: str = "law") -> Friction:
    """A Stribeck law from {mu_s, mu_d, v_s[, delta, viscous]}; a bad value is a ValueError naming ``where.key``."""
    try:
        return Friction.stribeck(spec["mu_s"], spec["mu_d"], spec["v_s"], delta=spec.get("delta", 2.0),
                                 viscous=spec.get("viscous", 0.0))
    except KeyError as exc:
        raise ValueError(f"config {where} needs the key {exc.args[0]!r}") from None
    except ValueError as exc:
        raise ValueError(f"config {where}: {exc}") from None


def check_section(sec: Mapping[str, Any]) -> None:
    """Cross-key checks of the config section ``friction`` the schema cannot express (ValueError naming the key)."""
    law_from(sec["agreement"]["law"], "friction.agreement.law")
    cases = sec["shooting"]["cases"]
    for i, case in enumerate(cases):
        law_from(case["law"], f"friction.shooting.cases[{i}].law")
        Forcing.from_dict(dict(case["forcing"]))
    laws = sec["uniqueness"]["laws"]
    for i, spec in enumerate(laws):
        law_from(spec, f"friction.uniqueness.laws[{i}]")
    for key, items in (("uniqueness.laws", laws), ("shooting.cases", cases)):
        names = [s["name"] for s in items]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"config friction.{key} names must be unique, got duplicates {dup!r}")
    case_names = {c["name"] for c in cases}
    clash = sorted(case_names & ({s["name"] for s in laws} | {"sweep", "limit", "agree"}))
    if clash:
        raise ValueError(f"config friction.shooting.cases names must differ from the law names and from "
                         f"'sweep', 'limit', 'agree' (numbers.json prefixes), got {clash!r}")
    u = sec["uniqueness"]
    if not u["r_min"] < u["r_max"]:
        raise ValueError(f"config friction.uniqueness.r_max must be > r_min = {u['r_min']!r}, got {u['r_max']!r}")
    box = u["domain"]
    for key in ("q", "p", "t"):
        lo, hi = box[key]
        if not lo < hi:
            raise ValueError(f"config friction.uniqueness.domain.{key} must be increasing, got {[lo, hi]!r}")
    for i, arc in enumerate(sec["coulomb_limit"]["arcs"]):
        Forcing.from_dict(dict(arc["forcing"]))
        if arc["t1"] <= 0.0:
            raise ValueError(f"config friction.coulomb_limit.arcs[{i}].t1 must be > 0, got {arc['t1']!r}")
    sw = sec["sweep"]
    if sw["mu_d"] * max(sw["ratios"]) > 10.0:
        raise ValueError(f"config friction.sweep.ratios: mu_s = mu_d * ratio must be <= 10, got max ratio "
                         f"{max(sw['ratios'])!r} with mu_d = {sw['mu_d']!r}")


def _pend(pendulum: Mapping[str, Any], law: Friction | None = None, mu: float | None = None) -> Pendulum:
    l, g = pendulum.get("l", 1.0), pendulum.get("g", 9.81)
    if law is not None:
        return Pendulum(l, g, friction=law)
    if mu is None:
        raise ValueError("a pendulum needs a friction law or mu, got neither")
    return Pendulum(l, g, mu)


def _text(spec: Mapping[str, Any]) -> str:
    d = dict(spec)
    return d.pop("family") + ":" + ",".join(f"{k}={v!r}" for k, v in sorted(d.items()))


def limit_row(pendulum: Mapping[str, Any], arc: Mapping[str, Any], index: int, solver: str,
              options: Mapping[str, Any], v_s: float) -> dict[str, Any]:
    """Coulomb(mu) against Stribeck(mu, mu, v_s) on one arc with one solver: the largest differences.

    The Stribeck run is compared at its own samples with the Coulomb run's ``sample`` (its dense output
    between samples); the event and time-stepping solvers take identical steps, so their differences
    are those of the samples themselves. ``max_dt`` is the difference of the end times [s].
    """
    from nofall.simulation import simulate

    forcing = Forcing.from_dict(dict(arc["forcing"]))
    mu = float(arc["mu"])
    run = dict(q0=arc["q0"], p0=arc["p0"], t0=0.0, t1=arc["t1"], solver=solver, **dict(options))
    c = simulate(_pend(pendulum, mu=mu), forcing, **run)
    s = simulate(_pend(pendulum, law=Friction.stribeck(mu, mu, v_s)), forcing, **run)
    if solver in ("event", "timestep") and c.t.shape == s.t.shape and np.array_equal(c.t, s.t):
        dq, dp = np.abs(c.q - s.q), np.abs(c.p - s.p)
    else:
        t_common = s.t[s.t <= c.t_end]
        cq, cp = c.sample(t_common)
        dq, dp = np.abs(cq - s.q[: t_common.size]), np.abs(cp - s.p[: t_common.size])
    return {"arc": index, "solver": solver, "mu": mu, "forcing": _text(arc["forcing"]), "q0": float(arc["q0"]),
            "p0": float(arc["p0"]), "t1": float(arc["t1"]), "status": s.status, "same_status": c.status == s.status,
            "same_events": [e.kind for e in c.events] == [e.kind for e in s.events],
            "max_dq": float(np.max(dq)) if dq.size else math.nan, "max_dp": float(np.max(dp)) if dp.size else math.nan,
            "max_dt": abs(float(c.t_end) - float(s.t_end))}


def coulomb_limit_rows(pendulum: Mapping[str, Any], arcs: Sequence[Mapping[str, Any]],
                       solvers: Mapping[str, Mapping[str, Any]], v_s: float) -> list[dict[str, Any]]:
    """``limit_row`` for every arc x solver (solver name -> its options), arcs first."""
    return [limit_row(pendulum, arc, i, name, opts, v_s)
            for i, arc in enumerate(arcs) for name, opts in solvers.items()]


def agreement(pendulum: Mapping[str, Any], case: Mapping[str, Any]) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """The four solvers on one Stribeck case: ``solver_convergence`` rows and a summary.

    Summary: observed rates per solver (least squares of log error on log parameter), the event error
    at the middle rung, the reference solver's sup distance to the tightest event run, the event kinds
    of that run, and whether every run ended with the reference's status.
    """
    from nofall.science import uniqueness as U
    from nofall.simulation import simulate

    pend = _pend(pendulum, law=law_from(case["law"], "friction.agreement.law"))
    forcing = Forcing.from_dict(dict(case["forcing"]))
    ladders = {k: list(case[k]) for k in ("event", "timestep", "regularized")}
    rows, ref = U.solver_convergence(pend, forcing, case["q0"], case["p0"], 0.0, case["t1"], ladders)
    rates = U.observed_rates(rows, floor=case["fit_floor"])
    r_tol = case["reference_tol"]
    tr = simulate(pend, forcing, case["q0"], case["p0"], 0.0, case["t1"], solver="reference", rtol=r_tol, atol=r_tol)
    d, _ = U.sup_distance(tr, U.dense_interpolant(pend, forcing, ref), ref.t_end)
    rows.append({"solver": "reference", "parameter": "rtol", "value": r_tol, "sup_error": d,
                 "status": tr.status, "exit_time": tr.exit_time, "n_samples": int(tr.t.size)})
    summary = {"rates": rates, "reference_distance": d, "n_stick": ref.count("stick"),
               "n_release": ref.count("release"),
               "status": ref.status, "same_status": all(r["status"] == ref.status for r in rows),
               "same_events_reference": [e.kind for e in tr.events] == [e.kind for e in ref.events],
               "max_error": {s: min(r["sup_error"] for r in rows if r["solver"] == s) for s in (*ladders, "reference")}}
    return rows, summary


def uniqueness_rows(pendulum: Mapping[str, Any], sec: Mapping[str, Any]) -> tuple[list[dict], list[dict]]:
    """Per law of ``sec["laws"]``: the bound L, the largest sampled rho/L of each kind, the growth exponent.

    Returns (one summary row per law, every per-bin row of ``stribeck_uniqueness.rho_rows`` with its law).
    The same seed for every law: the same sample positions, so the laws are compared on equal terms.
    """
    from nofall.science import stribeck_uniqueness as SU
    from nofall.science import uniqueness as U

    forcing = Forcing.from_dict(dict(sec["forcing"]))
    d = sec["domain"]
    box = U.Box(d["q"][0], d["q"][1], d["p"][0], d["p"][1], d["t"][0], d["t"][1])
    edges = U.distance_bins(sec["r_min"], sec["r_max"], sec["n_bins"])
    summaries, bins = [], []
    for i, spec in enumerate(sec["laws"]):
        law = law_from(spec, f"friction.uniqueness.laws[{i}]")
        pend = _pend(pendulum, law=law)
        rows, s = SU.rho_rows(pend, forcing, box, edges, sec["n_pairs"], sec["seed"])
        # delta < 1: the slip solution leaving rest at the edge of the static band, against its power law
        branch = SU.edge_slip_branch(pend)[1] if law.delta < 1.0 and law.mu_s > law.mu_d else {}
        summaries.append({"name": spec["name"], **{k: getattr(law, k) for k in LAW_KEYS}, "L": s["L"],
                          "max_ratio_same": s["max_ratio_same"], "max_ratio_straddle": s["max_ratio_straddle"],
                          "max_ratio_near": s["max_ratio_near"], "max_rho_near": s["max_rho_near"],
                          "violated": s["violated"], "growth_exponent_near": s["growth_exponent_near"],
                          "n_pairs": s["n_pairs"], **{f"branch_{k}": branch.get(k, math.nan) for k in BRANCH_KEYS}})
        bins += [{"name": spec["name"], **r} for r in rows]
    return summaries, bins


def fd_multipliers(pend: Pendulum, forcing: Forcing, q: float, p: float, t0: float, period: float,
                   h: float = 1e-6, rtol: float = 1e-12, atol: float = 1e-14) -> np.ndarray:
    """Eigenvalues of the central-difference Jacobian of the stroboscopic map at (q, p) at t0 (step h).

    Accurate to O(h^2 |P'''|) plus tolerance / h (~1e-7 relative here); for a slip orbit whose
    neighbours slip too (no stick or release within a period, else P is not differentiable there).
    """
    from nofall.simulation import simulate_batch

    q0 = np.array([q + h, q - h, q, q])
    p0 = np.array([p, p, p + h, p - h])
    res = simulate_batch(pend, forcing, q0, p0, t0, t0 + period, rtol=rtol, atol=atol, stop_on_exit=False)
    if np.any(res.status == "failed"):
        return np.array([math.nan, math.nan])
    J = np.array([[res.q_end[0] - res.q_end[1], res.q_end[2] - res.q_end[3]],
                  [res.p_end[0] - res.p_end[1], res.p_end[2] - res.p_end[3]]]) / (2.0 * h)
    return np.linalg.eigvals(J)


def shoot_row(pendulum: Mapping[str, Any], law: Friction, forcing_spec: Mapping[str, Any], curve: Mapping[str, Any],
              horizon: float, options: Mapping[str, Any], name: str = "") -> dict[str, Any]:
    """Ważewski shooting under ``law`` along p = slope (q - pi/2) + offset to ``horizon`` [s], classified.

    ``options`` go to ``nofall.science.wazewski.shoot`` (n_grid, k, rtol, atol, max_refresh, refresh_separation).
    A periodic survivor whose orbit only slips gets ``fd_multipliers`` (multiplier_method "fd_map"); a
    stick-slip orbit keeps the stick map's ("stick_map"). An exception inside the shooting is recorded
    in ``reason`` with class "none" rather than stopping a sweep.
    """
    from nofall.science.wazewski import LinearCurve, ShootOptions, shoot

    pend = _pend(pendulum, law=law)
    forcing = Forcing.from_dict(dict(forcing_spec))
    amp = float(forcing_spec.get("amplitude", math.nan))
    row: dict[str, Any] = {k: math.nan for k in SHOOT_COLUMNS}
    row.update(name=name, ratio=law.mu_s / law.mu_d if law.mu_d > 0.0 else math.nan,
               **{k: getattr(law, k) for k in LAW_KEYS}, amp_over_g=amp / pend.g, amplitude=amp,
               omega=float(forcing_spec.get("omega", math.nan)), horizon=float(horizon), kind="", survivor_class="none",
               multiplier_method="", reason="")
    try:
        sv = shoot(pend, forcing, LinearCurve(curve.get("slope", 1.0), curve.get("offset", 0.0)), 0.0, horizon,
                   options=ShootOptions.from_mapping(options, confirm=False))
    except (RuntimeError, ValueError) as exc:  # recorded, not raised: one bad point must not stop a sweep
        row["reason"] = f"{type(exc).__name__}: {exc}"
        return row
    row.update(survival_fraction=sv.survival_fraction, kind=sv.kind, q0=sv.q0, p0=sv.p0, t_survived=sv.t_survived,
               t_resolved=sv.t_resolved, survivor_class=sv.survivor_class, period_residual=sv.period_residual,
               max_multiplier=sv.max_multiplier, reason=sv.class_reason)
    if sv.survivor_class == "periodic" and sv.orbit_point:
        q, p, t, T = sv.orbit_point
        row.update(orbit_q=q, orbit_p=p, orbit_t=t)
        if p == 0.0:
            row["multiplier_method"] = "stick_map"
        else:  # find_periodic's variational equations are Coulomb's: use the map of this law
            mults = fd_multipliers(pend, forcing, q, p, t, T, rtol=options.get("rtol", 1e-12),
                                   atol=options.get("atol", 1e-14))
            row.update(max_multiplier=float(np.max(np.abs(mults))), multiplier_method="fd_map")
    return row


def sweep_rows(pendulum: Mapping[str, Any], sec: Mapping[str, Any], options: Mapping[str, Any]) -> list[dict[str, Any]]:
    """``shoot_row`` over ratios x v_s x amp_over_g (this order) for a(t) = A sin(omega t), A = (A/g) g."""
    g = pendulum.get("g", 9.81)
    rows = []
    for ratio in sec["ratios"]:
        for v_s in sec["v_s"]:
            law = Friction.stribeck(sec["mu_d"] * ratio, sec["mu_d"], v_s, delta=sec["delta"], viscous=sec["viscous"])
            for r in sec["amp_over_g"]:
                spec = {"family": "harmonic", "amplitude": r * g, "omega": sec["omega"]}
                rows.append(shoot_row(pendulum, law, spec, sec, sec["horizon"], options, name="sweep"))
    return rows


def class_counts(rows: Sequence[Mapping[str, Any]]) -> dict[str, int]:
    """How many rows fall in each survivor class of ``nofall.science.survivors.CLASSES``."""
    from nofall.science.survivors import CLASSES

    return {c: sum(1 for r in rows if r["survivor_class"] == c) for c in CLASSES}


def _max(values) -> float:
    vals = [float(v) for v in values if math.isfinite(float(v))]
    return max(vals) if vals else math.nan


def headline_numbers(limit: Sequence[Mapping[str, Any]], agree: Sequence[Mapping[str, Any]],
                     uniq: Sequence[Mapping[str, Any]], shooting: Sequence[Mapping[str, Any]],
                     sweep: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """numbers.json of the family from its tables (rows as ``nofall.core.io.read_rows`` returns them).

    Keys [a-z][a-z0-9_]*: ``limit_*`` (largest Coulomb/Stribeck difference per solver group),
    ``agree_*`` (rates and errors of the four solvers), ``<law>_*`` per uniqueness law, ``<case>_*`` per
    shooting case, ``sweep_*`` (class counts, survival to the horizon).
    """
    from nofall.core import io
    from nofall.science.survivors import ALL_TIME

    compiled = [r for r in limit if r["solver"] in ("event", "timestep")]
    python = [r for r in limit if r["solver"] not in ("event", "timestep")]
    out: dict[str, Any] = {
        "limit_n_arcs": len({int(r["arc"]) for r in limit}),
        "limit_max_diff_compiled": _max(max(r["max_dq"], r["max_dp"]) for r in compiled),
        "limit_max_diff_python": _max(max(r["max_dq"], r["max_dp"]) for r in python),
        "limit_same_events": all(io.flag(r["same_events"]) and io.flag(r["same_status"]) for r in limit),
    }
    by: dict[str, list[Mapping[str, Any]]] = {}
    for r in agree:
        by.setdefault(r["solver"], []).append(r)
    for solver, rs in by.items():
        rs = sorted(rs, key=lambda r: r["value"])
        # the tightest event rung is the reference itself (error 0): report the next one
        pick = rs[1] if solver == "event" and len(rs) > 1 else rs[0]
        out[f"agree_{solver}_value"] = float(pick["value"])
        out[f"agree_{solver}_error"] = float(pick["sup_error"])
    from nofall.science import uniqueness as U

    for solver, rate in U.observed_rates(agree, floor=0.0).items():
        out[f"agree_{solver}_rate"] = rate
    for r in uniq:
        n = r["name"]
        out.update({f"{n}_l": r["L"], f"{n}_max_ratio_same": r["max_ratio_same"],
                    f"{n}_max_ratio_straddle": r["max_ratio_straddle"], f"{n}_max_ratio_near": r["max_ratio_near"],
                    f"{n}_max_rho_near": r["max_rho_near"],
                    f"{n}_growth_exponent": r["growth_exponent_near"], f"{n}_violated": io.flag(r["violated"]),
                    f"{n}_delta": r["delta"], f"{n}_mu_s": r["mu_s"], f"{n}_mu_d": r["mu_d"], f"{n}_v_s": r["v_s"]})
        if math.isfinite(float(r.get("branch_exponent", math.nan))):
            out.update({f"{n}_branch_{k}": float(r[f"branch_{k}"]) for k in BRANCH_KEYS})
    for r in shooting:
        n = r["name"]
        # the class in words ("finite horizon", not the identifier finite_horizon): it is printed in the text
        out.update({f"{n}_class": r["survivor_class"].replace("_", " "), f"{n}_kind": r["kind"],
                    f"{n}_q0": r["q0"], f"{n}_p0": r["p0"],
                    f"{n}_t_resolved": r["t_resolved"], f"{n}_t_survived": r["t_survived"],
                    f"{n}_period_residual": r["period_residual"], f"{n}_max_multiplier": r["max_multiplier"],
                    f"{n}_multiplier_method": r["multiplier_method"] or "none",
                    f"{n}_multiplier_source": MULTIPLIER_SOURCES[r["multiplier_method"]],
                    **{f"{n}_{k}": r[k] for k in ("mu_s", "mu_d", "v_s", "viscous", "amplitude", "omega", "horizon")}})
    counts = class_counts(sweep)
    out.update({f"sweep_n_{c}": k for c, k in counts.items()})
    out["sweep_n_points"] = len(sweep)
    out["sweep_mu_d"] = float(sweep[0]["mu_d"]) if sweep else math.nan
    out["sweep_n_all_time"] = sum(counts[c] for c in ALL_TIME)
    out["sweep_n_reached_horizon"] = sum(1 for r in sweep if r["t_survived"] >= r["horizon"])
    out["sweep_max_periodic_residual"] = _max(r["period_residual"] for r in sweep if r["survivor_class"] == "periodic")
    out["sweep_n_ratio_above_one_all_time"] = sum(1 for r in sweep if r["ratio"] > 1.0
                                                  and r["survivor_class"] in ALL_TIME)
    # held for all time although A > mu_d g: only the static coefficient holds the rod there
    out["sweep_n_static_only"] = sum(1 for r in sweep if r["survivor_class"] == "permanent_equilibrium"
                                     and r["amp_over_g"] > r["mu_d"])
    return out

