"""Survivor classes over (mu, A/g) for every sweep, and the horizon study.

Rows are as ``nofall.science.sweeps.read_rows`` returns them (phase diagram) and as
``nofall.families.periodic.horizon_rows`` writes them (horizon study). Each function draws one figure in
the project style, saves it to ``paths`` (PDF and/or PNG, atomically) and returns it.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

from nofall.figures import style
from nofall.figures.sweeps import _edges, condition_curves, grid, sweep_title
from nofall.science.survivors import CLASSES

Rows = Sequence[Mapping[str, Any]]
#: Legend labels of the survivor classes, at the strength of their evidence (nothing in the colours is proved).
CLASS_LABELS = ("permanent equilibrium", "numerically closed periodic orbit", "lying flat to round-off",
                "finite horizon only", "failed")
CLASS_COLORS = ("#2ca02c", "#9467bd", "#d62728", "#bbbbbb", "#000000")


def class_codes(rows: Rows) -> np.ndarray:
    """Index into CLASSES of each row's survivor_class."""
    return np.array([CLASSES.index(r["survivor_class"]) if r["survivor_class"] in CLASSES else len(CLASSES) - 1
                     for r in rows], dtype=float)


def class_phase_figure(rows_by_sweep: Mapping[str, Rows], paths=()):
    """One panel per sweep: survivor_class per grid point; mu A = g, A = mu g (symmetric laws); dots where
    lying flat is permanent."""
    import matplotlib
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    names = list(rows_by_sweep)
    if not names:
        raise ValueError("rows_by_sweep must not be empty, got {}")
    cmap = ListedColormap(CLASS_COLORS)
    norm = BoundaryNorm(np.arange(len(CLASSES) + 1) - 0.5, len(CLASSES))
    ncol = min(4, len(names))
    nrow = int(math.ceil(len(names) / ncol))
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, 2.0 * nrow + 0.6)
        axes = np.atleast_2d(fig.subplots(nrow, ncol, squeeze=False))
        for ax in axes.ravel()[len(names):]:
            ax.set_visible(False)
        for ax, name in zip(axes.ravel(), names):
            rows = list(rows_by_sweep[name])
            mu, amp, _ = grid(rows, "mu")
            z = np.full((amp.size, mu.size), np.nan)
            for r, c in zip(rows, class_codes(rows)):
                z[np.searchsorted(amp, float(r["amp_over_g"])), np.searchsorted(mu, float(r["mu"]))] = c
            ax.pcolormesh(_edges(mu), _edges(amp), z, cmap=cmap, norm=norm, shading="flat")
            flat = [(float(r["mu"]), float(r["amp_over_g"])) for r in rows if r.get("flat_permanent")]
            if flat:
                ax.plot(*zip(*flat), ".", color="w", ms=2.5, label=r"flat held for all $t$")
            if rows[0].get("family") not in ("constant", "biased_harmonic"):
                condition_curves(ax, float(mu.max()), float(amp.max()))
            ax.set_xlim(_edges(mu)[[0, -1]])
            ax.set_ylim(_edges(amp)[[0, -1]])
            ax.set_title(sweep_title(name, two_lines=False), fontsize=7)
            ax.set_xlabel(r"$\mu$")
            ax.set_ylabel(r"$A/g$")
        handles = [Patch(color=c, label=lab) for c, lab in zip(CLASS_COLORS, CLASS_LABELS)]
        fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), fontsize=6, frameon=False)
    if paths:
        style.save(fig, paths)
    return fig


def horizon_figure(rows: Rows, paths=()):
    """Left: survivors of each class against the horizon T; right: width of the surviving interval of
    starts against T, one line per grid point on a log axis. A width of 0 (the survivor is a bracket, no
    interval survives) has no place on that axis: it is left out of the line and marked "0" at the
    bottom of the panel, in the line's colour."""
    import matplotlib

    if not rows:
        raise ValueError("rows must not be empty, got []")
    hz = np.array(sorted({float(r["horizon"]) for r in rows}))
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, 2.6)
        ax1, ax2 = fig.subplots(1, 2)
        bottom = np.zeros(hz.size)
        for c, lab, col in zip(CLASSES, CLASS_LABELS, CLASS_COLORS):
            n = np.array([sum(1 for r in rows if float(r["horizon"]) == T and r["survivor_class"] == c) for T in hz])
            if np.any(n):
                ax1.bar(np.arange(hz.size), n, bottom=bottom, color=col, label=lab, width=0.6)
            bottom += n
        ax1.set_xticks(np.arange(hz.size), [f"{T:g}" for T in hz])
        ax1.set_xlabel("horizon $T$ [s]")
        ax1.set_ylabel("grid points")
        ax1.legend(fontsize=6, loc="lower right")
        points = sorted({(r["sweep"], float(r["mu"]), float(r["amp_over_g"])) for r in rows})
        bottom_edge = ax2.get_xaxis_transform()  # x in data, y in axes units
        for k, key in enumerate(points):
            sel = sorted((float(r["horizon"]), float(r["interval_width"])) for r in rows
                         if (r["sweep"], float(r["mu"]), float(r["amp_over_g"])) == key)
            t, w = np.array(sel).T
            line, = ax2.plot(t, np.where(w > 0.0, w, np.nan), "o-", ms=3, lw=0.8,
                             label=rf"{key[0].replace('_', ' ')}: $\mu$={key[1]:g}, $A/g$={key[2]:g}")
            if np.any(w == 0.0):  # side by side per point, in the strip below the lowest width
                dodge = 2.0 ** (0.07 * (k - (len(points) - 1) / 2))
                ax2.plot(t[w == 0.0] * dodge, np.full(int(np.sum(w == 0.0)), 0.04), ls="none", marker="$0$",
                         ms=5, color=line.get_color(), transform=bottom_edge)
        ax2.set_yscale("log")
        pos = [float(r["interval_width"]) for r in rows if float(r["interval_width"]) > 0.0]
        lo, hi = (min(pos), max(pos)) if pos else (0.1, 1.0)
        span = math.log10(hi / lo)
        ax2.set_ylim(lo / 10.0 ** (0.15 * span + 0.3), hi * 10.0 ** (0.05 * span + 0.1))
        ax2.set_xscale("log", base=2)
        ax2.set_xticks(hz, [f"{T:g}" for T in hz])
        ax2.set_xlabel("horizon $T$ [s]")
        ax2.set_ylabel("surviving interval of starts [rad]")
        ax2.legend(fontsize=5, ncol=2)
    if paths:
        style.save(fig, paths)
    return fig
