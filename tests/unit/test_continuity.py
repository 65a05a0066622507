"""Continuous dependence checks (nofall.science.continuity): eps(delta), slopes, the exit-map jumps."""

from __future__ import annotations

import math

import numpy as np
import pytest

from nofall import Forcing, Pendulum, simulate
from nofall.families import continuity as continuity_family
from nofall.science import continuity as C
from nofall.science.wazewski import LinearCurve


def test_distance_of_a_run_to_itself_is_zero_and_to_a_shifted_start_is_delta():
    pend, f = Pendulum(mu=0.1), Forcing.constant(0.0)
    a = simulate(pend, f, 0.8, 2.5, 0.0, 0.5, rtol=1e-12, atol=1e-12, max_step=5e-4)
    assert C.trajectory_distance(pend, f, a, a)["sup_distance"] == 0.0
    b = simulate(pend, f, 0.8, 2.5 + 1e-6, 0.0, 0.5, rtol=1e-12, atol=1e-12, max_step=5e-4)
    d = C.trajectory_distance(pend, f, a, b)
    # the sup includes t0, where the distance is exactly delta; slip amplifies by a finite factor
    assert 1e-6 * (1 - 1e-6) <= d["sup_distance"] < 1e-4


def test_smooth_slip_is_lipschitz_with_slope_one():
    # mu = 0.1 slip without events: the flow is smooth, eps = K delta + O(delta^2) + solver error 1e-12;
    # the fitted slope over delta in [1e-8, 1e-3] is 1 within 0.01 (measured 1.0000)
    pend, f = Pendulum(mu=0.1), Forcing.constant(0.0)
    deltas = [1e-3, 1e-5, 1e-7]
    rows, base = C.eps_delta(pend, f, 0.8, 2.5, 0.0, 0.6, deltas, ("q0", "p0", "t0"))
    assert base.events == [] and base.status == "survived"
    for d, s in C.slopes_by_direction(rows, 1e-11).items():
        assert s["slope"] == pytest.approx(1.0, abs=0.01), d
        assert 1.0 <= s["max_ratio"] < 50.0


def test_sticking_absorbs_a_velocity_kick_and_a_time_shift():
    # a start at rest inside the stick set under harmonic forcing: a kick p0 + delta dies out in the
    # next stick (the end gap is tiny compared with delta); shifting t0 changes nothing at all
    pend, f = Pendulum(mu=1.0), Forcing.harmonic(9.0, 8.0)
    rows, base = C.eps_delta(pend, f, 1.686, 0.0, 0.0, 2.0, [1e-4], ("p0", "t0"))
    by = {r["direction"]: r for r in rows}
    assert by["p0"]["final_ratio"] < 1e-3
    assert by["t0"]["eps"] < 1e-12


def test_exit_regime_compares_on_the_common_interval_and_reports_exit_time_differences():
    pend, f = Pendulum(mu=0.2), Forcing.constant(0.0)
    rows, base = C.eps_delta(pend, f, 1.0, 1.5, 0.0, 1.5, [1e-6], ("t0",))
    r = rows[0]
    assert base.status == "exit_left" and r["status"] == "exit_left"
    # constant forcing: a t0 shift is a pure time shift of the solution, so the exit moves by delta
    # (to round-off of the event location, 1e-12)
    assert r["exit_time_diff"] == pytest.approx(1e-6, abs=1e-11)
    assert r["t_hi"] <= min(base.exit_time, base.exit_time + 1e-6)


def test_bad_deltas_and_directions_are_rejected():
    pend, f = Pendulum(mu=0.2), Forcing.constant(0.0)
    with pytest.raises(ValueError, match="delta"):
        C.eps_delta(pend, f, 1.0, 1.5, 0.0, 0.2, [0.0])
    with pytest.raises(ValueError, match="direction"):
        C.perturbed_start(1.0, 0.0, 0.0, "l", 1e-3)


def test_fit_slope_recovers_a_power_law_and_ignores_the_floor():
    d = np.logspace(-10, -1, 10)
    eps = 3.0 * d**0.5
    eps[d < 1e-8] = 1e-13  # below the floor
    assert C.fit_slope(d, eps, 1e-12) == pytest.approx(0.5, abs=1e-12)
    assert math.isnan(C.fit_slope(d[:1], eps[:1], 1e-12))


def test_exit_map_scan_finds_the_survivor_jumps():
    # mu = 0.3, A = 3 m/s^2: starts near pi/2 survive the 10 s horizon, the rest fall, left of them
    # through q = 0 and right through q = pi. The exit time is continuous elsewhere; the scan must find
    # exactly the jumps next to the survivors and bracket them to grid step / 2**20
    pend, f = Pendulum(mu=0.3), Forcing.harmonic(3.0, 2.0)
    em, jumps, info = C.exit_map_scan(pend, f, LinearCurve(1.0), 201, 0.0, 10.0, refine_steps=20)
    summ = continuity_family.exit_summary(em, jumps, info)
    assert summ["n_exit_left"] > 50 and summ["n_exit_right"] > 50
    assert summ["n_jumps"] >= 1 and summ["n_tangency"] == 0
    assert all(j.kind in ("survivor", "side_change") for j in jumps)
    assert all(j.s_hi - j.s_lo <= (math.pi / 200) / 2**20 * 1.01 for j in jumps)
    left = em.s[em.side == -1].max()
    right = em.s[em.side == 1].min()
    assert all(left - 1e-12 <= j.s <= right + 1e-12 for j in jumps)


def test_a_continuous_steep_map_is_not_a_jump():
    # a planted candidate in a region where the exit time is continuous is rejected after bisection
    pend, f = Pendulum(mu=0.3), Forcing.harmonic(3.0, 2.0)
    em, jumps, info = C.exit_map_scan(pend, f, LinearCurve(1.0), 41, 0.0, 10.0, jump_tol=1e-3, refine_steps=25)
    # with jump_tol = 1 ms nearly every interval is a candidate, but only the survivor jumps remain
    assert info["n_candidates"] > 10 and len(jumps) <= 4 and info["n_rejected"] >= info["n_candidates"] - 4


def test_exit_map_scan_rejects_bad_arguments():
    pend, f = Pendulum(mu=0.3), Forcing.harmonic(3.0, 2.0)
    with pytest.raises(ValueError, match="n_grid"):
        C.exit_map_scan(pend, f, LinearCurve(1.0), 1, 0.0, 1.0)
    with pytest.raises(ValueError, match="jump_tol"):
        C.exit_map_scan(pend, f, LinearCurve(1.0), 11, 0.0, 1.0, jump_tol=0.0)


def test_headline_numbers_keys_and_values():
    pend, f = Pendulum(mu=0.2), Forcing.constant(0.0)
    rows, base = C.eps_delta(pend, f, 1.0, 1.5, 0.0, 1.5, [1e-3, 1e-5], ("q0", "p0"))
    rows = [{"state": "exit", **r} for r in rows]
    slopes = [{"state": "exit", "direction": d, **s} for d, s in C.slopes_by_direction(rows, 1e-11).items()]
    em, jumps, info = C.exit_map_scan(Pendulum(mu=0.3), Forcing.harmonic(3.0, 2.0), LinearCurve(1.0), 51, 0.0, 10.0,
                                      refine_steps=10)
    n = continuity_family.headline_numbers(rows, slopes, [continuity_family.exit_summary(em, jumps, info)], continuity_family.jump_rows(jumps))
    assert n["slope_exit_q"] == pytest.approx(1.0, abs=0.02)
    assert n["exit_jumps"] == len(jumps) and n["n_eps_runs"] == 4
    assert all(k.replace("_", "").isalpha() and k == k.lower() for k in n)


def test_setup_numbers_give_the_jump_tolerance_and_reject_a_bad_one():
    assert continuity_family.setup_numbers({"exit_map": {"jump_tol": 0.05}}) == {"exit_jump_tol": 0.05}
    with pytest.raises(ValueError, match="jump_tol"):
        continuity_family.setup_numbers({"exit_map": {"jump_tol": -1.0}})


def test_degenerate_states_are_continuous_from_both_sides():
    # at rest on the edge pi/2 + atan(mu) of the stick band (a = 0): inside it stays, outside it slides
    # off; both sides must give eps(delta) -> 0
    from nofall.science import continuity as C

    pend, f = Pendulum(mu=0.5), Forcing.constant(0.0)
    q_edge = math.pi / 2 + math.atan(0.5)
    assert C.perturbed_start(q_edge, 0.0, 0.0, "q0", 1e-3)[0] < q_edge < C.perturbed_start(q_edge, 0.0, 0.0, "-q0", 1e-3)[0]
    rows, _ = C.eps_delta(pend, f, q_edge, 0.0, 0.0, 1.0, [1e-3, 1e-5, 1e-7], ["q0", "-q0", "p0", "-p0"], rtol=1e-12)
    for d in ("q0", "-q0", "p0", "-p0"):
        eps = [r["eps"] for r in rows if r["direction"] == d]
        assert all(math.isfinite(e) for e in eps) and eps[0] > eps[1] > eps[2] and eps[2] < 1e-5, (d, eps)
    inside = [r for r in rows if r["direction"] == "q0"]
    assert all(r["eps"] == pytest.approx(r["delta"], rel=1e-9) for r in inside)  # stuck: the offset only
    with pytest.raises(ValueError, match="direction"):
        C.perturbed_start(1.0, 0.0, 0.0, "+q0", 1e-3)
