"""Figures of the continuity family: eps(delta) curves and the exit map along a curve of starts.

Inputs are table rows (lists of dicts, as ``nofall.families.validation.rows_from_columns`` returns them).
Units: q [rad], p [rad/s], t [s]; delta in the unit of the perturbed coordinate.
"""

from __future__ import annotations

import math
import os
import textwrap
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from nofall.figures import style

Rows = Sequence[Mapping[str, Any]]
DIRECTION_STYLE = {"q0": ("C0", "o", "δ in q0"), "p0": ("C1", "s", "δ in p0"), "t0": ("C2", "^", "δ in t0"),
                   "-q0": ("C9", "v", "−δ in q0"), "-p0": ("C4", "D", "−δ in p0"), "-t0": ("C5", "<", "−δ in t0")}
SIDE_STYLE = {-1: ("C0", "exit q = 0"), 1: ("C3", "exit q = π"), 0: ("k", "survived")}
JUMP_STYLE = {"side_change": ("k", "-"), "survivor": ("0.3", "--"), "tangency": ("C1", ":")}


def panel_title(state: str, events: str, width: int = 24) -> str:
    """The title of one eps(delta) panel: the state's name, then its base run's events wrapped to
    ``width`` characters, so that the titles of a row of narrow panels stay apart."""
    return style.words(state) + "\n" + textwrap.fill(f"({style.words(events)})", width)


def plot_eps_delta(rows: Rows, paths: Iterable[str | os.PathLike] = (), floor: float = 1e-11):
    """eps against delta on log axes, one panel per state, one line per perturbed coordinate."""
    import matplotlib

    states = list(dict.fromkeys(r["state"] for r in rows))
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, style.HEIGHT)
        axes = np.atleast_1d(fig.subplots(1, len(states), sharey=True))
        for ax, st in zip(axes, states):
            rs = [r for r in rows if r["state"] == st]
            d_all = np.array(sorted({float(r["delta"]) for r in rs}))
            ax.loglog(d_all, d_all, color="0.5", ls=":", lw=0.9, label="ε = δ")
            for d in dict.fromkeys(r["direction"] for r in rs):
                sub = sorted((r for r in rs if r["direction"] == d), key=lambda r: r["delta"])
                x = np.array([float(r["delta"]) for r in sub])
                y = np.array([float(r["eps"]) for r in sub])
                col, mk, lab = DIRECTION_STYLE.get(str(d), ("0.4", "x", str(d)))
                ax.loglog(x, np.maximum(y, floor), marker=mk, ms=3, color=col, label=lab)
                ex = np.array([float(r["exit_time_diff"]) for r in sub])
                if np.isfinite(ex).any():
                    ax.loglog(x, np.maximum(ex, floor), marker=mk, ms=2, color=col, ls="--", lw=0.7, mfc="none",
                              label=f"|Δ exit time|, {lab}")
            ax.axhline(floor, color="0.7", lw=0.6)
            ax.set_title(panel_title(st, str(rs[0].get("base_events", ""))), fontsize=6.5)
            ax.set_xlabel("δ")
        axes[0].set_ylabel(r"$\varepsilon(\delta) = \sup\,|x_\delta - x|$")
        axes[-1].legend(loc="lower right", fontsize=5.5)
        style.save(fig, paths)
    return fig


def plot_exit_map(rows: Rows, jumps: Rows, paths: Iterable[str | os.PathLike] = ()):
    """Exit time against the start s along the curve (colour: exit side), one panel per case; jumps marked."""
    import matplotlib

    cases = list(dict.fromkeys(r["case"] for r in rows))
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, style.HEIGHT * (1.0 if len(cases) <= 3 else 1.6))
        axes = np.atleast_1d(fig.subplots(1, len(cases), sharey=True))
        for ax, case in zip(axes, cases):
            rs = [r for r in rows if r["case"] == case]
            s = np.array([float(r["s"]) for r in rs])
            t = np.array([float(r["exit_time"]) for r in rs])
            side = np.array([int(float(r["side"])) for r in rs])
            if "horizon" in rs[0]:
                horizon = float(rs[0]["t0"]) + float(rs[0]["horizon"])
            else:
                horizon = np.nanmax(t) if np.isfinite(t).any() else 1.0
            for v, (col, lab) in SIDE_STYLE.items():
                m = side == v
                if m.any():
                    y = t[m] if v != 0 else np.full(m.sum(), horizon)
                    ax.plot(s[m], y, ".", ms=1.5 if v else 3, color=col, label=lab)
            seen = set()
            for j in (j for j in jumps if j["case"] == case):
                col, ls = JUMP_STYLE.get(str(j["kind"]), ("0.5", "-."))
                ax.axvline(float(j["s"]), color=col, ls=ls, lw=0.8,
                           label=f"jump: {style.words(str(j['kind']))}" if j["kind"] not in seen else None)
                seen.add(j["kind"])
            n = sum(1 for j in jumps if j["case"] == case)
            ax.set_title(f"{style.words(str(case))}: {n} jump{'s' if n != 1 else ''}", fontsize=7)
            ax.set_xlabel("s = q0 on p = c (q − π/2) [rad]")
            ax.set_xlim(0.0, math.pi)
        axes[0].set_ylabel("exit time [s] (survivors at the horizon)")
        axes[0].legend(loc="upper left", fontsize=5.5, markerscale=3)
        style.save(fig, paths)
    return fig
