"""The proved atlas: a certificate attempt at every sweep point whose survivor is a numerically closed
periodic orbit.

A sweep row of class ``periodic`` carries the float orbit found from its survivor (``orbit_q0``,
``orbit_p0`` at ``orbit_t0``, period ``orbit_period``; ``nofall.science.sweeps.ORBIT_COLUMNS``). A
stick-slip orbit is attempted with ``nofall.rigorous.certify.certify_periodic`` from the middle of a
stick episode (the orbit point itself if p = 0 there, else the middle of the longest stick of the float
run from it), a slip-only orbit with ``nofall.rigorous.slip.certify_slip``, each at the radii of J (or
of the box Q x P) in turn, smallest first (a stick-slip orbit then at the fine radii), within a CPU
budget per point.
A certified row proves, for exactly the decimals of the grid point's parameters (mu, and the forcing
with A = (A/g) g as a double), a periodic solution with q in [q_lo, q_hi] for all t; every other
``periodic`` row stays a numerically closed orbit, with the reason the proof failed.
Units: SI; q [rad], p [rad/s], t [s]; CPU times [s] (``time.process_time``) go to timing rows only.
"""

from __future__ import annotations

import math
import signal
import threading
import time
from dataclasses import asdict
from typing import Any, Iterable, Mapping, Sequence

from nofall.core import arguments
from nofall.science.sweeps import ORBIT_COLUMNS, Sweep

#: Columns of an atlas table (joined to the sweep table on sweep, i_mu, i_amp) and their types.
COLUMNS: dict[str, type] = {
    "sweep": str, "i_mu": int, "i_amp": int,
    "mu": float, "amp_over_g": float,
    "survivor_class": str,
    "same_side": bool,        # the sweep's survivor came from a same-side run (no Wazewski bracket)
    "attempted": bool,        # survivor_class is "periodic": a proof was tried
    "certified": bool,
    "cert_reason": str,       # "certified", the reason the proof failed, or "not periodic"
    "orbit_kind": str,        # "stick_slip" (mu > 0 and the float orbit sticks) or "slip"; "" when not attempted
    "radius": float,          # [rad] radius of J (or of the box) of the certificate or of the last attempt
    "multiplier": str,        # ball of R'(q*) (stick-slip) or the largest eigenvalue ball (slip); "" if none
    "unique": bool,           # the fixed point is proved unique in J (Krawczyk)
    "unstable": bool,         # a multiplier ball lies outside [-1, 1]: the orbit is proved unstable
    "q_lo": str,              # the statement's proved bounds on q over a period (decimals); "" if none
    "q_hi": str,
}
TIMING_COLUMNS = ("sweep", "i_mu", "i_amp", "cpu_time")
NOT_PERIODIC = "not periodic"
CERTIFIED = "certified"


class BudgetExceeded(BaseException):
    """The CPU budget of one attempt ran out (a BaseException: no ``except Exception`` of a proof step
    may take it for that step's own failure)."""


class _cpu_budget:
    """Raise BudgetExceeded in the main thread once this process has used ``seconds`` of CPU time
    inside the block (SIGPROF); elsewhere, or for None, no limit."""

    def __init__(self, seconds: float | None):
        self.seconds = seconds
        self.armed = seconds is not None and threading.current_thread() is threading.main_thread()

    def _fire(self, signum: int, frame: Any) -> None:
        raise BudgetExceeded(f"CPU budget of {self.seconds:g} s exceeded")

    def __enter__(self) -> "_cpu_budget":
        if self.armed:
            self.old = signal.signal(signal.SIGPROF, self._fire)
            signal.setitimer(signal.ITIMER_PROF, float(self.seconds))  # type: ignore[arg-type]
        return self

    def __exit__(self, *exc: Any) -> None:
        if self.armed:
            signal.setitimer(signal.ITIMER_PROF, 0.0)
            signal.signal(signal.SIGPROF, self.old)


def _base_row(row: Mapping[str, Any]) -> dict[str, Any]:
    return {"sweep": row["sweep"], "i_mu": int(row["i_mu"]), "i_amp": int(row["i_amp"]), "mu": float(row["mu"]),
            "amp_over_g": float(row["amp_over_g"]), "survivor_class": row["survivor_class"],
            "same_side": row["survivor_class"] == "periodic" and row["bracket_kind"] == "same_side",
            "attempted": False, "certified": False, "cert_reason": NOT_PERIODIC, "orbit_kind": "",
            "radius": math.nan, "multiplier": "", "unique": False, "unstable": False, "q_lo": "", "q_hi": ""}


def _multiplier_fields(rec: Mapping[str, Any]) -> dict[str, Any]:
    """The multiplier ball (the largest in magnitude of a slip box), uniqueness and proved instability."""
    from flint import arb

    balls = [rec["multiplier"]] if rec["kind"] == "periodic" else list(rec["multipliers"])
    parsed = []
    for s in balls:
        try:
            parsed.append((s, arb(s)))
        except (ValueError, TypeError):
            continue  # a complex pair is written as text the real balls do not parse: no instability claim
    if not parsed:
        return {"multiplier": "", "unique": bool(rec["unique"]), "unstable": False}
    s, b = max(parsed, key=lambda x: float(abs(x[1]).mid()))
    return {"multiplier": s, "unique": bool(rec["unique"]), "unstable": bool(any(abs(x).lower() > 1 for _, x in parsed))}


def _period_multiple(sweep: Sweep, row: Mapping[str, Any]) -> int:
    """The orbit's period as a whole number of forcing periods (CertificationFailed if it is none)."""
    from nofall.rigorous.balls import CertificationFailed

    f = sweep.forcing_at(float(row["amp_over_g"]))
    try:
        base = float(f.period())
    except (ValueError, AttributeError):
        raise CertificationFailed(f"not certifiable: the {f.family} law of amplitude {f.bound()!r} has no period") from None
    n = round(float(row["orbit_period"]) / base)
    if n < 1 or not math.isclose(n * base, float(row["orbit_period"]), rel_tol=1e-9):
        raise CertificationFailed(f"orbit period {row['orbit_period']!r} s is not a multiple of the forcing period {base!r} s")
    return n


def _prove(sweep: Sweep, row: Mapping[str, Any], radius: float, prec: int,
           start: tuple[float, float] | None) -> dict[str, Any]:
    """One proof at one radius: the certificate as a dict (CertificationFailed or ValueError if none);
    the stick–slip proof from ``start`` (q [rad], t [s]) if given, else the slip-only proof."""
    from nofall.rigorous.certify import certify_periodic
    from nofall.rigorous.slip import certify_slip

    pend, f = sweep.pendulum(int(row["i_mu"])), sweep.forcing_at(float(row["amp_over_g"]))
    q, p, t = float(row["orbit_q0"]), float(row["orbit_p0"]), float(row["orbit_t0"])
    n = _period_multiple(sweep, row)
    if start is not None:
        return asdict(certify_periodic(pend, f, start[0], t0=start[1], period=n, radius=radius, prec=prec))
    return asdict(certify_slip(pend, f, q, p, t0=t, period=n, radius=radius, prec=prec))


def _stick_slip_start(sweep: Sweep, row: Mapping[str, Any]) -> tuple[float, float] | None:
    """(q [rad], t [s]) where the stick–slip proof starts, or None for a slip-only orbit (mu = 0, or the
    float orbit does not stick). A point with p = 0 and mu > 0 is the middle of a stick episode and is
    taken as it is; any other orbit point is run one period in floating point
    (``nofall.science.periodic.stick_start``) and, if it sticks, the middle of its longest stick is taken."""
    from nofall.science.periodic import stick_start

    q, p, t = float(row["orbit_q0"]), float(row["orbit_p0"]), float(row["orbit_t0"])
    if float(row["mu"]) <= 0.0:
        return None  # without friction nothing sticks: a state with p = 0 lies on a slip orbit
    if p == 0.0:
        return q, t
    return stick_start(sweep.pendulum(int(row["i_mu"])), sweep.forcing_at(float(row["amp_over_g"])), q, p, t,
                       float(row["orbit_period"]))


def attempt(sweep: Sweep, row: Mapping[str, Any], *, radii: Sequence[float] = (1e-9, 1e-7, 1e-5),
            slip_radii: Sequence[float] = (1e-10, 1e-8), fine_radii: Sequence[float] = (1e-11,),
            budget: float | None = 10.0, prec: int = 128) -> tuple[dict[str, Any], float]:
    """The atlas row (``COLUMNS``) of one sweep row, and the CPU seconds the attempt took.

    Rows of another class get ``cert_reason`` "not periodic". A ``periodic`` row is proved at each radius
    of ``radii`` [rad] (a stick-slip orbit's J) or ``slip_radii`` (a slip orbit's box) in turn until one
    succeeds, a stick-slip orbit then at each of ``fine_radii`` (may be empty): a J that thin holds an
    orbit whose stop or release comes close to a tangency, where the spread of a wider J leaves the sign
    of p on a step or the bracket of the event undecided. All within ``budget`` CPU seconds (None: no limit);
    on failure ``cert_reason`` is the last CertificationFailed reason (or why the law or orbit is not
    certifiable, or the budget). Never raises for a failed proof.
    """
    from nofall.rigorous.balls import CertificationFailed

    for key, rs in (("radii", radii), ("slip_radii", slip_radii), ("fine_radii", fine_radii)):
        if not rs and key != "fine_radii":
            raise ValueError(f"{key} must name at least one radius, got {rs!r}")
        for i, r in enumerate(rs):
            arguments.positive(f"{key}[{i}]", r)
    if budget is not None:
        budget = arguments.positive("budget", budget)
    out = _base_row(row)
    if row["survivor_class"] != "periodic":
        return out, 0.0
    out["attempted"] = True
    if not all(math.isfinite(float(row.get(k, math.nan))) for k in ORBIT_COLUMNS):
        out["cert_reason"] = "the sweep row records no orbit point (orbit_q0, orbit_p0, orbit_t0, orbit_period)"
        return out, 0.0
    start = time.process_time()
    try:
        with _cpu_budget(budget):
            stick = _stick_slip_start(sweep, row)
            out["orbit_kind"] = "slip" if stick is None else "stick_slip"
            for r in ((*radii, *fine_radii) if stick is not None else slip_radii):
                out["radius"] = r
                try:
                    rec = _prove(sweep, row, r, prec, stick)
                except CertificationFailed as exc:
                    out["cert_reason"] = exc.reason
                    continue
                out.update(certified=True, cert_reason=CERTIFIED, q_lo=rec["q_bounds"][0], q_hi=rec["q_bounds"][1],
                           **_multiplier_fields(rec))
                break
    except BudgetExceeded as exc:
        out["cert_reason"] = str(exc)
    except ValueError as exc:  # a law the point certificates do not take (no period, or no usable common one)
        out["cert_reason"] = f"not certifiable: {exc}"
    return out, time.process_time() - start


def run_chunk(sweep: Sweep, rows: Iterable[Mapping[str, Any]], **options: Any) -> tuple[list[dict], list[dict]]:
    """Atlas rows and timing rows (CPU seconds) of the sweep rows of one chunk, in their order."""
    out, timing = [], []
    for row in rows:
        if row["sweep"] != sweep.name:
            raise ValueError(f"row of sweep {row['sweep']!r} given with sweep {sweep.name!r}")
        a, cpu = attempt(sweep, row, **options)
        out.append(a)
        timing.append({"sweep": sweep.name, "i_mu": a["i_mu"], "i_amp": a["i_amp"], "cpu_time": cpu})
    return out, timing


#: Failure classes of numbers.json (``atlas_..._failed_<key>``): the first whose phrase the reason holds.
REASONS = (
    ("budget", ("CPU budget",)),
    ("not_certifiable", ("not certifiable", "has no period", "not a multiple")),
    ("no_orbit_point", ("no orbit point",)),
    ("no_orbit_near_start", ("no sign change within", "no stick-slip orbit", "did not converge", "does not slip to")),
    ("no_proved_sign_change", ("not of proved opposite signs",)),
    ("krawczyk_fails", ("Krawczyk's test fails",)),
    ("event_sequence", ("event sequence", "is not stick-slip", "do not return to a stick", "not slip-only")),
    ("undecided_ball", ("cannot", "could not", "undecided", "not proved", "not finite", "too thin", "grazing",
                        "straddles", "falls inside", "excludes 0", "not inside (0, pi)", "a-priori", "more than")),
)


def reason_class(reason: str) -> str:
    """The failure class (a key of ``REASONS``, or "other") of a ``cert_reason``."""
    return next((key for key, phrases in REASONS if any(p in reason for p in phrases)), "other")


def numbers(rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Counts per sweep (``atlas_<sweep>_...``) and overall (``atlas_...``): attempted, certified,
    certified unique, certified unstable, failed, and failed by reason; same-side runs apart."""
    out: dict[str, Any] = {}
    for name in [None, *sorted({r["sweep"] for r in rows})]:
        sub = [r for r in rows if name is None or r["sweep"] == name]
        pre = "atlas" if name is None else f"atlas_{name}"
        tried = [r for r in sub if r["attempted"] and not r["same_side"]]
        side = [r for r in sub if r["attempted"] and r["same_side"]]
        cert = [r for r in tried if r["certified"]]
        out.update({f"{pre}_attempted": len(tried), f"{pre}_certified": len(cert),
                    f"{pre}_certified_unique": sum(1 for r in cert if r["unique"]),
                    f"{pre}_certified_unstable": sum(1 for r in cert if r["unstable"]),
                    f"{pre}_failed": len(tried) - len(cert),
                    f"{pre}_same_side_attempted": len(side),
                    f"{pre}_same_side_certified": sum(1 for r in side if r["certified"])})
        # every failure class is counted, zero included, so that a text may name any of them
        out.update({f"{pre}_failed_{key}": 0 for key in (*(k for k, _ in REASONS), "other")})
        for r in tried:
            if not r["certified"]:
                key = f"{pre}_failed_{reason_class(r['cert_reason'])}"
                out[key] += 1
    return out
