"""The sweeps family's glue: its config section and its numbers.json.

Parses the config section ``sweeps`` (grids over (mu, A/g), the ``scaling`` subsection) into the
``Sweep`` objects of ``nofall.science.sweeps`` and builds the headline numbers the paper quotes from the merged
sweep tables. Running a sweep (shooting at each grid point, chunks, merging) stays in ``nofall.science.sweeps``.
Units: SI; amplitudes [m/s^2], margins [rad], times [s].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from nofall.core import arguments
from nofall.science.sweeps import KINDS, Sweep

#: Most grids in section sweeps, and most sweeps_chunk jobs (one per mu row) they may plan together:
#: the full config has 7 grids and 77 jobs; 50 grids of 200 mu rows would plan 10 000 jobs.
MAX_GRIDS = 20
MAX_CHUNK_JOBS = 1000


def _axis(key: str, spec: Any, lower: float = 0.0) -> tuple[float, ...]:
    """Values of a grid axis {min, max, n} (np.linspace); ValueError naming ``key`` if empty or bad."""
    if not isinstance(spec, Mapping):
        raise ValueError(f"config {key} must be a mapping {{min, max, n}}, got {spec!r}")
    unknown = sorted(set(spec) - {"min", "max", "n"})
    if unknown:
        raise ValueError(f"config {key} has unknown key(s) {unknown}; allowed: min, max, n")
    try:
        lo = arguments.finite(f"{key}.min", spec.get("min"))
        hi = arguments.finite(f"{key}.max", spec.get("max"))
        n = arguments.integer(f"{key}.n", spec.get("n"), minimum=1)
    except ValueError as exc:
        raise ValueError(f"config {exc}") from None
    if lo < lower:
        raise ValueError(f"config {key}.min must be >= {lower}, got {lo!r}")
    if hi < lo:
        raise ValueError(f"config {key} is an empty range: max {hi!r} < min {lo!r}")
    if n == 1 and hi != lo:
        raise ValueError(f"config {key}.n = 1 needs min == max, got min {lo!r}, max {hi!r}")
    if n > 1 and hi == lo:
        raise ValueError(f"config {key} has n = {n} points on the empty interval min = max = {lo!r}")
    return tuple(float(v) for v in np.linspace(lo, hi, n))


def _exact_axis(spec: Mapping[str, Any]) -> tuple[Fraction, ...]:
    """The values of a checked grid axis as exact rationals of its decimal min and max (what the
    floats of ``_axis`` round: 0.6 where linspace gives 0.6000000000000001)."""
    lo, hi, n = Fraction(repr(float(spec["min"]))), Fraction(repr(float(spec["max"]))), int(spec["n"])
    return tuple(lo + (hi - lo) * i / (n - 1) for i in range(n)) if n > 1 else (lo,)


def parse_section(section: Mapping[str, Any], pendulum: Mapping[str, Any] | None = None) -> list[Sweep]:
    """The sweeps of a (schema-validated, default-filled) ``sweeps`` config section.

    Cross-key checks the schema cannot express raise ValueError naming the config key: empty or
    reversed ranges, negative mu or A/g, duplicate names, horizon <= 0, slope <= 0 (a LinearCurve
    with slope <= 0 has sigma(0) >= 0 or sigma(pi) <= 0), multi-harmonic lists of unequal length,
    more than ``MAX_GRIDS`` grids or ``MAX_CHUNK_JOBS`` jobs.
    """
    pendulum = dict(pendulum or {})
    sec = dict(section)
    seed = sec.get("seed", 0)
    common: dict[str, Any] = {}
    for key, check in (("horizon", arguments.positive), ("t0", arguments.finite), ("tol", arguments.positive),
                       ("slope", arguments.positive), ("rtol", arguments.positive), ("atol", arguments.positive)):
        if key in sec:
            try:
                common[key] = check(f"sweeps.{key}", sec[key])
            except ValueError as exc:
                raise ValueError(f"config {exc}") from None
    if "n_grid" in sec:
        try:
            common["n_grid"] = arguments.integer("sweeps.n_grid", sec["n_grid"], minimum=3)
        except ValueError as exc:
            raise ValueError(f"config {exc}") from None
    if "confirm" in sec:
        common["confirm"] = bool(sec["confirm"])
    extra_keys = ("prefer", "rtol", "atol")  # per-grid overrides of the section's values
    grids = sec.get("grids", [])
    if not isinstance(grids, Sequence) or isinstance(grids, str) or len(grids) == 0:
        raise ValueError(f"config sweeps.grids must be a non-empty list of sweeps, got {grids!r}")
    if len(grids) > MAX_GRIDS:
        raise ValueError(f"config sweeps.grids holds {len(grids)} grids, more than the {MAX_GRIDS} allowed "
                         "(nofall.families.sweeps.MAX_GRIDS)")
    out: list[Sweep] = []
    names: set[str] = set()
    for i, grid in enumerate(grids):
        key = f"sweeps.grids[{i}]"
        if not isinstance(grid, Mapping):
            raise ValueError(f"config {key} must be a mapping, got {grid!r}")
        name: Any = grid.get("name")  # Sweep refuses anything but a name string
        if name in names:
            raise ValueError(f"config {key}.name must be unique, got {name!r} twice")
        names.add(name)
        forcing = dict(grid.get("forcing") or {})
        if forcing.get("family") == "random_smooth" and forcing.get("seed") is None:
            forcing["seed"] = int(seed)  # the section's seed unless the grid names its own
        if forcing.get("family") == "multiharmonic":
            w, om = forcing.get("weights", []), forcing.get("omegas", [])
            if len(w) != len(om) or ("phases" in forcing and len(forcing["phases"]) != len(w)):
                raise ValueError(f"config {key}.forcing: weights, omegas (and phases) must have equal lengths, "
                                 f"got {forcing!r}")
        mu = _axis(f"{key}.mu", grid.get("mu"))
        amp = _axis(f"{key}.amp_over_g", grid.get("amp_over_g"))
        try:
            extra = {k: grid[k] for k in extra_keys if k in grid}
            exact = (_exact_axis(grid["mu"]), _exact_axis(grid["amp_over_g"]))
            out.append(Sweep(name=name, forcing=forcing, mu=mu, amp_over_g=amp, exact=exact, l=pendulum.get("l", 1.0),
                             g=pendulum.get("g", 9.81), **{**common, **extra}))
        except ValueError as exc:
            raise ValueError(f"config {key}: {exc}") from None
    jobs = sum(sw.n_chunks for sw in out)
    if jobs > MAX_CHUNK_JOBS:
        raise ValueError(f"config sweeps.grids plans {jobs} sweeps_chunk jobs (one per mu row: "
                         f"{', '.join(f'{sw.name} {sw.n_chunks}' for sw in out)}), more than the {MAX_CHUNK_JOBS} "
                         "allowed (nofall.families.sweeps.MAX_CHUNK_JOBS)")
    return out


def section_for(section: Mapping[str, Any], name: str) -> dict:
    """The config section restricted to grid ``name`` (what one sweep's jobs depend on)."""
    sec = dict(section)
    grids = [g for g in sec.get("grids", []) if g.get("name") == name]
    if len(grids) != 1:
        raise ValueError(f"name must be one grid of sweeps.grids, got {name!r}")
    sec["grids"] = grids
    sec.pop("scaling", None)
    return sec


def get_sweep(section: Mapping[str, Any], pendulum: Mapping[str, Any] | None, name: str) -> Sweep:
    """The parsed sweep ``name`` of a config section."""
    return parse_section(section_for(section, name), pendulum)[0]


def _share(k: int, n: int) -> float:
    return float(k) / n if n else float("nan")


def _fmt_list(values: Iterable[float]) -> str:
    return ", ".join(f"{v:g}" for v in values)


def setup_numbers(sweeps: Sequence[Sweep], *, paper_sweep: str) -> dict[str, Any]:
    """Numbers describing the sweeps' set-up (grid ranges, tolerance, curve, frequencies) for the paper.

    ``paper_sweep`` names the sweep whose phase diagram the paper shows (the workflow's choice): its
    omega is ``phase_omega``, NaN if no harmonic sweep has that name.
    """
    harm = sorted({float(s.forcing["omega"]) for s in sweeps if s.family == "harmonic"})
    paper = [s for s in sweeps if s.name == paper_sweep and s.family == "harmonic"]
    return {
        "mu_max": max(max(s.mu) for s in sweeps),
        "amp_max": max(max(s.amp_over_g) for s in sweeps),
        "tol": max(s.tol for s in sweeps),
        "slope": sweeps[0].slope,
        "n_grid": sweeps[0].n_grid,
        "harmonic_omegas": _fmt_list(harm) if harm else "none",
        "phase_omega": float(paper[0].forcing["omega"]) if paper else float("nan"),
        **_confirm_widths(),
    }


def _confirm_widths() -> dict[str, float]:
    """The margin threshold and the widths a confirmation may widen a bracket to [rad], for the text."""
    from nofall.science.wazewski import CONFIRM_WIDTHS

    if tuple(w for w, _ in _WIDENED) != tuple(CONFIRM_WIDTHS):
        raise RuntimeError(f"sweeps._WIDENED {_WIDENED} must list nofall.science.wazewski.CONFIRM_WIDTHS {CONFIRM_WIDTHS}")
    return {"margin_tol": MARGIN_TOL, **{f"widen_{key}": w for w, key in _WIDENED}}


def headline_numbers(rows: Sequence[Mapping[str, Any]], timing: Sequence[Mapping[str, Any]] = ()) -> dict[str, Any]:
    """The numbers the paper quotes, over the rows of every sweep (keys match [a-z][a-z_]*).

    Proposition 1 predicts a survivor at every point; Proposition 2 predicts min_margin > 0 wherever
    mu A < g. Where mu A >= g the survivor may lie flat (kind "boundary"). "Unstable" survivors are
    those found by a bracket (no surviving interval): in double precision they reach only a finite
    time, ``unstable_max_t_survived``.
    """
    n = len(rows)
    ok = [r for r in rows if r["status"] == "ok"]
    found = [r for r in ok if r["found"]]
    p2 = [r for r in found if r["prop_two"]]
    p2_all = [r for r in rows if r["prop_two"]]
    ge = [r for r in found if not r["prop_two"]]
    ge_all = [r for r in rows if not r["prop_two"]]
    unstable = [r for r in found if math.isfinite(r["bracket_width"])]
    kinds = {k: sum(1 for r in found if r["kind"] == k) for k in KINDS}
    out: dict[str, Any] = {
        "grid_points": n,
        "sweeps": len({r["sweep"] for r in rows}),
        "reached_horizon_share": _share(sum(1 for r in found if r["reached_horizon"]), len(found)),
        "confirmed_share": _share(sum(1 for r in found if r["confirmed"]), len(found)),
        "failed_points": n - len(ok),
        "failed_trajectories": int(sum(int(r["n_failed"]) for r in rows)),
        "prop_two_points": len(p2_all),
        "prop_two_positive_margin_share": _share(sum(1 for r in p2 if r["min_margin"] > 0.0), len(p2_all)),
        "prop_two_min_margin": min((r["min_margin"] for r in p2), default=float("nan")),
        # "positive" in doubles says little (margins of 1e-15 occur): the text quotes the tolerance
        "prop_two_margin_above_tol_share": _share(sum(1 for r in p2 if r["min_margin"] > MARGIN_TOL), len(p2_all)),
        "prop_two_margin_below_tol": sum(1 for r in p2 if not r["min_margin"] > MARGIN_TOL),
        "strong_points": len(ge_all),
        "strong_boundary_share": _share(sum(1 for r in ge if r["kind"] == "boundary"), len(ge_all)),
        "strong_positive_margin_share": _share(sum(1 for r in ge if r["min_margin"] > 0.0), len(ge_all)),
        "strong_margin_above_tol_share": _share(sum(1 for r in ge if r["min_margin"] > MARGIN_TOL), len(ge_all)),
        "strong_margin_below_tol": sum(1 for r in ge if not r["min_margin"] > MARGIN_TOL),
        "unstable_survivors": len(unstable),
        "unstable_max_t_survived": max((r["t_survived"] for r in unstable), default=float("nan")),
        "unstable_min_t_survived": min((r["t_survived"] for r in unstable), default=float("nan")),
        "unreached": sum(1 for r in found if not r["reached_horizon"]),
        "unreached_min_t_survived": min((r["t_survived"] for r in found if not r["reached_horizon"]), default=float("nan")),
        "unreached_max_t_survived": max((r["t_survived"] for r in found if not r["reached_horizon"]), default=float("nan")),
        "unstable_reached_horizon_share": _share(sum(1 for r in unstable if r["reached_horizon"]), len(unstable)),
        # survivors that reached the horizon: there a zero margin means lying flat, not the end of
        # a finite-precision computation that ended in an exit
        "prop_two_reached_positive_margin_share": _share(
            sum(1 for r in p2 if r["reached_horizon"] and r["min_margin"] > 0.0),
            sum(1 for r in p2 if r["reached_horizon"])),
        "strong_reached_positive_margin_share": _share(
            sum(1 for r in ge if r["reached_horizon"] and r["min_margin"] > 0.0),
            sum(1 for r in ge if r["reached_horizon"])),
        "boundary_reached_horizon": sum(1 for r in found if r["kind"] == "boundary" and r["reached_horizon"]),
        "boundary_not_reached": sum(1 for r in found if r["kind"] == "boundary" and not r["reached_horizon"]),
        "unconfirmed": sum(1 for r in found if not r["confirmed"]),
        "interval_survivors": sum(1 for r in found if math.isfinite(r["interval_lo"])),
        "trajectories": int(sum(int(r["n_trajectories"]) for r in rows)),
        "strong_min_margin": min((r["min_margin"] for r in ge), default=float("nan")),
        "horizon": max((r["horizon"] for r in rows), default=float("nan")),
    }
    for k in KINDS:
        out[f"kind_{k}_share"] = _share(kinds[k], len(found))
    out.update(class_numbers(rows))
    eq_region = [r for r in found if r["equilibria_exist"]]
    out["equilibria_region_equilibrium_share"] = _share(sum(1 for r in eq_region if r["kind"] == "equilibrium"),
                                                         len(eq_region))
    if timing:
        walls = [float(t["wall_time"]) for t in timing]
        out["wall_time_total"] = float(sum(walls))
        out["wall_time_per_point"] = float(sum(walls) / len(walls))
    return out


#: Widths [rad] a confirmation may widen a bracket to (nofall.science.wazewski.CONFIRM_WIDTHS), with their keys.
_WIDENED = ((1e-10, "e_ten"), (1e-8, "e_eight"), (1e-6, "e_six"))


#: Margin [rad] above which a survivor counts as off the horizontal (shoot's default boundary_tol).
MARGIN_TOL = 1e-8

#: A floating-point multiplier within this of 1 decides no stability: such orbits are counted apart
#: from the numerically unstable ones (multiplier > 1 + MULTIPLIER_MARGIN).
MULTIPLIER_MARGIN = 1e-3


def class_numbers(rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Counts of each survivor class (overall and per sweep), the periodic orbits, the boundary case
    and the confirmation statistics; every number here can fail to be what the propositions predict.
    """
    from nofall.science.survivors import ALL_TIME, CLASSES

    n = len(rows)
    out: dict[str, Any] = {f"class_{c}": sum(1 for r in rows if r["survivor_class"] == c) for c in CLASSES}
    for name in sorted({r["sweep"] for r in rows}):
        sub = [r for r in rows if r["sweep"] == name]
        out[f"{name}_points"] = len(sub)
        for c in CLASSES:
            out[f"{name}_{c}"] = sum(1 for r in sub if r["survivor_class"] == c)
        for side, keep in (("prop_two", True), ("strong", False)):
            part = [r for r in sub if r["prop_two"] is keep]
            out[f"{name}_{side}_margin_share"] = _share(sum(1 for r in part if r["min_margin"] > MARGIN_TOL), len(part))
    # a same-side run (no Wazewski bracket) is counted apart, never as all-time
    same = [r for r in rows if r["survivor_class"] == "periodic" and r["bracket_kind"] == "same_side"]
    allt = [r for r in rows if r["survivor_class"] in ALL_TIME and r not in same]
    per = [r for r in rows if r["survivor_class"] == "periodic"]
    closed = [r for r in per if r not in same]
    flat_rows = [r for r in rows if r["survivor_class"] == "boundary"]
    out.update({
        "all_time_points": len(allt), "all_time_share": _share(len(allt), n),
        # "count_" keys: a per-sweep key is "<sweep>_<class>" or "<sweep>_points", never "count_..."
        "count_closed_orbit": len(closed), "count_same_side_periodic": len(same),
        "count_lying_flat_unconfirmed": sum(1 for r in flat_rows if not r["confirmed"]),
        "lying_flat_max_min_margin": max((r["min_margin"] for r in flat_rows), default=float("nan")),
        "periodic_max_residual": max((r["period_residual"] for r in per), default=float("nan")),
        "periodic_unstable": sum(1 for r in closed if r["max_multiplier"] > 1.0 + MULTIPLIER_MARGIN),
        "periodic_multiplier_near_one": sum(1 for r in closed if 1.0 < r["max_multiplier"] <= 1.0 + MULTIPLIER_MARGIN),
        "periodic_not_expanding": sum(1 for r in closed if not r["max_multiplier"] > 1.0),
        "multiplier_margin": MULTIPLIER_MARGIN,
        "periodic_max_multiplier": max((r["max_multiplier"] for r in per), default=float("nan")),
    })
    flat = [r for r in rows if r.get("flat_permanent")]
    out.update({
        "flat_permanent_points": len(flat),
        "flat_permanent_boundary": sum(1 for r in flat if r["survivor_class"] == "boundary"),
        "boundary_outside_flat_permanent": sum(1 for r in rows if r["survivor_class"] == "boundary"
                                               and not r.get("flat_permanent")),
        "flat_permanent_margin_share": _share(sum(1 for r in flat if r["min_margin"] > MARGIN_TOL), len(flat)),
    })
    short = [r["t_resolved"] for r in rows if r["status"] == "ok" and not r["reached_horizon"]]
    out["unreached_min_t_resolved"] = min(short, default=float("nan"))
    out["unreached_max_t_resolved"] = max(short, default=float("nan"))
    br = [r for r in rows if r["status"] == "ok" and r["bracket_kind"]]
    opp = [r for r in br if r["bracket_kind"] == "opposite"]
    conf = [r for r in opp if r["confirmed"]]
    out.update({
        "brackets": len(br), "same_side_brackets": len(br) - len(opp),
        "brackets_confirmed": len(conf),
        "brackets_confirmed_unwidened": sum(1 for r in conf if not _widened(r)),
        "brackets_unconfirmed_opposite": len(opp) - len(conf),
        "unconfirmed_same_side": sum(1 for r in br if r["bracket_kind"] == "same_side" and not r["confirmed"]),
    })
    for w, key in _WIDENED:
        out[f"brackets_widened_{key}"] = sum(1 for r in conf if _widened(r) and abs(r["confirm_width"] - w) <= 1e-6 * w)
    return out


def _widened(row: Mapping[str, Any]) -> bool:
    """Whether a confirmed bracket was confirmed only after widening: at a width [rad] above its own.

    A bracket that bisection could not shrink below a widening step (say 1.4e-7 rad) and that the
    reference solver confirms at that width is confirmed at its own width, not widened.
    """
    return bool(row["confirm_width"] > row["bracket_width"] * (1 + 1e-9))


@dataclass(frozen=True)
class ScalingSpec:
    """What ``scaling_rows`` measures: a sweep, tolerances, point counts, the sample's seed."""

    sweep: Sweep
    tols: tuple[float, ...]
    n_points: tuple[int, ...]
    tol_points: int = 4
    seed: int = 0
    repeats: int = 1


def parse_scaling(section: Mapping[str, Any], sweeps: Sequence[Sweep]) -> ScalingSpec:
    """The ``sweeps.scaling`` subsection, checked against the parsed sweeps (ValueError naming the key)."""
    sc = dict(section.get("scaling") or {})
    by_name = {s.name: s for s in sweeps}
    name = sc.get("grid") or sweeps[0].name
    if name not in by_name:
        raise ValueError(f"config sweeps.scaling.grid must name one of the grids {sorted(by_name)}, got {name!r}")
    sw = by_name[name]
    tols = tuple(float(t) for t in sc.get("tols", (1e-3, 1e-6, 1e-9, 1e-12)))
    if any(not (t > 0.0) for t in tols):
        raise ValueError(f"config sweeps.scaling.tols must all be > 0, got {list(tols)}")
    pts = tuple(int(n) for n in sc.get("n_points", (1, 2, 4)))
    if any(n < 1 or n > sw.n_points for n in pts):
        raise ValueError(f"config sweeps.scaling.n_points must lie in [1, {sw.n_points}] (grid {name!r}), got {list(pts)}")
    tol_points = int(sc.get("tol_points", 4))
    if not 1 <= tol_points <= sw.n_points:
        raise ValueError(f"config sweeps.scaling.tol_points must lie in [1, {sw.n_points}] (grid {name!r}), "
                         f"got {tol_points}")
    return ScalingSpec(sw, tols, pts, tol_points, int(section.get("seed", 0)), int(sc.get("repeats", 1)))


# -- the output layout the rules cannot state (workflow/rules/sweeps.smk); paths relative to the run's
# working directory, ``directory`` the family's results folder (``<results_dir>/sweeps``)
#: The sweep whose phase diagram the paper shows: paper/sections/sweeps.tex includes
#: ``figures/phase_<PAPER_SWEEP>.pdf`` and quotes that sweep's omega as ``phase_omega``.
PAPER_SWEEP = "harmonic_w1"


def chunk_paths(sweep: Sweep, directory: str, timing: bool = False) -> list[str]:
    """Chunk tables of ``sweep`` under ``directory``, one per mu row, in row order."""
    suffix = "_timing.csv" if timing else ".csv"
    return [f"{directory}/chunks/{sweep.name}/mu{i}{suffix}" for i in range(sweep.n_chunks)]
