"""Figures of the sphere family: trajectories on the sphere in 3-D and the solvers' work-precision.

Inputs are table rows (lists of dicts as ``nofall.core.io.read_rows`` returns them): the trajectory
samples (case, t, u_x, u_y, u_z, mode; u on the unit sphere) and the work-precision table (solver,
rtol, error, n_rhs, order).
"""

from __future__ import annotations

import os
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from nofall.figures import style

Rows = Sequence[Mapping[str, Any]]
#: The spherical solvers' legend labels (the planar style's "regularised" is the tanh law, not this one).
LABELS = {"event": "event (DP5 + events)", "regularized": "regularised, v/√(|v|²+ε²) (Radau)"}
CASE_STYLE = {"cone": ("C3", "steady cone (started on it)"), "random_rest": ("C0", "random rest start")}


def plot_trajectories(rows: Rows, paths: Iterable[str | os.PathLike] = ()):
    """The tip's path u(t) on the upper unit hemisphere (wire frame), one curve per case; stick samples dotted."""
    import matplotlib

    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE * 0.6, style.WIDTH_DOUBLE * 0.5)
        ax = fig.add_subplot(projection="3d")
        th, ph = np.meshgrid(np.linspace(0.0, np.pi / 2, 10), np.linspace(-np.pi, np.pi, 25))
        ax.plot_wireframe(np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th), color="0.85", lw=0.3)
        for case in dict.fromkeys(r["case"] for r in rows):
            rs = [r for r in rows if r["case"] == case]
            u = np.array([[r["u_x"], r["u_y"], r["u_z"]] for r in rs], dtype=float)
            col, label = CASE_STYLE.get(str(case), ("0.4", str(case)))
            ax.plot(u[:, 0], u[:, 1], u[:, 2], color=col, lw=0.9, label=label)
            ax.scatter(*u[0], color=col, s=8)
            stick = np.array([float(r["mode"]) == 0.0 for r in rs])
            if stick.any():
                ax.scatter(u[stick, 0], u[stick, 1], u[stick, 2], color="k", s=2, label=f"{label}: stick")
        ax.set_xlabel("$u_x$")
        ax.set_ylabel("$u_y$")
        ax.set_zlabel("$u_z$")
        ax.set_box_aspect((1, 1, 0.5))
        ax.legend(loc="upper left", fontsize=5.5)
        style.save(fig, paths)
    return fig


def plot_work_precision(rows: Rows, paths: Iterable[str | os.PathLike] = ()):
    """Error against RHS evaluations on log axes, one line per solver, its fitted order in the legend."""
    import matplotlib

    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE * 0.5, style.HEIGHT)
        ax = fig.subplots()
        for solver in dict.fromkeys(r["solver"] for r in rows):
            rs = sorted((r for r in rows if r["solver"] == solver), key=lambda r: float(r["n_rhs"]))
            st = style.solver_style(str(solver))
            ax.loglog([float(r["n_rhs"]) for r in rs], [float(r["error"]) for r in rs], marker=st["marker"], ms=3,
                      color=st["color"], label=f"{LABELS.get(str(solver), st['label'])} (order {float(rs[0]['order']):.1f})")
        from matplotlib.ticker import NullFormatter

        ax.xaxis.set_minor_formatter(NullFormatter())  # the minor labels of a short decade overlap
        ax.set_xlabel("right-hand-side evaluations")
        ax.set_ylabel("end-state error against a tight run")
        ax.legend(fontsize=6)
        style.save(fig, paths)
    return fig
