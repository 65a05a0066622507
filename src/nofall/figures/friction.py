"""Figures of the friction family, drawn from its tables (rows as ``nofall.core.io.read_rows`` returns them).

Each function draws one figure in the project style, saves it to ``paths`` (PDF and/or PNG, atomically)
and returns it. Units: q [rad], p [rad/s], v_s [rad/s], distances |x - y| in the (q, p) plane.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

from nofall.figures import style
from nofall.figures.classes import CLASS_COLORS, CLASS_LABELS
from nofall.science.survivors import CLASSES

Rows = Sequence[Mapping[str, Any]]


def law_label(summary: Mapping[str, Any]) -> str:
    """A friction law's legend label: "Coulomb" for equal coefficients (the shape exponent does not act),
    else its name in words with its shape exponent delta."""
    if float(summary["mu_s"]) == float(summary["mu_d"]):
        return "Coulomb"
    return f"{style.words(str(summary['name']))} ($\\delta$={float(summary['delta']):g})"


def agreement_figure(rows: Rows, paths=()):
    """Sup-norm distance to the tightest event run against each solver's accuracy parameter (log-log)."""
    import matplotlib

    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_SINGLE, style.HEIGHT)
        ax = fig.add_subplot(1, 1, 1)
        for solver in ("event", "timestep", "regularized", "reference"):
            pts = sorted((r["value"], r["sup_error"]) for r in rows if r["solver"] == solver
                         and r["sup_error"] > 0.0 and math.isfinite(r["sup_error"]))
            if pts:
                x, y = zip(*pts)
                ax.loglog(x, y, **style.solver_style(solver))
        ax.set_xlabel(r"rtol, $h$ [s] or $\varepsilon$ [rad/s]")
        ax.set_ylabel(r"$\sup\,|x - x_{\mathrm{ref}}|$")
        ax.legend(fontsize="small")
        style.save(fig, paths)
    return fig


def uniqueness_figure(bins: Rows, summaries: Rows, paths=()):
    """Largest sampled rho per distance bin (one side of p = 0 near it, and anywhere on one side), with L per law.

    Only positive maxima are drawn (log axis); straddling pairs, whose maxima are <= 0 (the jump across
    p = 0 contracts), are in the table, not here.
    """
    import matplotlib

    names = [s["name"] for s in summaries]
    if not names:
        raise ValueError("summaries must not be empty")
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, style.HEIGHT)
        axes = fig.subplots(1, 2, sharey=True)
        colors = matplotlib.colormaps["tab10"](np.arange(len(names)) % 10)
        for ax, kind in zip(axes, ("near", "same")):
            for name, c, s in zip(names, colors, summaries):
                rs = sorted((r["r_at_max"], r["max_rho"]) for r in bins
                            if r["name"] == name and r["kind"] == kind and r["max_rho"] > 0.0)
                if not rs:
                    continue
                x, y = zip(*rs)
                ax.loglog(x, y, "o-", color=c, ms=3, label=law_label(s))
                if math.isfinite(s["L"]):
                    ax.axhline(s["L"], color=c, ls="--", lw=0.8)
            ax.set_xlabel(r"$|x - y|$")
            ax.set_title("one side of p = 0, both near it" if kind == "near" else "one side of p = 0", fontsize="small")
        axes[0].set_ylabel(r"max $\rho$ (dashed: $L$)")
        axes[0].legend(fontsize="x-small")
        style.save(fig, paths)
    return fig


def sweep_figure(rows: Rows, paths=()):
    """One panel per v_s: survivor class over (A/g, mu_s/mu_d); crosses where no run reached the horizon."""
    import matplotlib
    from matplotlib.patches import Patch

    v_values = sorted({float(r["v_s"]) for r in rows})
    if not v_values:
        raise ValueError("rows must not be empty")
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, style.HEIGHT + 0.4)
        axes = np.atleast_1d(fig.subplots(1, len(v_values), sharey=True, squeeze=False)[0])
        for ax, v in zip(axes, v_values):
            sel = [r for r in rows if float(r["v_s"]) == v]
            x = np.array([r["amp_over_g"] for r in sel], float)
            y = np.array([r["ratio"] for r in sel], float)
            col = [CLASS_COLORS[CLASSES.index(r["survivor_class"])] if r["survivor_class"] in CLASSES
                   else CLASS_COLORS[-1] for r in sel]
            ax.scatter(x, y, c=col, s=40, marker="s", edgecolors="k", linewidths=0.3)
            short = np.array([r["t_survived"] < r["horizon"] for r in sel], bool)
            if short.any():
                ax.scatter(x[short], y[short], c="k", s=12, marker="x")
            # permanent equilibria exist iff A <= mu_s g, i.e. ratio >= (A/g) / mu_d
            mu_d = float(sel[0]["mu_d"])
            xs = np.linspace(0.0, max(x.max(), 1e-9), 100)
            ax.plot(xs, xs / mu_d, "k--", lw=0.8)
            ax.set_ylim(min(y) - 0.15, max(y) + 0.15)
            ax.set_xlabel("A/g")
            ax.set_title(f"$v_s$ = {v:g} rad/s", fontsize="small")
        axes[0].set_ylabel("$\\mu_s/\\mu_d$")
        fig.legend(handles=[Patch(color=c, label=lab) for c, lab in zip(CLASS_COLORS, CLASS_LABELS)],
                   loc="outside lower center", ncol=3, fontsize="x-small", frameon=False)
        style.save(fig, paths)
    return fig
