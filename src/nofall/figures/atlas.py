"""The proved atlas over (mu, A/g): the float survivor classes of one sweep, the certified points on
top, and proved parameter boxes as rectangles.

``sweep_rows`` are as ``nofall.science.sweeps.read_rows`` returns them, ``atlas_rows`` as
``nofall.science.atlas.run_chunk`` writes them (joined on i_mu, i_amp). ``boxes`` are
(mu_lo, mu_hi, A/g_lo, A/g_hi) rectangles each proved for every parameter inside (none yet: drawn when given).
"""

from __future__ import annotations

from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from nofall.figures import style
from nofall.figures.classes import CLASS_COLORS, CLASS_LABELS, class_codes
from nofall.figures.sweeps import _edges, condition_curves, grid
from nofall.science.survivors import CLASSES

Rows = Sequence[Mapping[str, Any]]
#: Legend labels of the survivor classes (the float ones: nothing in the colours is proved).
LABELS = CLASS_LABELS
Box = tuple[float, float, float, float]


def _check_boxes(boxes: Iterable[Sequence[float]]) -> list[Box]:
    out = []
    for i, b in enumerate(boxes):
        v = tuple(float(x) for x in b)
        if len(v) != 4 or not (v[0] <= v[1] and v[2] <= v[3]) or not np.all(np.isfinite(v)):
            raise ValueError(f"boxes[{i}] must be (mu_lo, mu_hi, A_lo, A_hi) with lo <= hi, got {tuple(b)!r}")
        out.append((v[0], v[1], v[2], v[3]))
    return out


def _marks(ax, atlas_rows: Rows) -> None:
    """Certified points (unstable proved: filled), attempts that failed (open), same-side runs (x)."""
    groups = (
        ("certified, proved unstable", lambda r: r["certified"] and r["unstable"], dict(marker="o", mfc="k", mec="w")),
        ("certified", lambda r: r["certified"] and not r["unstable"], dict(marker="s", mfc="k", mec="w")),
        ("proof attempt failed", lambda r: r["attempted"] and not r["certified"], dict(marker="o", mfc="none", mec="k")),
    )
    for label, keep, kw in groups:
        pts = [(float(r["mu"]), float(r["amp_over_g"])) for r in atlas_rows if keep(r)]
        ax.plot(*(zip(*pts) if pts else ([], [])), ls="none", ms=4.0, mew=0.8, label=label, **kw)


def plot_atlas(sweep_rows: Rows, atlas_rows: Rows, paths: Iterable[Any] = (), *, title: str = "",
               boxes: Iterable[Sequence[float]] = ()):
    """Draw the atlas of one sweep; save it to ``paths`` (PDF and/or PNG) and return the figure."""
    import matplotlib
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch, Rectangle

    if not sweep_rows:
        raise ValueError("sweep_rows must not be empty, got []")
    names = {r["sweep"] for r in sweep_rows} | {r["sweep"] for r in atlas_rows}
    if len(names) != 1:
        raise ValueError(f"sweep_rows and atlas_rows must hold one sweep, got {sorted(names)}")
    rects = _check_boxes(boxes)
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_SINGLE + 0.6, 3.8)
        ax = fig.subplots()
        mu, amp, _ = grid(sweep_rows, "mu")
        z = np.full((amp.size, mu.size), np.nan)
        for r, c in zip(sweep_rows, class_codes(sweep_rows)):
            z[np.searchsorted(amp, float(r["amp_over_g"])), np.searchsorted(mu, float(r["mu"]))] = c
        ax.pcolormesh(_edges(mu), _edges(amp), z, cmap=ListedColormap(CLASS_COLORS),
                      norm=BoundaryNorm(np.arange(len(CLASSES) + 1) - 0.5, len(CLASSES)), shading="flat", rasterized=True)
        condition_curves(ax, float(_edges(mu)[-1]), float(_edges(amp)[-1]))
        for i, (m0, m1, a0, a1) in enumerate(rects):
            ax.add_patch(Rectangle((m0, a0), m1 - m0, a1 - a0, fill=False, ec="#ff7f0e", lw=1.2,
                                   label="proved parameter box" if i == 0 else None))
        _marks(ax, atlas_rows)
        ax.set_xlim(_edges(mu)[[0, -1]])
        ax.set_ylim(_edges(amp)[[0, -1]])
        ax.set_xlabel(r"friction coefficient $\mu$")
        ax.set_ylabel(r"forcing amplitude $A/g$")
        if title:
            ax.set_title(title)
        handles = [Patch(color=c, label=lab) for c, lab in zip(CLASS_COLORS, LABELS)]
        handles += ax.get_legend_handles_labels()[0]
        fig.legend(handles=handles, loc="outside lower center", ncol=2, fontsize=6, frameon=False)
        style.save(fig, paths)
    return fig
