"""Layout of the paper's figures: every text inside the figure, no two titles or tick labels of a row on
top of each other, no raw identifier (an underscore) in any text, and no zero drawn on a log axis."""

from __future__ import annotations

import itertools
import math
import re

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.text import Text

from nofall.figures import classes, continuity, friction, style, sweeps, validation, wazewski

#: The sweeps of config/config.yaml: the widest overview figure the paper draws.
SWEEP_NAMES = ("harmonic_w1", "harmonic_w3", "harmonic_w8", "multiharmonic", "random_smooth", "flat_constant",
               "flat_biased")
#: The orbit cases of config/config.yaml (validation.orbit.cases).
ORBIT_CASES = ("stop_and_stick", "reversal", "normal_flip", "flat_stick", "near_flat_stick")


def renderer(fig):
    """The Agg renderer of ``fig``, drawn once (the constrained layout is fixed by the first draw)."""
    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig).draw()
    return fig.canvas.get_renderer()


def drawn_texts(fig) -> list[tuple[str, object]]:
    """(text, window extent in pixels) of every visible, non-empty text of ``fig``."""
    r = renderer(fig)
    return [(t.get_text(), t.get_window_extent(r)) for t in fig.findobj(Text)
            if t.get_visible() and t.get_text().strip()]


def identifiers(fig) -> list[str]:
    """Drawn texts with an underscore outside TeX math (a raw identifier such as ``harmonic_w1``)."""
    return [s for s, _ in drawn_texts(fig) if "_" in re.sub(r"\$[^$]*\$", "", s)]


def outside(fig) -> list[float]:
    """How far [inch] the drawn artists reach beyond the figure's left, bottom, right and top edges (if at all)."""
    tight = fig.get_tightbbox(renderer(fig))  # inches; tick labels only where ticks are drawn
    w, h = fig.get_size_inches()
    over = [-tight.x0, -tight.y0, tight.x1 - w, tight.y1 - h]
    return [round(x, 3) for x in over if x > 1e-3]


def overlapping(extents) -> list[tuple[int, int]]:
    return [(i, j) for (i, a), (j, b) in itertools.combinations(enumerate(extents), 2) if a.overlaps(b)]


def sweep_rows(n_mu: int = 11, n_amp: int = 16) -> list[dict]:
    kinds = ("equilibrium", "moving", "boundary")
    return [{"mu": 0.2 * i, "amp_over_g": 0.2 * j, "kind": kinds[(i + j) % 3], "status": "ok", "found": True,
             "reached_horizon": (i + j) % 4 != 0, "confirmed": (i * j) % 5 != 1, "min_margin": 0.1 * (i % 7),
             "survival_fraction": 0.05 * (j % 9), "survivor_class": "finite_horizon", "family": "harmonic"}
            for i in range(n_mu) for j in range(n_amp)]


def test_sweep_titles_are_readable_names():
    assert sweeps.sweep_title("harmonic_w3") == "harmonic\n$\\omega=3$"
    assert sweeps.sweep_title("harmonic_w2p5", two_lines=False) == "harmonic, $\\omega=2.5$"
    assert sweeps.sweep_title("random_smooth") == "random\nsmooth"
    assert sweeps.sweep_title("multiharmonic") == "multi-\nharmonic"
    assert sweeps.sweep_title("flat_biased", two_lines=False) == "flat biased"
    assert all("_" not in sweeps.sweep_title(n, two) for n in SWEEP_NAMES for two in (True, False))


def test_the_sweeps_overview_has_separate_readable_column_titles():
    fig = sweeps.plot_overview({name: sweep_rows(3, 4) for name in SWEEP_NAMES})
    assert identifiers(fig) == []
    assert outside(fig) == []
    titles = [ax.title.get_window_extent(renderer(fig)) for ax in fig.axes if ax.get_title()]
    assert len(titles) == len(SWEEP_NAMES) and overlapping(titles) == []


def test_the_class_phase_figure_and_the_phase_diagram_print_no_identifier():
    for fig in (classes.class_phase_figure({name: sweep_rows(4, 5) for name in SWEEP_NAMES}),
                sweeps.plot_phase_diagram([{**r, "sweep": "harmonic_w1"} for r in sweep_rows(4, 5)])):
        assert identifiers(fig) == [] and outside(fig) == []


def test_the_orbit_error_labels_stay_inside_the_figure_and_apart():
    rows = [{"case": c, "solver": s, "error": 10.0 ** -(3 + k), "event_time_error": 0.0 if c == "flat_stick" else 1e-6,
             "events_agree": True, "status": "ok", "status_exact": "ok"}
            for c in ORBIT_CASES for k, s in enumerate(("event", "reference", "timestep", "regularized"))]
    fig = validation.plot_orbit_errors(rows)
    assert outside(fig) == []
    r = renderer(fig)
    for ax in fig.axes:
        labels = [t.get_window_extent(r) for t in ax.get_xticklabels() if t.get_text()]
        assert len(labels) == len(ORBIT_CASES) and overlapping(labels) == []
        assert all("_" not in t.get_text() for t in ax.get_xticklabels())
    assert overlapping([ax.title.get_window_extent(r) for ax in fig.axes]) == []


@pytest.mark.parametrize("widths", [(0.3, 1e-4, 0.0), (0.0, 0.0, 0.0)])
def test_the_horizon_study_marks_zero_widths_instead_of_drawing_them_at_a_floor(widths):
    rows = [{"sweep": "h", "mu": 1.0, "amp_over_g": 1.2, "horizon": T, "survivor_class": "finite_horizon",
             "interval_width": w} for T, w in zip((20.0, 40.0, 80.0), widths)]
    rows += [{**r, "amp_over_g": 0.6, "interval_width": 0.5} for r in rows]
    fig = classes.horizon_figure(rows)
    ax = fig.axes[1]
    assert ax.get_yscale() == "log"
    lines = [ln for ln in ax.get_lines() if ln.get_marker() != "$0$"]
    drawn = np.concatenate([np.asarray(ln.get_ydata(), dtype=float) for ln in lines])
    # every width drawn on the axis is a positive width of the table; zeros are not on the axis
    assert set(drawn[np.isfinite(drawn)]) == {w for r in rows if (w := r["interval_width"]) > 0.0}
    zeros = [ln for ln in ax.get_lines() if ln.get_marker() == "$0$"]
    assert sum(len(ln.get_xdata()) for ln in zeros) == sum(1 for w in widths if w == 0.0)
    assert outside(fig) == [] and not math.isnan(ax.get_ylim()[0])


#: The states of config/config.yaml (continuity.eps_delta) with their base runs' events, as eps_delta.csv has them.
EPS_STATES = (("smooth_slip", "none"), ("stick_slip", "stick=5 release=6"),
              ("exit", "cross=1 normal_flip=1 exit_left=1"), ("edge_stop", "none"), ("tangential_release", "none"))


def test_the_eps_delta_panel_titles_are_words_and_stay_apart():
    rows = [{"state": st, "base_events": ev, "direction": d, "delta": 10.0 ** -k, "eps": 10.0 ** -k,
             "exit_time_diff": math.nan} for st, ev in EPS_STATES for d in ("q0", "-q0") for k in range(1, 9)]
    fig = continuity.plot_eps_delta(rows)
    assert identifiers(fig) == [] and outside(fig) == []
    titles = [ax.title.get_window_extent(renderer(fig)) for ax in fig.axes if ax.get_title()]
    assert len(titles) == len(EPS_STATES) and overlapping(titles) == []
    assert continuity.panel_title("exit", "normal_flip=1") == "exit\n(normal flip=1)"


def test_the_exit_map_titles_and_jump_labels_are_words():
    rows = [{"case": c, "s": s, "exit_time": 1.0 + s, "side": -1 if s < 1.5 else 1}
            for c in ("survivors", "strong_forcing", "steep_curve") for s in np.linspace(0.0, 3.0, 7)]
    jumps = [{"case": "strong_forcing", "s": 1.5, "kind": "side_change"}]
    fig = continuity.plot_exit_map(rows, jumps)
    assert identifiers(fig) == []
    assert [ax.get_title() for ax in fig.axes] == ["survivors: 0 jumps", "strong forcing: 1 jump", "steep curve: 0 jumps"]


def test_a_forcing_spec_prints_as_a_formula():
    assert style.forcing_formula("harmonic:amplitude=8.0,omega=3.0") == r"$a = 8\,\sin(3\,t)$"
    assert style.forcing_formula("constant:a=3.0") == "$a = 3$"
    assert style.forcing_formula("random_smooth:amplitude=1.0,max_omega=5.0") == "random smooth"


def test_the_family_figure_prints_names_and_forcings_as_words():
    family, cols = [], {"name": [], "index": [], "t": [], "q": [], "p": []}
    for name in ("moving_family", "held_family"):
        for j, b in enumerate((-0.3, 0.0, 0.3)):
            family.append({"name": name, "mu": 0.5, "forcing": "harmonic:amplitude=8.0,omega=3.0", "slope": 1.0,
                           "offset": b, "q0": 1.5 + b, "p0": b, "kind": "moving"})
            t = np.linspace(0.0, 5.0, 20)
            cols["name"] += [name] * 20
            cols["index"] += [j] * 20
            cols["t"] += list(t)
            cols["q"] += list(1.5 + b + 0.1 * np.sin(t))
            cols["p"] += list(0.1 * np.cos(t))
    fig = wazewski.family_figure({k: np.asarray(v) for k, v in cols.items()}, family)
    assert identifiers(fig) == []
    assert fig.axes[0].get_title() == r"moving family: $\mu = 0.5$, $a = 8\,\sin(3\,t)$"
    labels = [t.get_text() for t in fig.axes[1].get_legend().get_texts()]
    assert labels == ["b = -0.3 (moving)", "b = 0 (moving)", "b = +0.3 (moving)"]


def test_a_coulomb_law_is_labelled_without_a_shape_exponent():
    assert friction.law_label({"name": "coulomb", "mu_s": 0.5, "mu_d": 0.5, "delta": 2.0}) == "Coulomb"
    assert friction.law_label({"name": "gauss", "mu_s": 0.5, "mu_d": 0.3, "delta": 2.0}) == r"gauss ($\delta$=2)"


def test_the_class_legend_names_each_class_at_the_strength_of_its_evidence():
    assert classes.CLASS_LABELS[1] == "numerically closed periodic orbit"
    assert classes.CLASS_LABELS[2] == "lying flat to round-off"
    assert all("_" not in lab for lab in classes.CLASS_LABELS)
