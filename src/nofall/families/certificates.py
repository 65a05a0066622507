"""The ``certificates`` result family: the config checks, each configured proof attempted, its record.

A case's record (results/certificates/<name>.json) is the certificate itself when the proof succeeds
(for a case of kind ``branch``, the ``BranchCertificate`` of ``nofall.rigorous.certify_branch``: box
certificates over a parameter interval, with the gaps where no box was proved),
and ``{"kind": "failed", "reason": ..., "stage": ...}`` when it does not (check_certificate rejects such
a record); ``stage`` says whether the float pre-step or the arb proof refused it. A case of kind
``enclosure`` (a negative control, ``nofall.rigorous.controls``) writes its events when the enclosure
succeeds: no certificate, nothing to re-check.
Wall times are returned separately, for the *_timing.csv tables only. The workflow runs
``check_section`` before the DAG is built, at every Snakemake start: ball arithmetic (flint) and the
proofs (``nofall.rigorous``, with scipy) are imported inside the functions that use them, not here.
"""

from __future__ import annotations

import json
import math
import re
import time
from dataclasses import asdict
from decimal import Decimal
from pathlib import Path
from typing import Any, Mapping, Sequence

from nofall.core.forcing import Forcing
from nofall.core.friction import Friction
from nofall.core.io import write_json
from nofall.core.model import Pendulum

#: What a case may attempt (``certificates.cases[i].kind``).
KINDS = ("periodic", "symmetric", "equilibria", "enclosure", "branch")
#: Names of the family's own files in results/certificates/ (a case may not take them).
RESERVED = ("summary", "check_timing", "numbers", "atlas")


def check_section(sec: Mapping[str, Any]) -> None:
    """Cross-key checks the schema cannot express: unique case names, a law's mu_s equal to mu, t1 > t0
    of an enclosure, ``shift`` on a periodic case only, a branch's interval (``check_branch_case``).
    ValueError naming the key."""
    names = [c["name"] for c in sec.get("cases", [])]
    for i, c in enumerate(sec.get("cases", [])):
        if "law" in c and (c["law"]["mu_s"] != c["mu"] or c["kind"] != "periodic"):
            raise ValueError(f"certificates.cases[{i}].law needs kind periodic and mu_s equal to mu = {c['mu']!r}, "
                             f"got kind {c['kind']!r}, mu_s = {c['law']['mu_s']!r}")
    for i, n in enumerate(names):
        if n in RESERVED:
            raise ValueError(f"certificates.cases[{i}].name must not be one of {RESERVED}, got {n!r}")
        if names.index(n) != i:
            raise ValueError(f"certificates.cases[{i}].name must be unique, got {n!r} twice")
    for i, c in enumerate(sec.get("cases", [])):
        if c["kind"] == "enclosure" and not c["t1"] > c.get("t0", 0.0):
            raise ValueError(f"certificates.cases[{i}].t1 must be > t0 = {c.get('t0', 0.0)!r}, got {c['t1']!r}")
        if "shift" in c and c["kind"] != "periodic":
            raise ValueError(f"certificates.cases[{i}].shift applies to kind periodic only, got kind {c['kind']!r}")
        if c["kind"] == "branch":
            check_branch_case(c, f"certificates.cases[{i}]")


#: What a branch case may box (``nofall.rigorous.boxes.BOX_KEYS``, not imported: it loads flint).
BRANCH_PARAMS = ("mu", "amplitude")
#: Defaults of a branch case's box widths (``certify_branch``'s): decimal strings.
BRANCH_DEFAULTS = {"width": "0.0001", "min_width": "0.00001"}
_PLAIN_DECIMAL = re.compile(r"[0-9]+(\.[0-9]+)?\Z")


def _branch_decimal(c: Mapping[str, Any], key: str, where: str) -> Decimal:
    s = c.get(key, BRANCH_DEFAULTS.get(key))
    if not isinstance(s, str) or not _PLAIN_DECIMAL.match(s):
        raise ValueError(f"{where}.{key} must be a decimal string such as \"0.499\", got {s!r}")
    return Decimal(s)


def check_branch_case(c: Mapping[str, Any], where: str) -> None:
    """A branch case: ``param`` one of BRANCH_PARAMS (``amplitude`` of a harmonic forcing), ``lo`` < ``hi``
    and ``min_width`` <= ``width`` positive decimal strings, the model's own value of ``param`` (the
    decimal of its double, as the proof reads it) inside [lo, hi]. ValueError naming the key."""
    param = c.get("param")
    if param not in BRANCH_PARAMS:
        raise ValueError(f"{where}.param must be one of {list(BRANCH_PARAMS)}, got {param!r}")
    if param == "amplitude" and c["forcing"].get("family") != "harmonic":
        raise ValueError(f"{where}.param amplitude needs a harmonic forcing, got family {c['forcing'].get('family')!r}")
    lo, hi = _branch_decimal(c, "lo", where), _branch_decimal(c, "hi", where)
    if not lo < hi:
        raise ValueError(f"{where}.hi must be > lo = {c['lo']!r}, got {c['hi']!r}")
    width, min_width = _branch_decimal(c, "width", where), _branch_decimal(c, "min_width", where)
    if not 0 < min_width <= width:
        raise ValueError(f"{where}.min_width must be > 0 and <= width = {str(width)!r}, got {str(min_width)!r}")
    own = Decimal(repr(float(c["mu"] if param == "mu" else c["forcing"]["amplitude"])))
    if not lo <= own <= hi:
        raise ValueError(f"{where}.lo and {where}.hi must hold the model's {param} = {own}, got [{c['lo']}, {c['hi']}]")


#: Defaults of ``certificates.atlas`` (also the schema's): J radii of a stick-slip proof, box radii of
#: a slip proof and the J radii tried after ``radii`` fail [rad], smallest first; the CPU budget of one
#: point [s]; the sweep the figure draws.
ATLAS_DEFAULTS: dict[str, Any] = {"radii": [1e-9, 1e-7, 1e-5], "slip_radii": [1e-10, 1e-8], "fine_radii": [1e-11],
                                  "budget": 10.0, "figure_sweep": "harmonic_w3"}


def atlas_section(sec: Mapping[str, Any], sweeps: Mapping[str, Any]) -> dict[str, Any]:
    """``certificates.atlas`` with defaults, checked against the configured sweeps (name -> Sweep):
    ``sweeps`` (default: all) must name sweeps, ``figure_sweep`` a harmonic one of them. ValueError naming the key."""
    a = {**ATLAS_DEFAULTS, "sweeps": list(sweeps), **dict(sec.get("atlas") or {})}
    for i, name in enumerate(a["sweeps"]):
        if name not in sweeps:
            raise ValueError(f"certificates.atlas.sweeps[{i}] must name a grid of sweeps.grids {sorted(sweeps)}, got {name!r}")
    fig = a["figure_sweep"]
    if fig not in a["sweeps"] or sweeps[fig].family != "harmonic":
        harmonic = sorted(n for n in a["sweeps"] if sweeps[n].family == "harmonic")
        raise ValueError(f"certificates.atlas.figure_sweep must name a harmonic sweep of the atlas {harmonic}, got {fig!r}")
    for key in ("radii", "slip_radii", "fine_radii"):
        r = a[key]
        if (not r and key != "fine_radii") or any(not (0.0 < float(x) < 1e-3) for x in r) or list(r) != sorted(r):
            raise ValueError(f"certificates.atlas.{key} must be increasing radii in (0, 1e-3) [rad], got {r!r}")
    if not float(a["budget"]) > 0.0:
        raise ValueError(f"certificates.atlas.budget must be > 0 CPU seconds, got {a['budget']!r}")
    return a


def atlas_paths(sweeps: Mapping[str, Any], names: Sequence[str], directory: str) -> list[str]:
    """Atlas chunk tables under ``directory``, one per mu row of each sweep in ``names``, in order."""
    return [f"{directory}/chunks/{n}/mu{i}.csv" for n in names for i in range(sweeps[n].n_chunks)]


def atlas_numbers(rows: Sequence[Mapping[str, Any]], atlas: Mapping[str, Any]) -> dict[str, Any]:
    """numbers.json entries of the atlas: its counts (``nofall.science.atlas.numbers``) and the radii and
    budget they were attempted with (``atlas_section``)."""
    from nofall.science.atlas import numbers

    fine = [float(r) for r in atlas.get("fine_radii", ())]
    out = {**numbers(rows), "atlas_radius_first": float(atlas["radii"][0]), "atlas_radius_last": float(atlas["radii"][-1]),
           "atlas_slip_radius_first": float(atlas["slip_radii"][0]),
           "atlas_slip_radius_last": float(atlas["slip_radii"][-1]), "atlas_budget": float(atlas["budget"]),
           "atlas_sweeps": len(atlas["sweeps"]), "atlas_n_fine_radii": len(fine),
           # certified at a fine radius: uniqueness is stated in that thinner J only
           "atlas_certified_fine": sum(1 for r in rows if r["certified"] and r["radius"] in fine)}
    if fine:
        out["atlas_fine_radius_first"], out["atlas_fine_radius_last"] = fine[0], fine[-1]
    return out



def run_case(case: Mapping[str, Any], pendulum: Mapping[str, Any], prec: int, radius: float) -> tuple[dict, float]:
    """Attempt one proof: (record to write, wall seconds). Never raises CertificationFailed; a failed
    record names the ``stage`` that refused it (``nofall.rigorous.controls.stage``)."""
    from nofall.rigorous.balls import CertificationFailed
    from nofall.rigorous.controls import stage

    law = {"friction": Friction.stribeck(**case["law"])} if "law" in case else {"mu": case["mu"]}
    pend = Pendulum(l=pendulum["l"], g=pendulum["g"], **law)
    f = Forcing.from_dict(dict(case["forcing"]))
    t_start = time.perf_counter()
    try:
        rec = _attempt(case, pend, f, prec, radius)
    except CertificationFailed as exc:
        rec = {"kind": "failed", "attempted": case["kind"], "name": case["name"], "reason": exc.reason,
               "stage": stage(exc.reason)}
    return rec, time.perf_counter() - t_start


def _attempt(case: Mapping[str, Any], pend: Pendulum, f: Forcing, prec: int, radius: float) -> dict:
    from nofall.rigorous.branch import certify_branch
    from nofall.rigorous.controls import enclosure_control, periodic_control
    from nofall.rigorous.equilibria import certify_equilibria
    from nofall.rigorous.reversible import certify_symmetric

    if case["kind"] == "branch":
        widths = {k: case.get(k, v) for k, v in BRANCH_DEFAULTS.items()}
        return certify_branch(pend, f, case["param"], case["lo"], case["hi"], case["q0"], case["t0"],
                              period=case.get("period", 1), prec=prec, **widths).as_dict()
    if case["kind"] == "equilibria":
        rec = certify_equilibria(pend, f, prec=prec)
        rec.pop("_seconds")
        return rec
    if case["kind"] == "symmetric":
        return asdict(certify_symmetric(pend, f, p0=case["p0"], radius=radius, prec=prec))
    if case["kind"] == "enclosure":
        enc = enclosure_control(pend, f, case["q0"], case["p0"], case["t0"], case["t1"], prec=prec)
        return {"kind": "enclosure", "name": case["name"], "mode_end": enc.mode_end, "status": enc.status,
                "events": [k for k, *_ in enc.events]}
    if case["kind"] != "periodic":
        raise ValueError(f"certificates case {case['name']!r}: kind must be one of {KINDS}, got {case['kind']!r}")
    # periodic: the float fixed point, then the proof on J (shifted beside it for a negative control)
    return asdict(periodic_control(pend, f, case["q0"], case["t0"], case.get("period", 1), radius,
                                   case.get("shift", 0.0), prec, p0=case.get("p0", 0.0)))


def write_record(rec: Mapping[str, Any], path: str | Path) -> None:
    write_json(path, dict(rec))


def _radius(s: str) -> float:
    from flint import arb

    return float(arb(s).rad())


def summary_row(name: str, rec: Mapping[str, Any], path: str | Path) -> dict:
    """One row of summary.csv: what was proved (re-checked from the file) or why not."""
    from flint import arb

    from nofall.rigorous.balls import CertificationFailed
    from nofall.rigorous.certify import check_certificate

    row = {"name": name, "kind": rec.get("attempted", rec["kind"]), "proved": rec["kind"] != "failed",
           "rechecked": False, "reason": rec.get("reason", ""), "stage": rec.get("stage", ""),
           "outcome": f"refused ({rec['reason']})" if rec["kind"] == "failed" else "proved", "q_lo": "", "q_hi": "", "j_radius": math.nan,
           "n_events": 0, "max_event_t_radius": math.nan, "r_lo_minus_j_lo": math.nan, "r_hi_minus_j_hi": math.nan}
    if not row["proved"] or rec["kind"] == "enclosure":  # an enclosure writes no certificate to re-check
        return row
    try:
        row["rechecked"] = check_certificate(path)
    except CertificationFailed as exc:
        row["reason"] = f"re-check failed: {exc.reason}"
    if rec["kind"] == "equilibria":
        row["q_lo"], row["q_hi"] = rec["interval"]
        return row
    if rec["kind"] == "branch":
        return {**row, **_branch_row(rec, row["reason"])}
    rm = rec["return_map"]
    sym = rec["kind"] == "symmetric"
    d_lo = arb(rm["G_lo"]) if sym else arb(rm["R_lo"]) - arb(rm["J_lo"])
    d_hi = arb(rm["G_hi"]) if sym else arb(rm["R_hi"]) - arb(rm["J_hi"])
    row.update(q_lo=rec["q_bounds"][0], q_hi=rec["q_bounds"][1], j_radius=_radius(rec["p0" if sym else "q0"]),
               n_events=len(rec["events"]), max_event_t_radius=max((_radius(e["t"]) for e in rec["events"]), default=0.0),
               r_lo_minus_j_lo=float(d_lo.mid()), r_hi_minus_j_hi=float(d_hi.mid()))
    return row


def _branch_row(rec: Mapping[str, Any], reason: str) -> dict:
    """summary.csv fields of a branch: proved when some box is; the hull of the boxes' q bounds [rad],
    the largest J radius [rad], event count and event-time radius [s] over the boxes; the gaps' reasons."""
    boxes = rec["boxes"]
    out: dict[str, Any] = {"proved": bool(rec["covered"])}
    if rec["gaps"]:
        gaps = "; ".join(f"[{a}, {b}]: {why}" for a, b, why in rec["gaps"])
        out["reason"] = f"{reason}; gaps {gaps}" if reason else f"gaps {gaps}"
    if not boxes:
        out["outcome"] = "refused (no box proved)"
        return out
    out.update(q_lo=min((c["q_bounds"][0] for c in boxes), key=Decimal),
               q_hi=max((c["q_bounds"][1] for c in boxes), key=Decimal),
               j_radius=max(_radius(c["q0"]) for c in boxes), n_events=max(len(c["events"]) for c in boxes),
               max_event_t_radius=max((_radius(e["t"]) for c in boxes for e in c["events"]), default=0.0))
    return out


def branch_numbers(n: str, rec: Mapping[str, Any], case: Mapping[str, Any]) -> dict:
    """numbers.json entries of a proved branch ``n``: the configured interval and box width (decimal
    strings), the covered intervals (count, lo of the first, hi of the last, total length), boxes and
    gaps counted, the multiplier range (decimal bounds of every box's ball) and 0/1 flags: every box
    unique in its J, every box's ball > 1 or every one < -1 (instability proved on all covered values)."""
    covered, mult, boxes = rec["covered"], rec["multiplier_range"], rec["boxes"]
    out: dict[str, Any] = {f"{n}_param": rec["param"], f"{n}_lo": rec["lo"], f"{n}_hi": rec["hi"],
                           f"{n}_t0": repr(float(case["t0"])), f"{n}_box_width": case.get("width", BRANCH_DEFAULTS["width"]),
                           f"{n}_min_box_width": case.get("min_width", BRANCH_DEFAULTS["min_width"]),
                           f"{n}_n_covered": len(covered), f"{n}_n_boxes": len(boxes), f"{n}_n_gaps": len(rec["gaps"])}
    if not covered:
        return out
    length = sum((Decimal(b) - Decimal(a) for a, b in covered), Decimal(0))
    out.update({f"{n}_covered_lo": covered[0][0], f"{n}_covered_hi": covered[-1][1],
                f"{n}_covered_length": format(length.normalize(), "f"),
                f"{n}_multiplier_lo": mult[0], f"{n}_multiplier_hi": mult[1],
                f"{n}_uniqueness_proved": int(all(bool(c["unique"]) for c in boxes)),
                f"{n}_instability_proved": int(Decimal(mult[0]) > 1 or Decimal(mult[1]) < -1)})
    return out


def headline_numbers(rows: Sequence[Mapping[str, Any]], records: Mapping[str, Mapping[str, Any]],
                     cases: Sequence[Mapping[str, Any]], prec: int, order: int, pendulum: Mapping[str, Any]) -> dict:
    """numbers.json of the family: counts, and per proved case the bounds, radii and parameters."""
    from flint import arb

    from nofall.rigorous.balls import outward_decimal

    out: dict[str, Any] = {"l": repr(float(pendulum["l"])), "g": repr(float(pendulum["g"])), "n_cases": len(rows), "n_proved": sum(bool(r["proved"] and r["rechecked"]) for r in rows),
                           "n_failed": sum(not r["proved"] for r in rows), "precision_bits": prec, "taylor_order": order}
    by_name = {c["name"]: c for c in cases}
    controls = [r for r in rows if by_name[r["name"]].get("negative_control", False)]
    out.update(n_controls=len(controls), n_controls_proved=sum(bool(r["proved"]) for r in controls),
               n_controls_refused_float=sum(r["stage"] == "float pre-step" for r in controls),
               n_controls_refused_proof=sum(r["stage"] == "arb proof" for r in controls))
    for r in rows:
        n, c = r["name"], by_name[r["name"]]
        out[f"{n}_proved"] = bool(r["proved"] and r["rechecked"])
        out[f"{n}_mu"] = float(c["mu"])
        out.update({f"{n}_{k}": float(v) for k, v in c.get("law", {}).items() if k != "mu_s"})
        for k, v in c["forcing"].items():
            if k != "family" and isinstance(v, (int, float)):
                out[f"{n}_{k}"] = float(v)
        if "q0" in c:
            out[f"{n}_q0"] = float(c["q0"])
        if records[n]["kind"] == "branch":  # 0/1 for the paper's \nfifzero: some box proved and re-checked
            out.update(branch_numbers(n, records[n], c), **{f"{n}_branch_proved": int(out[f"{n}_proved"])})
        if not r["proved"]:  # the last clause of the reason (the whole one is in summary.csv)
            out[f"{n}_reason"] = r["reason"].rsplit(": ", 1)[-1]
            continue
        out[f"{n}_q_lo"], out[f"{n}_q_hi"] = r["q_lo"], r["q_hi"]
        if r["kind"] == "symmetric":
            rec = records[n]
            out.update({f"{n}_p_mid": f"{float(arb(rec['p0']).mid()):.10f}", f"{n}_p_radius": r["j_radius"],
                        f"{n}_n_events": r["n_events"], f"{n}_g_lo": r["r_lo_minus_j_lo"], f"{n}_g_hi": r["r_hi_minus_j_hi"]})
        if r["kind"] == "periodic":
            rec = records[n]
            out.update({f"{n}_t0": repr(float(c["t0"])), f"{n}_j_mid": f"{float(arb(rec['q0']).mid()):.10f}",
                        f"{n}_j_radius": r["j_radius"], f"{n}_period_multiple": int(rec["period_multiple"]),
                        f"{n}_n_events": r["n_events"], f"{n}_max_event_t_radius": r["max_event_t_radius"],
                        f"{n}_r_lo_minus_j_lo": r["r_lo_minus_j_lo"], f"{n}_r_hi_minus_j_hi": r["r_hi_minus_j_hi"],
                        f"{n}_secant_slope": (r["r_hi_minus_j_hi"] - r["r_lo_minus_j_lo"]) / (2 * r["j_radius"]) + 1.0})
            # the proved ball R'(K) (R'(J) when Krawczyk's test fails) and Krawczyk's verdict, as the theorems state them
            ball = arb(rec["multiplier"])
            out.update({f"{n}_unique": bool(rec["unique"]), f"{n}_multiplier_lo": outward_decimal(ball, False),
                        f"{n}_multiplier_hi": outward_decimal(ball, True),
                        # 0 or 1, so that the paper's \nfifzero can state each claim only when it is proved
                        f"{n}_uniqueness_proved": int(bool(rec["unique"])),
                        f"{n}_instability_proved": int(bool(ball > 1 or ball < -1))})
    return out


def read_record(path: str | Path) -> dict:
    return json.loads(Path(path).read_text())
