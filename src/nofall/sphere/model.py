"""The spherical inverted pendulum with dry friction: parameters, pivot forcing, rest states.

Conventions (docs/sphere.md): per unit mass, in the pivot's frame; the point is at l u with u on the
unit sphere, v = du/dt [1/s], e_z up; the pivot's acceleration is a(t) = (a_x, a_y, 0) [m/s^2] and
F = -g e_z - a(t). The normal force along u is n = -F.u - l|v|^2; on slip
l dv/dt = F + n u - mu(|v|)|n| v/|v| (- l c v with a viscous term); at rest u sticks while
|F_t| <= mu_s |n|, F_t = F - (F.u) u. The planar model is the plane u_y = v_y = a_y = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from nofall.core import arguments
from nofall.core.forcing import Forcing
from nofall.core.model import Pendulum

#: |u| may differ from 1 by at most this much at a start (and |u.v| relative to |v|).
UNIT_TOL = 1e-12


class SphericalPendulum(Pendulum):
    """A spherical pendulum of length ``l`` [m] under gravity ``g`` with friction ``mu`` or ``friction``.

    The parameters and their checks are those of the planar ``Pendulum``; mu(|v|) takes the angular
    speed |v| = |du/dt| [rad/s] where the planar law takes |p|.
    """


@dataclass(frozen=True)
class PivotForcing:
    """The pivot's horizontal acceleration a(t) = (x(t), y(t), 0) [m/s^2], two ``Forcing`` laws."""

    x: Forcing
    y: Forcing

    def __post_init__(self) -> None:
        for name in ("x", "y"):
            if not isinstance(getattr(self, name), Forcing):
                raise ValueError(f"PivotForcing.{name} must be a nofall Forcing, got {getattr(self, name)!r}")

    def __call__(self, t: float) -> np.ndarray:
        """(a_x, a_y, 0) at time t [m/s^2]."""
        return np.array([float(self.x(t)), float(self.y(t)), 0.0])

    def period(self) -> float:
        """The common period [s] of both components (ValueError if none: constant or incommensurate)."""
        modes = [(A, w, ph) for f in (self.x, self.y) for A, w, ph in zip(f.amplitudes, f.omegas, f.phases)]
        if not modes:
            raise ValueError(f"pivot forcing {self!r} is constant: it has no period")
        amplitudes, omegas, phases = (list(c) for c in zip(*modes))
        return Forcing.multiharmonic(amplitudes, omegas, phases).period()

    def packed(self) -> np.ndarray:
        """[off_x, off_y, n_x, n_y, (A, omega, phase) of x..., of y...]: the compiled kernels' input."""
        rows = [self.x.offset, self.y.offset, len(self.x.amplitudes), len(self.y.amplitudes)]
        for f in (self.x, self.y):
            for mode in zip(f.amplitudes, f.omegas, f.phases):
                rows.extend(mode)
        return np.asarray(rows, dtype=np.float64)

    def lipschitz(self) -> float:
        """An upper bound of sup_t |a'(t)| [m/s^3]."""
        return math.hypot(self.x.lipschitz(), self.y.lipschitz())

    def scale(self) -> float:
        """An upper bound of sup_t |a(t)| [m/s^2]."""
        return math.hypot(self.x.bound(), self.y.bound())

    def max_omega(self) -> float:
        return max(self.x.max_omega(), self.y.max_omega())


def rest_state(theta: float, phi: float) -> np.ndarray:
    """u = (sin theta cos phi, sin theta sin phi, cos theta): polar angle theta from the upright [rad]."""
    th, ph = arguments.finite("theta", theta), arguments.finite("phi", phi)
    return np.array([math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), math.cos(th)])


def check_start(name_u: str, u0: object, name_v: str, v0: object) -> tuple[np.ndarray, np.ndarray]:
    """(u0, v0) as float arrays of shape (3,), or ValueError naming the argument that is not a start."""
    u = arguments.real_array(name_u, u0)
    v = arguments.real_array(name_v, v0)
    for name, x in ((name_u, u), (name_v, v)):
        if x.shape != (3,) or not np.all(np.isfinite(x)):
            raise ValueError(f"{name} must be 3 finite numbers, got {x.tolist()!r}")
    if abs(float(np.linalg.norm(u)) - 1.0) > UNIT_TOL:
        raise ValueError(f"{name_u} must be a unit vector (| |{name_u}| - 1| <= {UNIT_TOL:g}), got {u.tolist()!r}")
    if abs(float(u @ v)) > UNIT_TOL * max(1.0, float(np.linalg.norm(v))):
        raise ValueError(f"{name_v} must be tangent to the sphere at {name_u} ({name_u}.{name_v} = 0), "
                         f"got {name_v}={v.tolist()!r} with {name_u}.{name_v} = {float(u @ v)!r}")
    if u[2] < 0.0:
        raise ValueError(f"{name_u} starts below the horizontal (u_z < 0), got {u.tolist()!r}")
    return u, v


def check_starts(name_u: str, U: np.ndarray, name_v: str, V: np.ndarray) -> None:
    """ValueError from ``check_start`` for the first row pair (U[i], V[i]) of float arrays (n, 3) that is
    not a start (named name_u[i], name_v[i]), else None.

    One vectorised pass flags the rows that fail, or come within half the tolerances of failing, the
    checks of ``check_start``; only those rows go through ``check_start`` itself, so the verdict and the
    message are exactly its own.
    """
    with np.errstate(invalid="ignore", over="ignore"):
        nv = np.linalg.norm(V, axis=1)
        suspect = ~(np.isfinite(U).all(axis=1) & np.isfinite(V).all(axis=1)
                    & (np.abs(np.linalg.norm(U, axis=1) - 1.0) <= 0.5 * UNIT_TOL)
                    & (np.abs(np.einsum("ij,ij->i", U, V)) <= 0.5 * UNIT_TOL * np.maximum(1.0, nv))
                    & (U[:, 2] >= 0.0))
    for i in np.flatnonzero(suspect):
        check_start(f"{name_u}[{i}]", U[i], f"{name_v}[{i}]", V[i])
