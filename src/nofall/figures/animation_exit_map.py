"""Animation of the Ważewski exit map filling in as the horizon T grows.

Plain data in: for each start of an exit map (its initial q [rad] on the shooting line), the exit time
[s] and side (-1 through q = 0, +1 through q = π, 0 no exit to the map's horizon) of ONE run to the
map's horizon, as ``results/wazewski/exit_maps.csv`` stores them. Frame k shows horizon T_k: a start
has exited left / right by T_k iff its exit time <= T_k, else it is "not yet" exited (still in the
strip at T_k), so no run is repeated per frame. At T_k = the map's horizon the "not yet" starts are
the survivors to that horizon only. Written by ``animation.save_animation``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from nofall.figures import animation

#: Class codes of a start at a horizon: exited through q = 0, not yet, through q = pi, failed run.
LEFT, NOT_YET, RIGHT, FAILED = -1, 0, 1, 2
#: Colour and legend text of each class.
CLASSES = {LEFT: ("#1f77b4", "exit q = 0"), RIGHT: ("#d62728", "exit q = π"), NOT_YET: ("k", "not yet"),
           FAILED: ("0.6", "failed run")}


@dataclass(frozen=True)
class ExitMapData:
    """One exit map: its name, label, the starts' q0 [rad], exit_time [s] (NaN: none), side, failed."""

    name: str
    label: str
    q0: np.ndarray
    exit_time: np.ndarray
    side: np.ndarray
    failed: np.ndarray


def horizons(horizon: float, n_frames: int) -> np.ndarray:
    """T_k = horizon (k + 1) / n_frames [s], k = 0 .. n_frames - 1 (the last frame is the map's horizon)."""
    if not (isinstance(horizon, (int, float)) and math.isfinite(horizon) and horizon > 0):
        raise ValueError(f"horizon must be a finite number > 0, got {horizon!r}")
    if not (isinstance(n_frames, int) and n_frames >= 1):
        raise ValueError(f"n_frames must be an integer >= 1, got {n_frames!r}")
    return horizon * np.arange(1, n_frames + 1) / n_frames


def exit_classes(exit_time: np.ndarray, side: np.ndarray, t_k: np.ndarray, t0: float = 0.0,
                 failed: np.ndarray | None = None) -> np.ndarray:
    """Class (LEFT / NOT_YET / RIGHT / FAILED) of each start at each horizon: int8 (len(t_k), n_starts).

    A start with side ±1 and exit time <= t0 + T_k has exited by T_k; a side-0 start (no exit to the
    map's horizon, exit time NaN) is NOT_YET at every T_k; a failed run is FAILED at every T_k.
    """
    exit_time, side = np.asarray(exit_time, float), np.asarray(side)
    if exit_time.shape != side.shape or exit_time.ndim != 1:
        raise ValueError(f"exit_time and side must be 1-D of one length, got {exit_time.shape}, {side.shape}")
    if not np.all(np.isin(side, (-1, 0, 1))):
        raise ValueError(f"side must hold -1, 0, +1 only, got {sorted(set(side.tolist()))}")
    if np.any((side != 0) & ~np.isfinite(exit_time)):
        raise ValueError("an exit (side -1 or +1) must have a finite exit time")
    ends = np.where(side != 0, exit_time, np.inf)
    gone = ends[None, :] <= t0 + np.asarray(t_k, float)[:, None]
    cls = np.where(gone, side[None, :], NOT_YET).astype(np.int8)
    if failed is not None:
        cls[:, np.asarray(failed, bool)] = FAILED
    return cls


def _draw(maps: Sequence[ExitMapData], t_k: np.ndarray, t0: float, dpi: float):
    """The figure (one panel per map: exit time over q0), its artists, and the update function of frame k."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 2.8), dpi=dpi)
    fig.subplots_adjust(left=0.08, right=0.99, bottom=0.17, top=0.78, wspace=0.12)  # fixed: no per-frame layout
    axes = np.atleast_1d(fig.subplots(1, len(maps), sharey=True, squeeze=False)[0])
    classes = [exit_classes(m.exit_time, m.side, t_k, t0, m.failed) for m in maps]
    arts = []
    for ax, m in zip(axes, maps):
        ax.set(xlim=(0.0, math.pi), ylim=(0.0, 1.04 * float(t_k[-1])), xlabel="q0 [rad]")
        ax.set_title(m.label, fontsize=7)
        line = ax.axhline(t_k[0], color="0.5", lw=0.8, ls="--")
        dots = {c: ax.plot([], [], "o", color=col, ms=2.0, mew=0, label=txt)[0] for c, (col, txt) in CLASSES.items()}
        count = ax.text(0.02, 0.97, "", transform=ax.transAxes, fontsize=6, va="top")
        arts.append((line, dots, count))
    axes[0].set_ylabel("exit time − t0 [s]")
    handles = [arts[0][1][c] for c in CLASSES]
    fig.legend(handles=handles, loc="upper right", ncol=4, fontsize=6, frameon=False, markerscale=2)
    clock = fig.text(0.01, 0.96, "", fontsize=8, va="top")

    def update(k: int):
        out = [clock]
        for m, cls, (line, dots, count) in zip(maps, classes, arts):
            line.set_ydata([t_k[k], t_k[k]])
            for c, dot in dots.items():
                sel = cls[k] == c
                # an exited start sits at its exit time; the others ride on the line y = T_k
                y = m.exit_time[sel] - t0 if c in (LEFT, RIGHT) else np.full(int(sel.sum()), t_k[k])
                dot.set_data(m.q0[sel], y)
            n = {c: int((cls[k] == c).sum()) for c in CLASSES}
            count.set_text(f"left {n[LEFT]}, right {n[RIGHT]}, not yet {n[NOT_YET]}"
                           + (f", failed {n[FAILED]}" if n[FAILED] else ""))
            out += [line, count, *dots.values()]
        clock.set_text(f"horizon T = {t_k[k]:5.2f} s")
        return out

    return fig, update


def write_exit_map_animation(path: str | os.PathLike, maps: Sequence[ExitMapData], t_k: np.ndarray, fps: float,
                             t0: float = 0.0, dpi: float = 80.0) -> None:
    """Write the animation (one frame per horizon in ``t_k`` [s]) to ``path`` (.gif or .mp4)."""
    if not maps:
        raise ValueError("maps must hold at least one exit map")
    t_k = np.asarray(t_k, float)
    animation.save_animation(path, lambda: _draw(list(maps), t_k, t0, dpi), len(t_k), fps, dpi)
