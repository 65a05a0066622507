"""Exit azimuths of rest starts over the disk D and their winding numbers along closed curves.

A rest start in the closed upper hemisphere is the point (x, y) = sin theta (cos phi, sin phi) of the
unit disk D (u_z = sqrt(1 - x^2 - y^2)). Outside D a point stands for its radial projection onto the
rim (u_z = 0): that extends the exit azimuth E continuously to the plane wherever it is continuous on D,
so square cells may stick out of D. Units: t [s], angles [rad].
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from nofall.core import arguments
from nofall.sphere.model import PivotForcing, SphericalPendulum
from nofall.sphere.solve import simulate_sphere_batch

Point = tuple[float, float]
#: Consecutive samples along a curve must differ by less than this azimuth [rad].
MAX_STEP = 0.5 * math.pi


def disk_start(x: float, y: float) -> np.ndarray:
    """u of the rest start at (x, y); a point with x^2 + y^2 >= 1 goes to the rim, u_z = 0 exactly."""
    r = math.hypot(x, y)
    if r >= 1.0:
        return np.array([x / r, y / r, 0.0])
    u = np.array([x, y, math.sqrt((1.0 - r) * (1.0 + r))])
    return u / np.linalg.norm(u)


def wrap(d: np.ndarray | float) -> np.ndarray:
    """Angle(s) d [rad] wrapped into [-pi, pi)."""
    return np.mod(np.asarray(d, dtype=float) + math.pi, 2.0 * math.pi) - math.pi


@dataclass
class Sampler:
    """Runs rest starts from t0 to t1 at rtol once each (a cache keyed by the start's u) and reports each
    against the ``horizon`` (<= t1; t1 if NaN): a start that falls after it counts as surviving to it.

    Raising ``horizon`` towards t1 needs no new run: each start's run to t1 is the same run whatever the
    horizon, so a start that fell before the old horizon keeps its exit time and azimuth exactly."""

    pend: SphericalPendulum
    forcing: PivotForcing
    t0: float
    t1: float
    rtol: float
    cache: dict = field(default_factory=dict)
    n_trajectories: int = 0
    batches: list = field(default_factory=list)  # trajectories run per call of ``run``
    horizon: float = math.nan

    def __post_init__(self) -> None:
        if math.isnan(self.horizon):
            self.horizon = self.t1
        if not self.t0 < self.horizon <= self.t1:
            raise ValueError(f"horizon must lie in (t0, t1] = ({self.t0!r}, {self.t1!r}], got {self.horizon!r}")

    def raise_horizon(self, horizon: float) -> None:
        """Count survival to the later ``horizon`` (<= t1) from now on."""
        if not self.horizon < horizon <= self.t1:
            raise ValueError(f"horizon must lie in ({self.horizon!r}, t1={self.t1!r}], got {horizon!r}")
        self.horizon = horizon

    def run(self, points: list[Point]) -> list[tuple[str, float, float]]:
        """(status, exit azimuth, exit time) of each point against the horizon (a start that falls after it:
        ("survived", NaN, NaN)); new starts run to t1 in one parallel batch."""
        keys = [tuple(disk_start(*p)) for p in points]
        new = list(dict.fromkeys(k for k in keys if k not in self.cache))
        if new:
            U = np.array(new)
            b = simulate_sphere_batch(self.pend, self.forcing, U, np.zeros_like(U), self.t0, self.t1, self.rtol)
            failed = np.flatnonzero(b["status"] == "failed")
            if failed.size:
                i = int(failed[0])
                raise RuntimeError(f"the run from the rest start u0={U[i].tolist()!r} failed (fail code "
                                   f"{int(b['fail_code'][i])}); raise max_steps or loosen rtol={self.rtol!r}")
            for i, k in enumerate(new):
                self.cache[k] = (str(b["status"][i]), float(b["exit_azimuth"][i]), float(b["exit_time"][i]))
            self.n_trajectories += len(new)
            self.batches.append(len(new))
        return [self._at_horizon(self.cache[k]) for k in keys]

    def _at_horizon(self, v: tuple[str, float, float]) -> tuple[str, float, float]:
        return ("survived", math.nan, math.nan) if v[0] == "exit" and v[2] > self.horizon else v


@dataclass(frozen=True)
class CurveWinding:
    """Winding of E along a closed curve: ``winding`` (None if a sample survived), the samples used, and the
    first sample that survived to t1 (``survivor`` (x, y), else None); with ``jump`` the survivor is instead
    the longer-lived start of a jump of E not resolved at the spacing h_min (it fell before t1)."""

    winding: int | None
    n_samples: int
    survivor: Point | None
    jump: bool = False


def edge_samples(sampler: Sampler, point: Callable[[float], Point], n0: int, h_min: float,
                 length: float) -> tuple[list[Point], list[float], Point | None, bool]:
    """(points, exit azimuths, None, False) along s in [0, 1] -> point(s), refined by midpoints in s until
    consecutive azimuths differ by less than MAX_STEP; ([], [], point, False) if a sample survived to t1.

    The refinement depends only on ``point`` (so an edge shared by two cells gets the same samples). A jump
    that persists below the spacing ``h_min`` [in (x, y)] is not resolved: E's integration error, amplified
    along a run that stays up long, is as large as its change there; then ([], [], p) with p the one of the
    two samples that stays up longer, and True (``CurveWinding.jump``).
    """
    s = [k / n0 for k in range(n0 + 1)]
    while True:
        pts = [point(si) for si in s]
        vals = sampler.run(pts)
        for p, (st, _, _) in zip(pts, vals):
            if st == "survived":
                return [], [], p, False
        az = np.array([v[1] for v in vals])
        bad = np.flatnonzero(np.abs(wrap(np.diff(az))) >= MAX_STEP)
        if bad.size == 0:
            return pts, az.tolist(), None, False
        i = int(bad[0])
        if (s[i + 1] - s[i]) * length <= h_min:
            return [], [], pts[i] if vals[i][2] >= vals[i + 1][2] else pts[i + 1], True
        s = sorted(set(s) | {0.5 * (s[j] + s[j + 1]) for j in bad})


def loop_winding(sampler: Sampler, edges: list[tuple[Callable[[float], Point], float, bool]], n0: int,
                 h_min: float) -> CurveWinding:
    """Winding number of E along the closed chain of ``edges`` (point(s), length, reversed?), each sampled
    by :func:`edge_samples`: the sum of wrapped azimuth differences / 2 pi."""
    total, n = 0.0, 0
    for point, length, rev in edges:
        pts, az, survivor, jump = edge_samples(sampler, point, n0, h_min, length)
        if survivor is not None:
            return CurveWinding(None, n, survivor, jump)
        n += len(pts) - 1
        total += float(np.sum(wrap(np.diff(az[::-1] if rev else az))))
    w = total / (2.0 * math.pi)
    if abs(w - round(w)) > 1e-6:  # a closed chain of wrapped steps sums to a multiple of 2 pi
        raise RuntimeError(f"the edges do not close: winding {w!r} is not an integer")
    return CurveWinding(int(round(w)), n, None)


def segment(p: Point, q: Point) -> tuple[Callable[[float], Point], float, bool]:
    """The straight edge from p to q, parametrised from the lexicographically smaller end."""
    a, b = (p, q) if p <= q else (q, p)

    def point(s: float) -> Point:
        return (a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]))

    return point, math.dist(p, q), p > q


def rim() -> list[tuple[Callable[[float], Point], float, bool]]:
    """The boundary of D counter-clockwise, as one closed edge."""
    return [(lambda s: (math.cos(2.0 * math.pi * s), math.sin(2.0 * math.pi * s)), 2.0 * math.pi, False)]


@dataclass(frozen=True)
class SphereExitMap:
    """Rest starts (x, y) over a grid and their runs to t1: theta, phi [rad] of each start; status
    "exit", "survived" or "outside" (x^2 + y^2 > 1, not run); exit_azimuth [rad] and exit_time [s] (NaN
    unless "exit")."""

    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    phi: np.ndarray
    status: np.ndarray
    exit_azimuth: np.ndarray
    exit_time: np.ndarray


def exit_map(pend: SphericalPendulum, f: PivotForcing, x, y, t1: float, t0: float = 0.0,
             rtol: float = 1e-10) -> SphereExitMap:
    """Exit azimuth and time of the rest starts (x, y) (broadcast together), run from t0 to t1."""
    try:
        X, Y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"x and y must be real arrays of broadcastable shapes, got x={x!r}, y={y!r}") from None
    if not (np.all(np.isfinite(X)) and np.all(np.isfinite(Y))):
        raise ValueError(f"x and y must be finite, got x={X.tolist()!r}, y={Y.tolist()!r}")
    r = np.hypot(X, Y)
    inside = r <= 1.0
    sampler = Sampler(pend, f, arguments.finite("t0", t0), arguments.finite("t1", t1), rtol)
    vals = sampler.run(list(zip(X[inside].tolist(), Y[inside].tolist()))) if inside.any() else []
    status = np.full(X.shape, "outside", dtype=object)
    az, te = np.full(X.shape, math.nan), np.full(X.shape, math.nan)
    status[inside] = [v[0] for v in vals]
    az[inside] = [v[1] for v in vals]
    te[inside] = [v[2] for v in vals]
    theta = np.where(inside, np.arcsin(np.minimum(r, 1.0)), math.nan)
    return SphereExitMap(X.copy(), Y.copy(), theta, np.arctan2(Y, X), status.astype(str), az, te)
