"""The sphere's sweep over (mu, A/g): grid points, the horizon check, the config checks, numbers, figure."""

from __future__ import annotations

import math
import re

import pytest
from support.sphere import KEY, section

from nofall.families import sphere_sweeps as fs
from nofall.science import sphere_sweeps as S
from nofall.sphere import SphericalPendulum

PEND = {"l": 1.0, "g": 9.81}


def _pend(mu: float) -> SphericalPendulum:
    return SphericalPendulum(1.0, 9.81, mu)


@pytest.fixture(scope="module")
def points():
    """A rest point (A = 0.2 g < mu g) and a moving one (A = g), each with a cheap subdivision."""
    rest = S.run_point(_pend(0.8), "linear", 0.2, 3.0, 4.0, 1e-4, 1e-10, 4, (6.0, 12.0))
    moving = S.run_point(_pend(0.5), "circular", 1.0, 3.0, 4.0, 1e-4, 1e-10, 4, (6.0, 12.0))
    return rest, moving


def test_a_rest_point_is_a_permanent_equilibrium_at_every_horizon(points):
    (row, hz), _ = points
    assert list(row) == list(S.COLUMNS) and row["survivor_class"] == "permanent_equilibrium"
    assert [h["horizon"] for h in hz] == [6.0, 12.0] and all(h["survived"] and h["t_up"] == h["horizon"] for h in hz)
    assert all(h["survivor_class"] == "permanent_equilibrium" for h in hz)
    assert math.isnan(row["cone_theta"])  # linear forcing: no cone


def test_a_point_above_mu_g_has_its_cone_and_a_horizon_check(points):
    _, (row, hz) = points
    assert row["mu_sup_over_g"] == pytest.approx(0.5) and row["cone_theta"] > 0.0 and row["cone_max_multiplier"] > 1.0
    assert row["survivor_class"] in ("periodic", "finite_horizon") and row["n_cells"] >= 1
    assert len(hz) == 2 and all(list(h) == list(S.HORIZON_COLUMNS) for h in hz)
    # an unstable survivor located to a cell of 1e-4 leaves any orbit long before 12 s: survival is not claimed
    assert all(h["t_up"] <= h["horizon"] for h in hz) and not hz[-1]["survived"]


def test_a_subdivision_that_cannot_decide_is_recorded_not_raised(monkeypatch):
    def fails(*args, **kwargs):
        raise RuntimeError("sampling too coarse")

    monkeypatch.setattr(S, "wazewski_sphere", fails)
    row, hz = S.run_point(_pend(0.3), "linear", 0.6, 3.0, 4.0, 1e-4, 1e-10, 4, (6.0,))
    assert row["survivor_class"] == "none" and row["located"] == "error" and "sampling too coarse" in row["reason"]
    assert hz == [] and list(row) == list(S.COLUMNS)


def test_chunks_are_one_per_forcing_and_mu_and_a_bad_chunk_is_refused():
    sec = section(sweeps={"forcings": ["linear", "circular"], "mus": [0.3, 0.8]})
    assert S.grid(sec["sweeps"]) == [("linear", 0.3), ("linear", 0.8), ("circular", 0.3), ("circular", 0.8)]
    assert fs.n_chunks(sec) == 4
    with pytest.raises(ValueError, match=re.escape("chunk must lie in [0, 4)")):
        S.run_chunk(PEND, sec["sweeps"], 4)


@pytest.mark.parametrize("over, key", [
    ({"tol": 1e-11, "rtol": 1e-12}, "sphere.sweeps.tol"),
    ({"horizons": [5.0], "t1": 8.0, "t1_max": 8.0}, "sphere.sweeps.horizons"),
    ({"horizons": [10.0], "t1": 8.0, "t1_max": 12.0}, "sphere.sweeps.horizons"),
    ({"t1": 8.0, "t1_max": 6.0}, "sphere.sweeps.t1_max"),
])
def test_sweep_cross_key_errors_name_the_key(over, key):
    with pytest.raises(ValueError, match=re.escape(key)):
        fs.check_section(section(sweeps=over))


def _row(kind, mu, ratio, cls, motion=math.nan, located="survivor_sample", cone_diff=math.nan, cone_theta=math.nan,
         m1=math.nan, orbit_kind="", m2=math.nan, cell=0.1, horizon=8.0):
    return {"forcing": kind, "mu": str(mu), "amp_over_g": str(ratio), "survivor_class": cls, "orbit_motion": str(motion),
            "orbit_multiplier_2": str(m2), "cell_size": str(cell), "horizon": str(horizon),
            "located": located, "cone_theta_diff": str(cone_diff), "cone_theta": str(cone_theta),
            "cone_max_multiplier": "534.0", "orbit_multiplier_1": str(m1), "orbit_kind": orbit_kind}


def test_the_sweep_numbers_count_classes_near_rests_cones_and_horizons():
    rows = [_row("linear", 0.8, 0.2, "permanent_equilibrium"),
            _row("linear", 0.3, 0.2, "periodic", motion=1e-10, m1=1.0, orbit_kind="slip"),
            _row("linear", 0.5, 1.0, "periodic", motion=0.2, m1=234.9, orbit_kind="stick_slip", m2=3.9,
                 cell=0.0112),
            _row("circular", 0.3, 1.0, "finite_horizon", located="unresolved_jump", cone_theta=0.4),
            _row("circular", 0.5, 1.0, "periodic", motion=0.5, cone_diff=3e-13, cone_theta=0.4, m1=641.6,
                 orbit_kind="slip", m2=641.6, cell=8e-11, horizon=10.1),
            _row("circular", 0.8, 1.4, "none", located="error", cone_theta=0.6)]
    hz = [{"horizon": str(T), "survived": str(s), "t_up": str(t), "survivor_class": c, "class_at_t1": c1}
          for T in (20.0, 80.0)
          for s, t, c, c1 in ((True, T, "permanent_equilibrium", "permanent_equilibrium"),
                              (False, 8.4, "finite_horizon", "periodic"))]
    out = fs.numbers(rows, hz, section(sweeps={"horizons": [80.0, 20.0]}))
    assert all(KEY.match(k) for k in out)
    assert out["sweep_points"] == 6 and out["sweep_linear_points"] == 3 and out["sweep_linear_periodic"] == 2
    assert out["sweep_linear_near_rest"] == 1 and out["sweep_linear_moving_orbits"] == 1
    assert out["sweep_linear_stick_slip"] == 1 and out["sweep_linear_multiplier_max"] == 234.9
    assert out["sweep_linear_rest_region"] == 2 and out["sweep_linear_rest_region_equilibria"] == 1
    assert out["sweep_circular_errors"] == 1 and out["sweep_circular_unresolved"] == 1
    assert out["sweep_cone_points"] == 3 and out["sweep_cone_shadowed"] == 1 and out["sweep_cone_all_unstable"] is True
    assert out["sweep_horizons"] == "20, 80" and out["sweep_horizon_runs"] == 2
    assert out["sweep_horizon_first_survived"] == 1 and out["sweep_horizon_last_changed"] == 1
    assert out["sweep_horizon_last_all_rest"] is True and out["sweep_fall_time_max"] == 8.4
    assert (out["sweep_linear_at_tol"], out["sweep_circular_at_tol"]) == (0, 1)
    assert (out["sweep_linear_raised"], out["sweep_circular_raised"]) == (0, 1)
    floor = (100.0 * 1e-12) ** (math.log(3.9) / math.log(234.9))  # the default rtol
    assert out["sweep_linear_floor_ratio_min"] == pytest.approx(0.0112 / floor)
    assert "sweep_circular_floor_ratio_max" not in out  # equal moduli at the cone: no floor above h


def test_the_class_diagram_writes_pdf_and_png(tmp_path):
    from nofall.figures import sphere_sweeps as fig

    rows = [_row("linear", 0.8, 0.2, "permanent_equilibrium"), _row("circular", 0.3, 0.2, "periodic", motion=1e-10)]
    paths = [tmp_path / "s.pdf", tmp_path / "s.png"]
    fig.plot_class_diagrams(rows, paths)
    assert all(p.stat().st_size > 1000 for p in paths)
    with pytest.raises(ValueError, match="rows must not be empty"):
        fig.plot_class_diagrams([], [])
