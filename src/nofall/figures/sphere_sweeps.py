"""Figure of the sphere's sweep: survivor classes over (mu, A/g), one panel per forcing.

Rows are as ``nofall.core.io.read_rows`` returns results/sphere/sweeps.csv (forcing, mu, amp_over_g,
survivor_class, orbit_motion). A closed orbit that moves by at most ``NEAR_REST_MOTION`` per period (a
rest on the edge of the all-time stick set) is drawn hollow.
"""

from __future__ import annotations

import os
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from nofall.core.survivor_classes import CLASSES, NEAR_REST_MOTION
from nofall.figures import style
from nofall.figures.classes import CLASS_COLORS, CLASS_LABELS

Rows = Sequence[Mapping[str, Any]]


def plot_class_diagrams(rows: Rows, paths: Iterable[str | os.PathLike] = ()):
    """One panel per forcing in ``rows``: a marker per grid point coloured by class; the lines A = mu g
    (rest near the upright held for all time below it) and mu A = g (lying flat can be held above it)."""
    import matplotlib
    from matplotlib.lines import Line2D

    kinds = list(dict.fromkeys(str(r["forcing"]) for r in rows))
    if not kinds:
        raise ValueError("rows must not be empty, got []")
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, style.WIDTH_DOUBLE * 0.42)
        axes = fig.subplots(1, len(kinds), squeeze=False)[0]
        mu_all = np.array([float(r["mu"]) for r in rows])
        mu_line = np.linspace(0.0, 1.05 * mu_all.max(), 200)
        top = 1.1 * max(float(r["amp_over_g"]) for r in rows)
        for ax, kind in zip(axes, kinds):
            for r in (r for r in rows if str(r["forcing"]) == kind):
                c = CLASSES.index(r["survivor_class"]) if r["survivor_class"] in CLASSES else len(CLASSES) - 1
                hollow = r["survivor_class"] == "periodic" and float(r["orbit_motion"]) <= NEAR_REST_MOTION
                ax.plot(float(r["mu"]), float(r["amp_over_g"]), "o", ms=7, mec=CLASS_COLORS[c],
                        mfc="none" if hollow else CLASS_COLORS[c], mew=1.2)
            ax.plot(mu_line, mu_line, color="0.3", lw=0.7, ls="--")
            with np.errstate(divide="ignore"):
                ax.plot(mu_line[1:], 1.0 / mu_line[1:], color="0.3", lw=0.7, ls=":")
            ax.set_xlim(0.0, mu_line[-1])
            ax.set_ylim(0.0, top)
            ax.set_xlabel("μ")
            ax.set_ylabel("A / g")
            ax.set_title(f"{kind} forcing", fontsize=7)
        handles = [Line2D([], [], marker="o", ls="", mfc=col, mec=col, label=lab)
                   for col, lab in zip(CLASS_COLORS, CLASS_LABELS)]
        handles += [Line2D([], [], marker="o", ls="", mfc="none", mec=CLASS_COLORS[1], label="near-rest orbit"),
                    Line2D([], [], color="0.3", ls="--", label="A = μg"), Line2D([], [], color="0.3", ls=":", label="μA = g")]
        fig.legend(handles=handles, loc="outside right center", fontsize=6, frameon=False)
        style.save(fig, paths)
    return fig
