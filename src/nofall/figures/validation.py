"""Figures of the integrator validation: orbit errors, work-precision, energy, the a-priori bound.

Every function takes rows (lists of dicts, as ``nofall.science.validation`` returns them or as
``nofall.families.validation.rows_from_columns`` rebuilds them from the CSV tables), draws one figure in the
project style, saves it to ``paths`` (PDF and/or PNG, atomically) and returns the ``Figure``.
Errors are absolute: q in rad, p in rad/s; a zero error is drawn at ``FLOOR`` so log axes work.
"""

from __future__ import annotations

import math
import os
import textwrap
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from nofall.core import io
from nofall.figures import style
from nofall.solvers import SOLVERS

#: Zero or sub-round-off errors are drawn at this level on log axes (and said so in the captions).
FLOOR = 1e-17

Rows = Sequence[Mapping[str, Any]]


def _floor(v: Iterable[float]) -> np.ndarray:
    v = np.asarray(list(v), dtype=float)
    return np.where(np.isfinite(v), np.maximum(v, FLOOR), np.nan)


def _solvers_in(rows: Rows) -> list[str]:
    present = {r["solver"] for r in rows}
    return [s for s in SOLVERS if s in present] + sorted(present - set(SOLVERS))


def plot_orbit_errors(rows: Rows, paths: Iterable[str | os.PathLike] = (), acceptance: float | None = 1e-9):
    """Bars of the state error and the event-time error per case (groups) and solver (colours).

    A black cross above a bar marks a run whose final status or event sequence differs from the
    closed form's (e.g. the regularised solver creeping off q = 0 where the exact rod stays stuck).
    """
    import matplotlib

    cases = list(dict.fromkeys(r["case"] for r in rows))
    solvers = _solvers_in(rows)
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, 1.3 * style.HEIGHT)
        axes = fig.subplots(1, 2, sharey=False)
        width = 0.8 / max(len(solvers), 1)
        x = np.arange(len(cases))
        for ax, key, title in (
            (axes[0], "error", "state error  max |Δq|, |Δp| at the solver's samples"),
            (axes[1], "event_time_error", "event-time error  max |Δt| [s], same-kind events"),
        ):
            for j, s in enumerate(solvers):
                st = style.solver_style(s)
                by_case = {r["case"]: r for r in rows if r["solver"] == s}
                vals = _floor(float(by_case[c][key]) if c in by_case else math.nan for c in cases)
                xs = x + (j - (len(solvers) - 1) / 2) * width
                ax.bar(xs, vals, width, color=st["color"], label=st["label"] if ax is axes[0] else None)
                for xi, c, val in zip(xs, cases, vals):
                    r = by_case.get(c)
                    if r is not None and not _agrees(r) and np.isfinite(val):
                        ax.plot([xi], [val * 4.0], "x", color="k", ms=4, mew=1.2,
                                label="status or events differ" if ax is axes[0] and not _seen(ax) else None)
            if acceptance is not None:
                ax.axhline(acceptance, color="k", ls="--", lw=0.8,
                           label=f"acceptance {acceptance:g} (event solver)" if ax is axes[0] else None)
            ax.set_yscale("log")
            # horizontal labels of at most 10 characters per line: rotated ones ran past the figure's edge
            ax.set_xticks(x, [textwrap.fill(c.replace("_", " "), 10) for c in cases])
            ax.set_title(title, fontsize=7.5)
        axes[0].set_ylabel("absolute error")
        fig.legend(loc="outside lower center", ncols=3, fontsize=6.5)
        style.save(fig, paths)
    return fig


def _agrees(r: Mapping[str, Any]) -> bool:
    ok = io.flag(r.get("events_agree", True))
    return ok and r.get("status", "") == r.get("status_exact", r.get("status", ""))


def _seen(ax) -> bool:
    return any(line.get_label() == "status or events differ" for line in ax.get_lines())


def plot_work_precision(rows: Rows, timing: Rows, paths: Iterable[str | os.PathLike] = ()):
    """Final-state error vs right-hand-side evaluations (left) and vs wall time (right), per case (rows)."""
    import matplotlib

    cases = list(dict.fromkeys(r["case"] for r in rows))
    wall = {(t["case"], t["solver"], float(t["param"])): float(t["wall_s"]) for t in timing}
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, 0.9 * style.HEIGHT * max(len(cases), 1))
        axes = np.atleast_2d(fig.subplots(max(len(cases), 1), 2, squeeze=False))
        for i, case in enumerate(cases):
            rc = [r for r in rows if r["case"] == case]
            for s in _solvers_in(rc):
                st = style.solver_style(s)
                rs = sorted((r for r in rc if r["solver"] == s), key=lambda r: float(r["param"]))
                err = _floor(float(r["error"]) for r in rs)
                n = np.array([float(r["n_rhs"]) for r in rs])
                w = np.array([wall.get((case, s, float(r["param"])), math.nan) for r in rs])
                kw = dict(color=st["color"], marker=st["marker"], label=st["label"])
                axes[i, 0].loglog(n, err, **kw)
                axes[i, 1].loglog(w, err, **kw)
            axes[i, 0].set_ylabel(f"{case}: error of (q, p)(t1)")
            axes[i, 0].set_xlabel("right-hand-side evaluations (steps for time-stepping)")
            axes[i, 1].set_xlabel("wall time [s]")
        axes[0, 0].set_title("error vs work")
        axes[0, 1].set_title("error vs wall time")
        axes[0, 1].legend(loc="best", fontsize=6.5)
        style.save(fig, paths)
    return fig


def plot_energy(rows: Rows, paths: Iterable[str | os.PathLike] = ()):
    """Energy drift for mu = 0 (left) and largest energy rise for mu > 0 (right) vs accuracy parameter."""
    import matplotlib

    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, style.HEIGHT)
        axes = fig.subplots(1, 2)
        for ax, check, ylabel in (
            (axes[0], "conservation", "max |E - E0|  [1/s²]  (μ = 0)"),
            (axes[1], "dissipation", "max rise of E between samples [1/s²]  (μ > 0)"),
        ):
            rc = [r for r in rows if r["check"] == check]
            for s in _solvers_in(rc):
                st = style.solver_style(s)
                rs = sorted((r for r in rc if r["solver"] == s), key=lambda r: float(r["param"]))
                ax.loglog([float(r["param"]) for r in rs], _floor(float(r["value"]) for r in rs),
                          color=st["color"], marker=st["marker"], label=st["label"])
            ax.set_xlabel("accuracy parameter: tol, h [s] or ε [rad/s]")
            ax.set_ylabel(ylabel)
        axes[0].set_title("conservation (constant a, no friction)")
        axes[1].set_title(f"dissipation (zero drawn at {FLOOR:g})")
        axes[0].legend(loc="best", fontsize=6.5)
        style.save(fig, paths)
    return fig


def plot_apriori(samples: Rows, summary: Rows, paths: Iterable[str | os.PathLike] = ()):
    """Sampled states beyond p* (left, (q, p)) and the margin -sign(p) dp/dt against |p|/p* (right)."""
    import matplotlib

    pstar = {r["case"]: float(r["p_star"]) for r in summary}
    cases = list(dict.fromkeys(r["case"] for r in samples))
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, style.HEIGHT)
        axes = fig.subplots(1, 2)
        for k, case in enumerate(cases):
            rs = [r for r in samples if r["case"] == case]
            q = np.array([float(r["q"]) for r in rs])
            p = np.array([float(r["p"]) for r in rs])
            m = np.array([float(r["margin"]) for r in rs])
            color = f"C{k}"
            axes[0].scatter(q, p, s=2, color=color, alpha=0.5, lw=0, label=style.words(case))
            for sgn in (-1.0, 1.0):
                axes[0].axhline(sgn * pstar[case], color=color, ls="--", lw=0.8)
            axes[1].scatter(np.abs(p) / pstar[case], m, s=2, color=color, alpha=0.5, lw=0, label=style.words(case))
        axes[0].set_xlabel("q [rad]")
        axes[0].set_ylabel("p [rad/s]  (dashed: ±p*)")
        axes[0].set_xlim(0.0, 2.0 * math.pi)
        axes[0].set_title("sampled states with p² > p*²")
        axes[1].set_xlabel("|p| / p*")
        axes[1].set_ylabel("-sign(p) dp/dt  [1/s²]")
        axes[1].set_yscale("log")
        fr = min((float(r["fraction"]) for r in summary), default=math.nan)
        axes[1].set_title(f"margin > 0 on a fraction {fr:.6g} of samples")
        axes[1].legend(loc="best", fontsize=6.5, markerscale=3)
        style.save(fig, paths)
    return fig


def plot_siconos(rows: Rows, paths: Iterable[str | os.PathLike] = ()):
    """Siconos's error against the step h, one panel per form, one line per case, slope 1 drawn.

    Filled markers: the state error at the comparison time against the event solver; open markers:
    the Richardson-extrapolated difference of each pair of consecutive steps (drawn at the finer h).
    Errors that are round-off (an exactly reproduced stuck state) sit at ``FLOOR``.
    """
    import matplotlib

    forms = list(dict.fromkeys(r["form"] for r in rows))
    cases = list(dict.fromkeys(r["case"] for r in rows))
    colours = matplotlib.colormaps["tab10"]
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, 1.2 * style.HEIGHT)
        axes = np.atleast_1d(fig.subplots(1, max(len(forms), 1), sharey=True))
        for ax, form in zip(axes, forms):
            for i, case in enumerate(cases):
                rs = sorted((r for r in rows if r["form"] == form and r["case"] == case), key=lambda r: float(r["h"]))
                if not rs:
                    continue
                h = np.array([float(r["h"]) for r in rs])
                ax.loglog(h, _floor(float(r["err"]) for r in rs), "o-", ms=3.5, lw=1.0, color=colours(i % 10),
                          label=style.words(case) if ax is axes[0] else None)
                ax.loglog(h, _floor(float(r["extrapolated_diff"]) for r in rs), "o", ms=4, mfc="none",
                          color=colours(i % 10))
            hs = np.array(sorted({float(r["h"]) for r in rows if r["form"] == form}))
            errs = [float(r["err"]) for r in rows if r["form"] == form and float(r["h"]) == hs[-1]
                    and math.isfinite(float(r["err"])) and float(r["err"]) > 0]
            if errs and len(hs) > 1:
                c = float(np.exp(np.mean(np.log(errs)))) / hs[-1]
                ax.loglog(hs, c * hs, "k--", lw=0.9, label="slope 1" if ax is axes[0] else None)
            ax.set_title(f"Siconos, {form} form")
            ax.set_xlabel("step h [s]")
        axes[0].set_ylabel("max |Δq|, |Δp| vs event solver")
        axes[0].legend(loc="lower right", fontsize=6, ncol=2)
        style.save(fig, paths)
    return fig
