"""The continuity family's glue: its config section, its exit-map tables and its numbers.json.

Checks the config section ``continuity`` beyond its schema, shapes exit maps and jumps into table
rows and builds the headline numbers the paper quotes. The eps(delta) runs, the slopes and the
exit-map scan stay in ``nofall.science.continuity``. q [rad], p [rad/s], t [s]; s the curve parameter.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

from nofall.science.continuity import Jump, perturbed_start


def exit_map_rows(em) -> dict[str, np.ndarray]:
    """The exit map as table columns: s, q0, p0, status, side, exit_time."""
    return {"s": em.s, "q0": em.q0, "p0": em.p0, "status": em.status, "side": em.side.astype(int),
            "exit_time": em.exit_time}


def jump_rows(jumps: Sequence[Jump]) -> list[dict[str, Any]]:
    """Jumps as table rows (s = midpoint of the final bracket)."""
    return [{"s": j.s, "s_lo": j.s_lo, "s_hi": j.s_hi, "width": j.s_hi - j.s_lo, "kind": j.kind,
             "side_lo": j.side_lo, "side_hi": j.side_hi, "exit_time_lo": j.t_lo, "exit_time_hi": j.t_hi}
            for j in jumps]


def exit_summary(em, jumps: Sequence[Jump], info: Mapping[str, Any]) -> dict[str, Any]:
    """Counts of one exit map: starts by status, jumps by kind, and the scan's info."""
    st = np.asarray(em.status)
    kinds = [j.kind for j in jumps]
    return {
        "n_grid": int(st.size), "n_exit_left": int(np.sum(st == "exit_left")),
        "n_exit_right": int(np.sum(st == "exit_right")), "n_survived": int(np.sum(st == "survived")),
        "n_failed": int(np.sum(st == "failed")), "n_jumps": len(jumps),
        "n_side_change": kinds.count("side_change"), "n_survivor": kinds.count("survivor"),
        "n_tangency": kinds.count("tangency"),
        "max_bracket_width": max((j.s_hi - j.s_lo for j in jumps), default=float("nan")),
        **{k: info[k] for k in ("n_candidates", "n_rejected", "max_continuous_step", "grid_step")},
    }


def setup_numbers(section: Mapping[str, Any]) -> dict[str, Any]:
    """Numbers of the configured method the text prints (keys [a-z_]+): ``exit_jump_tol`` [s], the
    exit-time difference between grid neighbours above which an interval is bisected as a jump candidate."""
    tol = float(section["exit_map"]["jump_tol"])
    if not (math.isfinite(tol) and tol > 0.0):
        raise ValueError(f"continuity.exit_map.jump_tol must be a positive number of seconds, got {tol!r}")
    return {"exit_jump_tol": tol}


_DIR_KEY = {"q0": "q", "p0": "p", "t0": "t", "-q0": "qminus", "-p0": "pminus", "-t0": "tminus"}


def headline_numbers(
    eps_rows: Sequence[Mapping[str, Any]], slope_rows: Sequence[Mapping[str, Any]],
    exit_rows: Sequence[Mapping[str, Any]], jump_rows_: Sequence[Mapping[str, Any]],
) -> dict[str, Any]:
    """The paper's numbers of the family (keys [a-z_]+): fitted eps(delta) slopes, amplification, jumps.

    ``slope_<state>_<q|p|t>`` is added for every state whose name is made of [a-z_] only.
    """
    import re

    slopes = [float(r["slope"]) for r in slope_rows if math.isfinite(float(r["slope"]))]
    out: dict[str, Any] = {
        "slope_median": float(np.median(slopes)) if slopes else float("nan"),
        "slope_min": min(slopes) if slopes else float("nan"),
        "slope_max": max(slopes) if slopes else float("nan"),
        "n_slopes": len(slopes),
        "n_absorbed": sum(1 for r in slope_rows if not math.isfinite(float(r["slope"]))),
    }
    for r in slope_rows:
        if re.fullmatch(r"[a-z_]+", str(r["state"])):
            out[f"slope_{r['state']}_{_DIR_KEY[str(r['direction'])]}"] = float(r["slope"])
    ok = [r for r in eps_rows if r["status"] != "failed" and math.isfinite(float(r["eps"]))]
    dmin = min(float(r["delta"]) for r in eps_rows)
    out["max_amplification"] = max(float(r["ratio"]) for r in ok)
    out["max_final_ratio_small"] = max(float(r["final_ratio"]) for r in ok if float(r["delta"]) == dmin)
    out["min_final_ratio_small"] = min(float(r["final_ratio"]) for r in ok if float(r["delta"]) == dmin)
    out["smallest_delta"] = dmin
    out["eps_at_smallest_delta"] = max(float(r["eps"]) for r in ok if float(r["delta"]) == dmin)
    out["n_eps_runs"] = len(eps_rows)
    out["n_eps_failed"] = sum(1 for r in eps_rows if r["status"] == "failed")
    et = [float(r["exit_time_diff"]) / float(r["delta"]) for r in ok if math.isfinite(float(r["exit_time_diff"]))]
    out["max_exit_time_ratio"] = max(et) if et else float("nan")
    out["n_exit_cases"] = len(exit_rows)
    for key in ("n_jumps", "n_side_change", "n_survivor", "n_tangency", "n_survived", "n_failed", "n_grid"):
        out[f"exit_{key[2:]}" if key.startswith("n_") else key] = int(sum(int(r[key]) for r in exit_rows))
    out["exit_max_continuous_step"] = max(float(r["max_continuous_step"]) for r in exit_rows)
    widths = [float(r["width"]) for r in jump_rows_]
    out["exit_max_bracket_width"] = max(widths) if widths else float("nan")
    # NaN has no TeX rendering (a slope of eps = 0, absorbed by a stick, is counted in n_absorbed)
    return {k: v for k, v in out.items() if not (isinstance(v, float) and math.isnan(v))}


def check_section(sec: Mapping[str, Any]) -> None:
    """Cross-key checks of the (schema-validated) config section ``continuity``; ValueError naming the key."""
    ed = sec["eps_delta"]
    for st in ed["states"]:
        if not st["t1"] > st["t0"]:
            raise ValueError(f"config continuity.eps_delta.states[{st['name']}].t1 must be > t0, "
                             f"got t1={st['t1']!r}, t0={st['t0']!r}")
        for direction in (x for x in st.get("directions") or ed["directions"] if x.endswith("q0")):
            for d in ed["deltas"]:
                if not 0.0 <= perturbed_start(st["q0"], st["p0"], st["t0"], direction, d)[0] <= math.pi:
                    raise ValueError(f"config continuity.eps_delta.deltas: {d!r} moves q0 of {st['name']} "
                                     f"({direction}) out of [0, pi]")
    if not any(d <= ed["fit_max_delta"] for d in ed["deltas"]):
        raise ValueError(f"config continuity.eps_delta.fit_max_delta must be >= some delta, got {ed['fit_max_delta']!r}")
    for key, items in (("eps_delta.states", ed["states"]), ("exit_map.cases", sec["exit_map"]["cases"])):
        names = [c["name"] for c in items]
        if len(set(names)) != len(names):
            raise ValueError(f"config continuity.{key} names must be unique, got {names!r}")
