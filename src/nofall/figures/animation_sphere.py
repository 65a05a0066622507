"""Animation of the spherical pendulum in 3-D: the rod on its moving pivot over the horizontal plane.

Plain data in: one solution of ``nofall.sphere.simulate_sphere`` sampled as it stores it (t [s], u (n, 3)
on the unit sphere, mode 1 slip / 0 stick of the motion *from* each sample on, the solver's convention)
and the pivot's acceleration a(t) = (a_x(t), a_y(t), 0) [m/s^2] as a ``PivotForcing``.

The pivot's position P(t) [m] is a double integral of a(t), fixed by two integration constants per
component, which do not change the dynamics (the model sees a(t) only): for each component,
``animation.pivot_position`` takes the periodic solution of P'' = a for the harmonic modes (zero mean
position, zero mean velocity) and offset t^2/2 for a constant part (zero position and velocity at t = 0).
Under circular forcing a = A (cos wt, sin wt, 0) the pivot runs on the circle of radius A/w^2 about the
origin, P = -(A/w^2)(cos wt, sin wt, 0). The rod goes from P to P + l u; the plane z = 0 is where the rod
falls (u_z = 0). Frames are taken at a fixed rate; a frame's state is that of the last sample at or
before its time. Written by ``animation.save_animation`` (GIF: Pillow, MP4: ffmpeg).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from nofall.figures import animation
from nofall.sphere.model import PivotForcing

#: The frame [inches]: 4.8 x 4.0, square enough for the 3-D box.
FIGSIZE = (4.8, 4.0)
#: Colours of the rod and bob while slipping; a black bob marks a stick.
ROD, TRAIL, PIVOT = "#1f77b4", "#d62728", "0.25"


@dataclass(frozen=True)
class SphereFrames:
    """Samples of the animation: t [s] (n,), pivot position [m] (n, 3) with z = 0, u (n, 3) unit,
    stuck (n,) bool, fallen (n,) bool (at or after the run's exit time)."""

    t: np.ndarray
    pivot: np.ndarray
    u: np.ndarray
    stuck: np.ndarray
    fallen: np.ndarray

    def tip(self, l: float) -> np.ndarray:
        """The bob's position [m] (n, 3) in the lab frame: pivot + l u."""
        return self.pivot + l * self.u


def pivot_path(forcing: PivotForcing, t: np.ndarray) -> np.ndarray:
    """P(t) [m], shape (n, 3), with P'' = a(t): per component ``animation.pivot_position`` (module
    docstring: zero mean position and velocity for the harmonic part), z = 0."""
    if not isinstance(forcing, PivotForcing):
        raise ValueError(f"forcing must be a PivotForcing, got {forcing!r}")
    t = np.asarray(t, float)
    return np.stack([animation.pivot_position(forcing.x, t), animation.pivot_position(forcing.y, t),
                     np.zeros_like(t)], axis=-1)


def _check_run(t: np.ndarray, u: np.ndarray, mode: np.ndarray) -> None:
    if t.ndim != 1 or t.size < 2 or u.shape != (t.size, 3) or mode.shape != t.shape:
        raise ValueError(f"t (n,), u (n, 3) and mode (n,) must hold n >= 2 samples, got shapes "
                         f"{t.shape}, {u.shape}, {mode.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(u))):
        raise ValueError("t and u must be finite")
    if not np.all(np.diff(t) >= 0):
        raise ValueError("t must be non-decreasing")
    if not np.isin(mode, (0, 1)).all():
        raise ValueError(f"mode must hold 1 (slip) or 0 (stick), got values {np.unique(mode).tolist()!r}")


def sphere_frames(t: np.ndarray, u: np.ndarray, mode: np.ndarray, forcing: PivotForcing, fps: float,
                  speed: float = 1.0, exit_time: float = math.nan) -> SphereFrames:
    """Frames at ``fps`` per second of animation, ``speed`` seconds of motion per second, from t[0] to
    t[-1] (the last frame at t[-1]). u is linear between samples, renormalised to the unit sphere; a
    frame at or after a finite ``exit_time`` [s] is ``fallen`` (the run stops there)."""
    t, u, mode = np.asarray(t, float), np.asarray(u, float), np.asarray(mode)
    _check_run(t, u, mode)
    for name, v in (("fps", fps), ("speed", speed)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
    t0, t1 = float(t[0]), float(t[-1])
    n = max(2, int(math.floor((t1 - t0) / speed * fps)) + 1)
    tf = np.minimum(t0 + np.arange(n) * speed / fps, t1)
    tf[-1] = t1
    uf = np.stack([np.interp(tf, t, u[:, k]) for k in range(3)], axis=-1)
    uf /= np.linalg.norm(uf, axis=1, keepdims=True)
    idx = np.searchsorted(t, tf, side="right") - 1  # the last sample at or before each frame
    fallen = tf >= exit_time if math.isfinite(exit_time) else np.zeros(n, bool)
    return SphereFrames(tf, pivot_path(forcing, tf), uf, (mode[idx] == 0) & ~fallen, fallen)


def state_label(fr: SphereFrames, i: int) -> str:
    """"fallen", "stick" or "slip": the state of frame i."""
    return "fallen" if fr.fallen[i] else "stick" if fr.stuck[i] else "slip"


def box(fr: SphereFrames, l: float) -> tuple[tuple[float, float], tuple[float, float], tuple[float, float]]:
    """(x, y, z) limits [m]: the pivot's range and a rod length either side (a margin of 0.1 l), the
    height from just below the plane to just above the rod's length."""
    lo, hi = fr.pivot.min(axis=0) - 1.1 * l, fr.pivot.max(axis=0) + 1.1 * l
    return (float(lo[0]), float(hi[0])), (float(lo[1]), float(hi[1])), (-0.05 * l, 1.1 * l)


def _draw(fr: SphereFrames, l: float, title: str, trail_frames: int, dpi: float):
    """The figure, its artists, and the update function of frame i."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=FIGSIZE, dpi=dpi)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.0, top=0.86)  # fixed: no per-frame layout
    ax = fig.add_subplot(projection="3d")
    (x0, x1), (y0, y1), (z0, z1) = box(fr, l)
    ax.set(xlim=(x0, x1), ylim=(y0, y1), zlim=(z0, z1), xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
    ax.set_box_aspect((x1 - x0, y1 - y0, z1 - z0), zoom=1.1)
    ax.view_init(elev=22.0, azim=-60.0)
    ax.tick_params(labelsize=6)
    X, Y = np.meshgrid([x0, x1], [y0, y1])
    ax.plot_surface(X, Y, np.zeros_like(X), color="0.75", alpha=0.25, linewidth=0)  # the horizontal plane
    ax.plot(fr.pivot[:, 0], fr.pivot[:, 1], fr.pivot[:, 2], color="0.55", lw=0.6, ls=":")  # the pivot's path
    rod, = ax.plot([], [], [], color=ROD, lw=2.2, solid_capstyle="round")
    bob, = ax.plot([], [], [], "o", color=ROD, ms=6)
    pivot, = ax.plot([], [], [], "s", color=PIVOT, ms=6)
    trail, = ax.plot([], [], [], color=TRAIL, lw=1.0, alpha=0.8)
    head = fig.text(0.5, 0.975, title, ha="center", va="top", fontsize=7)
    clock = fig.text(0.5, 0.88, "", ha="center", va="top", fontsize=7)
    tip = fr.tip(l)

    def update(i: int):
        P, B = fr.pivot[i], tip[i]
        rod.set_data_3d([P[0], B[0]], [P[1], B[1]], [P[2], B[2]])
        bob.set_data_3d([B[0]], [B[1]], [B[2]])
        bob.set_markerfacecolor("k" if fr.stuck[i] else ROD)
        pivot.set_data_3d([P[0]], [P[1]], [P[2]])
        j = max(0, i - trail_frames)
        trail.set_data_3d(tip[j: i + 1, 0], tip[j: i + 1, 1], tip[j: i + 1, 2])
        clock.set_text(f"t = {fr.t[i] - fr.t[0]:5.2f} s   {state_label(fr, i)}")
        return rod, bob, pivot, trail, head, clock

    return fig, update


def write_sphere_animation(path: str | os.PathLike, frames: SphereFrames, l: float, title: str, fps: float,
                           trail: float = 1.0, speed: float = 1.0, dpi: float = 80.0) -> None:
    """Write the animation to ``path`` (.gif or .mp4), as ``animation.save_animation`` does: the rod of
    length ``l`` [m] from the pivot to the bob, the bob's path over the last ``trail`` seconds of motion
    (``speed`` seconds of motion per second of animation, as the frames were taken), the title above the
    time and the state (slip, stick, fallen)."""
    for name, v in (("l", l), ("fps", fps), ("speed", speed), ("trail", trail)):
        bound = ">= 0" if name == "trail" else "> 0"
        if not (isinstance(v, (int, float)) and math.isfinite(v) and (v >= 0 if name == "trail" else v > 0)):
            raise ValueError(f"{name} must be a finite number {bound}, got {v!r}")
    trail_frames = int(round(trail / speed * fps))
    animation.save_animation(path, lambda: _draw(frames, l, title, trail_frames, dpi), len(frames.t), fps, dpi)
