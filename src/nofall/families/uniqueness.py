"""The uniqueness family's glue: its config section and its numbers.json.

Checks the config section ``uniqueness`` beyond its schema and builds the headline numbers the paper
quotes from the tables of the four checks (rho by bin, transversality, solver convergence, backward
pair). The checks themselves stay in ``nofall.science.uniqueness``. Vectors x = (q, p) in (rad, rad/s).
"""

from __future__ import annotations

import math
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from nofall.core import io
from nofall.science.uniqueness import PARAMETER


def _finite(values: Iterable[float]) -> list[float]:
    return [float(v) for v in values if math.isfinite(float(v))]


def headline_numbers(
    summary: Sequence[Mapping[str, Any]], transversality_rows: Sequence[Mapping[str, Any]],
    rates: Sequence[Mapping[str, Any]], solver_rows: Sequence[Mapping[str, Any]], backward: Mapping[str, Any],
) -> dict[str, Any]:
    """The paper's numbers of the family (keys [a-z_]+) from the tables of the four checks.

    Rates are the median over states of the fitted per-state rates (NaN rates, e.g. eps that never
    matters because the solution stays away from p = 0, are left out); the *_min/_max keys give the
    spread. Coverage flags say whether the states' reference runs include each event kind.
    """
    phys = [r for r in summary if not io.flag(r["control"])]
    ctrl = [r for r in summary if io.flag(r["control"])]
    out: dict[str, Any] = {
        "max_rho_over_l": max(max(float(r["max_ratio_same"]), float(r["max_ratio_straddle"])) for r in phys),
        "max_rho_over_l_straddle": max(float(r["max_ratio_straddle"]) for r in phys),
        "lipschitz_min": min(float(r["L"]) for r in phys),
        "lipschitz_max": max(float(r["L"]) for r in phys),
        "n_parameter_sets": len(phys),
        # the friction coefficients sampled, as the text lists them ("0, 0.1, 0.5, 1.5")
        "mus": ", ".join(f"{m:g}" for m in sorted({float(r["mu"]) for r in phys})),
        "physical_violations": sum(io.flag(r["violated"]) for r in phys),
        "n_pairs": int(sum(int(r["n_pairs"]) for r in summary)),
    }
    if ctrl:
        g = _finite(r["growth_exponent"] for r in ctrl)
        out["control_violates"] = all(io.flag(r["violated"]) for r in ctrl)
        out["control_growth_exponent"] = float(np.mean(g)) if g else float("nan")
        out["control_growth_exponent_min"] = min(g) if g else float("nan")
        out["control_growth_exponent_max"] = max(g) if g else float("nan")
        out["control_max_rho_over_l"] = max(float(r["max_ratio_straddle"]) for r in ctrl)
        out["control_coefficient_ratio"] = max(float(r["observed_coefficient"]) / float(r["control_coefficient"]) for r in ctrl)
        out["control_mu"] = float(ctrl[0]["mu"])
    tp = [r for r in transversality_rows if not io.flag(r["control"])]
    tc = [r for r in transversality_rows if io.flag(r["control"])]
    out["jump_sign_max"] = max(float(r["max_jump"]) for r in tp)
    out["jump_sign_min"] = min(float(r["min_jump"]) for r in tp)
    out["jump_sign_holds"] = all(io.flag(r["satisfied"]) for r in tp)
    if tc:
        out["control_jump_sign_max"] = max(float(r["max_jump"]) for r in tc)
    for solver in PARAMETER:
        vals = _finite(r["rate"] for r in rates if r["solver"] == solver)
        if vals:
            out[f"rate_{solver}"] = float(np.median(vals))
            out[f"rate_{solver}_min"] = min(vals)
            out[f"rate_{solver}_max"] = max(vals)
        runs = [r for r in solver_rows if r["solver"] == solver and r["status"] != "failed"]
        if runs:
            finest = min(float(r["value"]) for r in runs)
            out[f"finest_error_{solver}"] = max(float(r["sup_error"]) for r in runs if float(r["value"]) == finest)
            # the event ladder's tightest run is the reference itself up to max_step: its error is the floor
    states = list(dict.fromkeys(r["state"] for r in solver_rows))
    out["n_states"] = len(states)
    out["n_solver_runs"] = len(solver_rows)
    out["n_failed_runs"] = sum(1 for r in solver_rows if r["status"] == "failed")
    sigs = " ".join(dict.fromkeys(f"{r['reference_events']} status={r['reference_status']}" for r in solver_rows))
    for kind in ("cross", "stick", "release", "normal_flip"):
        out[f"covers_{kind}"] = f"{kind}=" in sigs
    out["covers_exit"] = "exit_" in sigs
    out["merge_time"] = float(backward["t_merge"])
    out["merge_q_star"] = float(backward["q_star"])
    out["merge_start_distance"] = float(backward["start_distance"])
    out["merge_gap_after"] = float(backward["max_gap_after_merge"])
    # NaN has no TeX rendering: leave such keys out
    return {k: v for k, v in out.items() if not (isinstance(v, float) and math.isnan(v))}


def check_section(sec: Mapping[str, Any]) -> None:
    """Cross-key checks of the (schema-validated) config section ``uniqueness``; ValueError naming the key."""
    dom = sec["rho"]["domain"]
    for key in ("q", "p", "t"):
        lo, hi = dom[key]
        if not lo < hi:
            raise ValueError(f"config uniqueness.rho.domain.{key} must be [min, max] with min < max, got {dom[key]!r}")
    if not dom["p"][0] < 0.0 < dom["p"][1]:
        raise ValueError(f"config uniqueness.rho.domain.p must contain 0 (straddling pairs), got {dom['p']!r}")
    rho_ = sec["rho"]
    if not rho_["r_min"] < rho_["r_max"]:
        raise ValueError(f"config uniqueness.rho.r_min must be < r_max, got {rho_['r_min']!r} >= {rho_['r_max']!r}")
    if not rho_["r_min"] < rho_["r_fit_max"] <= rho_["r_max"]:
        raise ValueError(f"config uniqueness.rho.r_fit_max must lie in (r_min, r_max], got {rho_['r_fit_max']!r}")
    for key, items in (("rho.forcings", rho_["forcings"]), ("solvers.states", sec["solvers"]["states"])):
        names = [s["name"] for s in items]
        if len(set(names)) != len(names):
            raise ValueError(f"config uniqueness.{key} names must be unique, got {names!r}")
