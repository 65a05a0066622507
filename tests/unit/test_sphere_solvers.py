"""The spherical solver's batch, its rotational symmetry, inputs, and the regularised cross-check."""

from __future__ import annotations

import math

import numpy as np
import pytest

from nofall import Forcing
from nofall.science.sphere_validation import circular, regularized_rows, symmetry_rows
from nofall.sphere import PivotForcing, SphericalPendulum, rest_state, simulate_sphere, simulate_sphere_batch

PEND = SphericalPendulum(l=1.0, g=9.81, mu=0.5)


def test_the_batch_gives_the_single_runs_end_states():
    f = circular(8.0, 3.0)
    U = np.array([rest_state(th, ph) for th, ph in [(0.05, 0.0), (0.3, 0.2), (0.5, 2.0), (0.9, -1.0)]])
    b = simulate_sphere_batch(PEND, f, U, np.zeros_like(U), 0.0, 5.0, 1e-10)
    for i, u0 in enumerate(U):
        tr = simulate_sphere(PEND, f, u0, t1=5.0, rtol=1e-10)
        assert b["status"][i] == tr.status and b["fail_code"][i] == 0
        assert np.array_equal(b["u_end"][i], tr.u[-1]) and np.array_equal(b["v_end"][i], tr.v[-1])
        assert np.array_equal(b["exit_time"][i], tr.exit_time, equal_nan=True)
        assert np.array_equal(b["exit_azimuth"][i], tr.exit_azimuth, equal_nan=True)


@pytest.mark.parametrize("alpha", [0.7, 2.5])
def test_rotating_forcing_and_start_about_the_vertical_rotates_the_solution(alpha):
    (row,) = symmetry_rows(PEND, 8.0, 3.0, 0.3, 0.2, [alpha], t1=5.0)
    assert row["events"] == "release exit" and row["same_events"]
    assert row["max_event_time_diff"] <= 1e-9
    assert row["azimuth_diff"] <= 1e-8 and row["end_state_diff"] <= 1e-8


def test_the_regularised_solution_converges_to_the_event_solution():
    rows = regularized_rows(PEND, 8.0, 3.0, 0.3, 0.2, [1e-2, 1e-3, 1e-4], t1=0.8)
    assert rows[0]["events"] == "release"  # a stick, a release, then slip
    errs = [r["error"] for r in rows]
    assert errs[0] > 3 * errs[1] > 9 * errs[2] and errs[2] < 1e-2


@pytest.mark.parametrize("u0, v0, name", [
    ((0.0, 0.0, 1.0 + 1e-9), (0, 0, 0), "u0"), ((0.0, 0.6, 0.8), (0.0, 0.0, 0.1), "v0"),
    ((0.0, 0.6, -0.8), (0, 0, 0), "u0"), ((0.0, math.nan, 1.0), (0, 0, 0), "u0"), ((0, 0, 1), (0, math.inf, 0), "v0"),
    ((0.0, 1.0), (0, 0, 0), "u0"),
])
def test_a_start_off_the_sphere_or_off_its_tangent_plane_is_refused(u0, v0, name):
    with pytest.raises(ValueError, match=name):
        simulate_sphere(PEND, circular(8.0, 3.0), u0, v0, t1=1.0)


@pytest.mark.parametrize("u0, v0, name", [
    ((0.0, 0.0, 1.0 + 1e-9), (0, 0, 0), "U0"), ((0.0, 0.6, 0.8), (0.0, 0.0, 0.1), "V0"),
    ((0.0, 0.6, -0.8), (0, 0, 0), "U0"), ((0.0, math.nan, 1.0), (0, 0, 0), "U0"), ((0, 0, 1), (0, math.inf, 0), "V0"),
    ((0.0, 0.0, 1.0 + 0.9e-12), (0.0, 0.0, 0.0), None), ((0.0, 0.6, 0.8), (0.0, 0.9e-12, 0.0), None),
])
def test_a_batch_refuses_its_first_bad_start_by_row_with_the_single_run_message(u0, v0, name):
    U = np.array([rest_state(0.3, 0.2), rest_state(0.4, 1.0), u0, (0.0, 0.0, 2.0)], dtype=float)
    V = np.array([(0, 0, 0), (0, 0, 0), v0, (0, 0, 0)], dtype=float)
    row = 2
    if name is None:  # within the tolerances (if barely): accepted, so the last row is the first refused
        name, u0, v0, row = "U0", U[3], V[3], 3
    with pytest.raises(ValueError) as single:
        simulate_sphere(PEND, circular(8.0, 3.0), u0, v0, t1=1.0)
    with pytest.raises(ValueError, match=rf"{name}\[{row}\]") as batch:
        simulate_sphere_batch(PEND, circular(8.0, 3.0), U, V, 0.0, 1.0)
    assert str(batch.value) == str(single.value).replace("u0", f"U0[{row}]").replace("v0", f"V0[{row}]")


def test_the_pivot_forcing_period_is_common_to_both_components_and_bad_components_are_refused():
    f = PivotForcing(Forcing.harmonic(1.0, 2.0), Forcing.harmonic(1.0, 3.0))
    assert f.period() == pytest.approx(2 * math.pi)
    with pytest.raises(ValueError, match="constant"):
        PivotForcing(Forcing.constant(1.0), Forcing.constant(0.0)).period()
    with pytest.raises(ValueError, match=r"PivotForcing\.y"):
        PivotForcing(Forcing.constant(1.0), 3.0)
    with pytest.raises(ValueError, match="t1"):
        simulate_sphere(PEND, f, (0, 0, 1.0), t0=1.0, t1=0.5)


def test_a_run_that_hits_the_step_cap_fails_without_nan():
    tr = simulate_sphere(PEND, circular(8.0, 3.0), rest_state(0.05, 0.0), t1=5.0, max_steps=20)
    assert tr.status == "failed" and "max_steps" in tr.message
    assert np.all(np.isfinite(tr.u)) and np.all(np.isfinite(tr.v))


def test_passing_close_to_rest_without_stopping_is_cheap_and_continuous_in_the_miss_distance():
    pend = SphericalPendulum(1.0, 9.81, 0.05)  # tan 0.5 > mu: the rod cannot stick at theta = 0.5
    zero = PivotForcing(Forcing.constant(0.0), Forcing.constant(0.0))
    th = 0.5
    u0, e_th, e_ph = rest_state(th, 0.0), np.array([math.cos(th), 0.0, -math.sin(th)]), np.array([0.0, 1.0, 0.0])
    flat = simulate_sphere(pend, zero, u0, -1.5 * e_th, 0.0, 5.0, rtol=1e-10)
    assert [k for _, k in flat.events] == ["stop", "exit"]  # in the plane it stops and falls back
    for d in (1e-9, 1e-7, 1e-5):
        tr = simulate_sphere(pend, zero, u0, -1.5 * e_th + d * e_ph, 0.0, 5.0, rtol=1e-10)
        assert [k for _, k in tr.events] == ["exit"] and tr.stats["n_steps"] < 1000
        assert np.linalg.norm(tr.v, axis=1).min() < 1e3 * d  # it did come that close to rest
        assert abs(tr.exit_time - flat.exit_time) <= 1e-8
        assert tr.exit_azimuth / d == pytest.approx(2.597, rel=2e-3)  # the miss sets the side it falls to


@pytest.mark.parametrize("t0", [1e12, 1e15])
def test_a_time_origin_too_far_for_doubles_is_refused_not_skipped(t0):
    # near t = 1e15 the doubles are 0.125 s apart: no step could advance t, and the run would report its
    # start as its state at t1; the planar solver's resolution limit applies (core.limits.check_time_resolution)
    with pytest.raises(ValueError, match="double precision cannot resolve the dynamics"):
        simulate_sphere(PEND, circular(8.0, 3.0), rest_state(0.3, 0.0), [0.0, 0.5, 0.0], t0=t0, t1=t0 + 1.0)
    with pytest.raises(ValueError, match="double precision cannot resolve the dynamics"):
        simulate_sphere_batch(PEND, circular(8.0, 3.0), [rest_state(0.3, 0.0)], [[0.0, 0.0, 0.0]], t0, t0 + 1.0)


@pytest.mark.parametrize("kw, name", [({"rtol": 1e-300}, "rtol"), ({"rtol": 1e-10, "atol": 1e-40}, "atol"),
                                      ({"t0": 2e9, "t1": 2e9 + 1e-3}, "t0")])
def test_tolerances_and_times_outside_the_planar_limits_are_refused_by_name(kw, name):
    with pytest.raises(ValueError, match=name):
        simulate_sphere(PEND, circular(8.0, 3.0), rest_state(0.3, 0.0), **{"t1": kw.get("t0", 0.0) + 1.0, **kw})


def test_a_run_that_hits_the_event_cap_fails_without_nan():
    lin = PivotForcing(Forcing.harmonic(8.0, 3.0), Forcing.constant(0.0))
    u0 = np.array([math.cos(1.4435077345087748), 0.0, math.sin(1.4435077345087748)])  # the planar orbit's rest
    free = simulate_sphere(PEND, lin, u0, t0=0.25477995014050275, t1=8.0, rtol=1e-12)
    assert free.status == "survived" and len(free.events) > 3  # it sticks and releases twice a period
    tr = simulate_sphere(PEND, lin, u0, t0=0.25477995014050275, t1=8.0, rtol=1e-12, max_events=3)
    assert tr.status == "failed" and "max_events" in tr.message and len(tr.events) == 3
    assert np.all(np.isfinite(tr.u)) and np.all(np.isfinite(tr.v))
