"""Figures of the uniqueness family: inequality (4) and its control, solver convergence, backward merge.

Inputs are table rows (lists of dicts, as ``nofall.families.validation.rows_from_columns`` returns them).
Units: q [rad], p [rad/s], t [s], rho [1/s].
"""

from __future__ import annotations

import math
import os
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from nofall.core import io
from nofall.figures import style

Rows = Sequence[Mapping[str, Any]]


def _sets(rows: Rows) -> list[tuple[str, float]]:
    return list(dict.fromkeys((str(r["forcing"]), float(r["mu"])) for r in rows))


def plot_rho(rows: Rows, paths: Iterable[str | os.PathLike] = ()):
    """Left: max rho / L per bin for mu >= 0 (must stay <= 1); right: the control, max rho against |x - y|."""
    import matplotlib

    phys = [r for r in rows if not io.flag(r["control"])]
    ctrl = [r for r in rows if io.flag(r["control"])]
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, style.HEIGHT)
        ax1, ax2 = fig.subplots(1, 2)
        colors = matplotlib.colormaps["viridis"](np.linspace(0.0, 0.9, max(len(_sets(phys)), 1)))
        for c, (fname, mu) in zip(colors, _sets(phys)):
            for kind, ls, mk in (("straddle", "-", "o"), ("same", "--", "")):
                rs = [r for r in phys if r["forcing"] == fname and float(r["mu"]) == mu and r["kind"] == kind]
                label = f"{fname}, μ = {mu:g}" if kind == "straddle" else None
                ax1.plot([r["r_mid"] for r in rs], [r["ratio"] for r in rs], ls=ls, marker=mk, ms=2.5, color=c, label=label)
        ax1.axhline(1.0, color="k", lw=1.0, label="bound L")
        ax1.set_xscale("log")
        # straddling pairs reach -1e4 L at small |x - y|: symlog keeps the bound at 1 readable
        ax1.set_yscale("symlog", linthresh=1.0)
        ax1.set_xlabel("|x − y|")
        ax1.set_ylabel("max ρ / L")
        ax1.set_title("μ ≥ 0: (4) holds (solid: straddling p = 0, dashed: one side)")
        ax1.legend(loc="lower left", ncol=2, fontsize=6)

        for k, fname in enumerate(dict.fromkeys(r["forcing"] for r in ctrl)):
            rs = [r for r in ctrl if r["forcing"] == fname]
            mu = float(rs[0]["mu"])
            st = [r for r in rs if r["kind"] == "straddle"]
            sm = [r for r in rs if r["kind"] == "same"]
            col = f"C{k + 3}"
            ax2.loglog([r["r_at_max"] for r in st], [r["max_rho"] for r in st], "o-", ms=2.5, color=col,
                       label=f"{fname}, μ = {mu:g}, straddling")
            pos = [r for r in sm if r["max_rho"] > 0]
            ax2.loglog([r["r_at_max"] for r in pos], [r["max_rho"] for r in pos], "s--", ms=2.5, color=col, mfc="none",
                       label=f"{fname}, one side")
            ax2.axhline(rs[0]["L"], color=col, lw=0.8, ls=":")
        if ctrl:
            r_all = np.array([r["r_at_max"] for r in ctrl])
            ax2.loglog(r_all[np.argsort(r_all)], 10.0 / r_all[np.argsort(r_all)], color="0.5", lw=0.8, ls="-.",
                       label="slope −1")
        ax2.set_xlabel("|x − y|")
        ax2.set_ylabel("max ρ [1/s]")
        ax2.set_title("control μ < 0: ρ ~ 1/|x − y| (dotted: L)")
        ax2.legend(loc="upper right", fontsize=6)
        style.save(fig, paths)
    return fig


def plot_convergence(rows: Rows, paths: Iterable[str | os.PathLike] = (), floor: float = 1e-14):
    """Sup-norm distance to the tightest event run against rtol, h and eps, one line per state."""
    import matplotlib

    solvers = [s for s in ("event", "timestep", "regularized") if any(r["solver"] == s for r in rows)]
    states = list(dict.fromkeys(r["state"] for r in rows))
    xlabels = {"event": "rtol = atol", "timestep": "h [s]", "regularized": "ε [rad/s]"}
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, style.HEIGHT)
        axes = np.atleast_1d(fig.subplots(1, len(solvers), sharey=True))
        colors = matplotlib.colormaps["tab10"](np.arange(len(states)) % 10)
        for ax, solver in zip(axes, solvers):
            for c, st in zip(colors, states):
                rs = sorted((r for r in rows if r["solver"] == solver and r["state"] == st), key=lambda r: r["value"])
                x = [r["value"] for r in rs]
                y = [max(float(r["sup_error"]), floor) if math.isfinite(float(r["sup_error"])) else np.nan for r in rs]
                ax.loglog(x, y, "o-", ms=2.5, color=c, label=style.words(st))
            xs = np.array(sorted({r["value"] for r in rows if r["solver"] == solver}))
            ax.loglog(xs, xs * (1.0 if solver != "event" else 10.0), color="0.4", ls=":", lw=0.9, label="slope 1")
            ax.set_xlabel(xlabels[solver])
            ax.set_title(style.solver_style(solver)["label"])
        axes[0].set_ylabel(r"$\sup\,|x - x_{\mathrm{ref}}|$ on $[0, T]$")
        axes[-1].legend(loc="lower right", fontsize=5.5, ncol=2)
        style.save(fig, paths)
    return fig


def plot_backward(samples: Rows, summary: Mapping[str, Any], stick_band: tuple[float, float] | None = None,
                  paths: Iterable[str | os.PathLike] = ()):
    """Phase plane of the starts A, B (and C at rest) merging at (q*, 0), and q(t) with the merge time."""
    import matplotlib

    labels = {"A": "start A", "B": "start B", "C": "C: at rest at q*"}
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, style.HEIGHT)
        ax1, ax2 = fig.subplots(1, 2)
        if stick_band is not None:
            ax1.plot(stick_band, [0.0, 0.0], color="0.6", lw=6, alpha=0.5, solid_capstyle="butt", label="stick band")
        for k, name in enumerate(dict.fromkeys(r["start"] for r in samples)):
            rs = [r for r in samples if r["start"] == name]
            t = np.array([r["t"] for r in rs])
            q = np.array([r["q"] for r in rs])
            p = np.array([r["p"] for r in rs])
            col = f"C{k}"
            ax1.plot(q, p, color=col, label=labels.get(name, name))
            ax1.plot(q[:1], p[:1], "s", color=col, mfc="none")
            ax2.plot(t, q, color=col, ls="-" if name != "C" else "--", label=labels.get(name, name))
        ax1.plot([summary["q_star"]], [0.0], "*", color="k", ms=8, label=f"merge at q* = {summary['q_star']:.4f}")
        ax2.axvline(summary["t_merge"], color="k", ls=":", lw=0.9, label=f"$t_{{\\mathrm{{merge}}}}$ = {summary['t_merge']:.4f} s")
        ax1.set_xlabel("q [rad]")
        ax1.set_ylabel("p [rad/s]")
        ax1.set_title("different starts, one stuck state")
        ax1.legend(loc="best", fontsize=6)
        ax2.set_xlabel("t [s]")
        ax2.set_ylabel("q [rad]")
        ax2.set_title(r"identical after $t_{\mathrm{merge}}$ (not backward unique)")
        ax2.legend(loc="best", fontsize=6)
        style.save(fig, paths)
    return fig
