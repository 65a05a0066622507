"""Figures of the Ważewski family: exit maps, survivor trajectories, the family from disjoint lines.

Inputs are the tables of results/wazewski/ as ``nofall.core.io.read_table`` columns (or rows). Units: s and
q [rad] (q = 0, pi horizontal), p [rad/s], t [s]. Exit side colours: left (q = 0) blue, right
(q = pi) red, survived to the horizon black.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Mapping, Sequence

import numpy as np

from nofall.figures import style

if TYPE_CHECKING:
    from matplotlib.artist import Artist

SIDE_COLOURS = {-1: "#1f77b4", 1: "#d62728", 0: "black"}
SIDE_LABELS = {-1: "exits through q = 0", 1: "exits through q = π", 0: "survives to the horizon"}


def _select(cols: Mapping[str, np.ndarray], name: str) -> dict[str, np.ndarray]:
    keep = np.asarray(cols["name"]) == name
    return {k: np.asarray(v)[keep] for k, v in cols.items()}


def exit_maps_figure(exit_maps: Mapping[str, np.ndarray], survivors: Sequence[Mapping], labels: Mapping[str, str] | None = None):
    """(1) Exit time against s per case, coloured by exit side; the survivor's s marked."""
    import matplotlib

    labels = dict(labels or {})
    with matplotlib.rc_context(style.rcparams()):
        n = len(survivors)
        fig = style.new_figure(style.WIDTH_DOUBLE, 2.3)
        axes = fig.subplots(1, n, squeeze=False)[0]
        for ax, row in zip(axes, survivors):
            m = _select(exit_maps, row["name"])
            horizon, t0 = float(row["horizon"]), float(row["t0"])
            side = m["side"].astype(int)
            t = np.where(side == 0, t0 + horizon, m["exit_time"]) - t0
            for sd in (-1, 1, 0):
                k = side == sd
                if np.any(k):
                    ax.plot(m["s"][k], t[k], ".", ms=2.0, color=SIDE_COLOURS[sd], label=SIDE_LABELS[sd])
            if row["interval_lo"] == row["interval_lo"]:  # not NaN: a surviving interval
                ax.axvspan(row["interval_lo"], row["interval_hi"], color="0.85", zorder=0, label="surviving interval")
            ax.axvline(row["s"], color="0.3", lw=0.8, ls="--")
            ax.plot([row["s"]], [min(float(row["t_survived"]) - t0, horizon)], "*", color="#2ca02c", ms=8,
                    label="survivor", zorder=5)
            ax.set_xlim(0.0, math.pi)
            ax.set_ylim(0.0, 1.05 * horizon)
            ax.set_xlabel("start $s$ on the curve [rad]")
            ax.set_title(labels.get(row["name"], row["name"]))
        axes[0].set_ylabel("exit time $t - t_0$ [s]")
        # one legend for all panels, below them, so that it hides no survivor
        entries: dict[str, Artist] = {}
        for ax in axes:
            for h, lab in zip(*ax.get_legend_handles_labels()):
                entries.setdefault(lab, h)
        fig.legend(list(entries.values()), list(entries), loc="outside lower center", ncol=len(entries), fontsize=6)
    return fig


def _strip(ax, slope_offsets, p_lim):
    ax.axvspan(-0.5, 0.0, color="0.92", zorder=0)
    ax.axvspan(math.pi, math.pi + 0.5, color="0.92", zorder=0)
    q = np.linspace(0.0, math.pi, 50)
    for i, (c, b) in enumerate(slope_offsets):
        ax.plot(q, c * (q - 0.5 * math.pi) + b, color="0.5", lw=0.8, ls=":", label="curve σ" if i == 0 else None)
    ax.set_xlim(-0.15, math.pi + 0.15)
    ax.set_ylim(-p_lim, p_lim)
    ax.set_xlabel("$q$ [rad]")
    ax.set_ylabel("$p$ [rad/s]")


def survivors_figure(trajectories: Mapping[str, np.ndarray], survivors: Sequence[Mapping], labels: Mapping[str, str] | None = None):
    """(2) Survivor trajectories in the strip 0 <= q <= pi with their curves, and q(t)."""
    import matplotlib

    labels = dict(labels or {})
    colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2"]
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, 2.8)
        ax_phase, ax_q = fig.subplots(1, 2)
        p_lim = 0.5
        for i, row in enumerate(survivors):
            tr = _select(trajectories, row["name"])
            col = colours[i % len(colours)]
            lab = labels.get(row["name"], row["name"])
            ax_phase.plot(tr["q"], tr["p"], color=col, lw=0.8, label=lab)
            ax_phase.plot([row["q0"]], [row["p0"]], "o", color=col, ms=3)
            ax_q.plot(tr["t"], tr["q"], color=col, lw=0.8, label=f"{lab} ({row['kind']})")
            p_lim = max(p_lim, 1.1 * float(np.max(np.abs(tr["p"]))))
        _strip(ax_phase, sorted({(float(r["slope"]), float(r["offset"])) for r in survivors}), min(p_lim, 8.0))
        ax_phase.legend(loc="upper left", fontsize=6)
        ax_q.axhline(0.0, color="k", lw=0.6)
        ax_q.axhline(math.pi, color="k", lw=0.6)
        ax_q.axhline(0.5 * math.pi, color="0.6", lw=0.5, ls=":")
        ax_q.set_ylim(-0.1, math.pi + 0.1)
        ax_q.set_xlabel("$t$ [s]")
        ax_q.set_ylabel("$q$ [rad]")
        ax_q.legend(loc="lower left", fontsize=6)
    return fig


def family_figure(trajectories: Mapping[str, np.ndarray], family: Sequence[Mapping]):
    """(4) Survivors of nested disjoint lines: one row of panels per family (phase strip, q(t))."""
    import matplotlib

    names = list(dict.fromkeys(r["name"] for r in family))
    with matplotlib.rc_context(style.rcparams()):
        fig = style.new_figure(style.WIDTH_DOUBLE, 2.5 * len(names))
        axes = fig.subplots(len(names), 2, squeeze=False)
        for (ax_phase, ax_q), name in zip(axes, names):
            rows = [r for r in family if r["name"] == name]
            tr_all = _select(trajectories, name)
            cmap = matplotlib.colormaps["viridis"]
            p_lim = 0.5
            for j, row in enumerate(rows):
                col = cmap(j / max(1, len(rows) - 1) * 0.9)
                k = tr_all["index"] == j
                ax_phase.plot(tr_all["q"][k], tr_all["p"][k], color=col, lw=0.7)
                ax_phase.plot([row["q0"]], [row["p0"]], "o", color=col, ms=3)
                ax_q.plot(tr_all["t"][k], tr_all["q"][k], color=col, lw=0.7,
                          label=f"b = {_signed(float(row['offset']))} ({row['kind']})")
                p_lim = max(p_lim, 1.1 * float(np.max(np.abs(tr_all["p"][k]))))
            _strip(ax_phase, [(float(r["slope"]), float(r["offset"])) for r in rows], min(p_lim, 8.0))
            ax_phase.set_title(f"{style.words(name)}: $\\mu = {float(rows[0]['mu']):g}$, "
                               f"{style.forcing_formula(str(rows[0]['forcing']))}", fontsize=7)
            ax_q.axhline(0.0, color="k", lw=0.6)
            ax_q.axhline(math.pi, color="k", lw=0.6)
            ax_q.set_ylim(-0.1, math.pi + 0.1)
            ax_q.set_xlabel("$t$ [s]")
            ax_q.set_ylabel("$q$ [rad]")
            ax_q.legend(loc="lower left", fontsize=5.5, ncol=2)
    return fig


def _signed(b: float) -> str:
    """An offset with its sign for a legend (``+0.3``, ``-0.6``), zero as ``0``."""
    return f"{b:+.2g}" if b else "0"


def save_figure(fig, paths) -> None:
    """Save atomically and deterministically (``nofall.figures.style.save``)."""
    style.save(fig, paths)
