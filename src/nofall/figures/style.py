"""The one figure style of the project: sizes, fonts, solver colours, and atomic PDF + PNG saving.

Figures are built on ``matplotlib.figure.Figure`` (Agg canvas, no pyplot), inside
``matplotlib.rc_context(rcparams())``. ``save`` writes every requested format through a temporary
sibling and a rename (``nofall.core.io.atomic_write``), with the PDF creation date and the software tag
blanked so that identical inputs give identical files.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Iterable

import matplotlib

# Figure jobs run headless (cluster workers, CI): the file-only Agg backend is chosen here, once for
# every figure script, so none probes for a display. A session that already imported pyplot (an
# interactive one) keeps the backend it has.
if "matplotlib.pyplot" not in sys.modules:
    matplotlib.use("Agg")

#: Figure widths [inch]: one column and the full text width of a two-column paper.
WIDTH_SINGLE = 3.4
WIDTH_DOUBLE = 7.0
HEIGHT = 2.8
DPI = 200

#: One colour and marker per solver, the same in every figure.
SOLVER_STYLE = {
    "event": {"color": "#1f77b4", "marker": "o", "label": "event (DP5 + events)"},
    "reference": {"color": "#ff7f0e", "marker": "s", "label": "reference (solve_ivp)"},
    "timestep": {"color": "#2ca02c", "marker": "^", "label": "time-stepping (Moreau-Jean)"},
    "regularized": {"color": "#d62728", "marker": "v", "label": "regularised (tanh)"},
}

FORMATS = ("pdf", "png")


def rcparams() -> dict:
    """rcParams of the project style (pass to ``matplotlib.rc_context``)."""
    return {
        "font.size": 8.0,
        "axes.titlesize": 8.5,
        "axes.labelsize": 8.0,
        "legend.fontsize": 7.0,
        "xtick.labelsize": 7.0,
        "ytick.labelsize": 7.0,
        "lines.linewidth": 1.2,
        "lines.markersize": 4.0,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "grid.linewidth": 0.5,
        "figure.dpi": DPI,
        "savefig.dpi": DPI,
        "pdf.fonttype": 42,  # embed TrueType: text stays text in the PDF
        "svg.hashsalt": "nofall",
    }


def solver_style(solver: str) -> dict:
    """Colour, marker and legend label of ``solver`` (grey for an unknown name)."""
    return dict(SOLVER_STYLE.get(solver, {"color": "0.4", "marker": "x", "label": solver}))


def new_figure(width: float = WIDTH_DOUBLE, height: float = HEIGHT):
    """A constrained-layout ``Figure`` of the given size [inch], not attached to pyplot."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def save(fig, paths: Iterable[str | os.PathLike]) -> None:
    """Save ``fig`` to each path (format from the extension: .pdf or .png), atomically."""
    from nofall.core.io import atomic_write

    for path in paths:
        path = Path(path)
        fmt = path.suffix.lower().lstrip(".")
        if fmt not in FORMATS:
            raise ValueError(f"figure path must end in one of {FORMATS}, got {str(path)!r}")
        # blank the timestamps so that re-running on identical data gives identical files
        meta = {"CreationDate": None, "ModDate": None} if fmt == "pdf" else {"Software": None}
        with atomic_write(path, "wb") as fh:
            fig.savefig(fh, format=fmt, dpi=DPI, metadata=meta)


def words(name: str) -> str:
    """A table's identifier as words for a figure's text: ``moving_family`` -> ``moving family``."""
    return name.replace("_", " ")


def forcing_formula(spec: str) -> str:
    """A forcing spec (``harmonic:amplitude=8.0,omega=3.0``) as the formula a figure prints
    (``$a = 8\\,\\sin(3\\,t)$``; a in m/s^2, omega in rad/s); other families by their name in words."""
    from nofall.core.forcing import Forcing

    f = Forcing.from_spec(spec)
    p = f.params
    if f.family == "harmonic" and not p.get("phase", 0.0):
        return rf"$a = {p['amplitude']:g}\,\sin({p['omega']:g}\,t)$"
    if f.family == "constant":
        return rf"$a = {p['a']:g}$"
    return words(f.family)
