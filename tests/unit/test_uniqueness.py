"""Right-uniqueness checks (nofall.science.uniqueness): rho and its bound, the control, transversality,
solver convergence, backward merge."""

from __future__ import annotations

import math

import numpy as np
import pytest

from nofall import Forcing, Pendulum, simulate
from nofall.families import uniqueness as uniqueness_family
from nofall.science import uniqueness as U

BOX = U.Box(0.0, math.pi, -3.0, 3.0, 0.0, 5.0)
HARM = Forcing.harmonic(4.0, 3.0)


def test_rho_of_a_linear_field_is_its_quadratic_form():
    # mu = 0, a = 0: f = (p, -(g/l) cos q); for tiny |x - y| rho -> u.J u with J = [[0, 1], [(g/l) sin q, 0]].
    # Finite differences at r = 1e-6 agree with the quadratic form to O(r) ~ 1e-5 relative.
    pend = Pendulum(mu=0.0)
    q, p, r = 1.0, 0.5, 1e-6
    for th in np.linspace(0.1, 3.0, 7):
        u = np.array([math.cos(th), math.sin(th)])
        val = U.rho(pend, Forcing.constant(0.0), q + r * u[0], p + r * u[1], q, p, 0.0)
        J = np.array([[0.0, 1.0], [pend.g / pend.l * math.sin(q), 0.0]])
        assert float(val) == pytest.approx(float(u @ J @ u), rel=1e-4, abs=1e-6)


@pytest.mark.parametrize("mu", [0.0, 0.1, 0.5, 1.5])
def test_same_side_pairs_are_bounded_by_the_lipschitz_constant(mu):
    pend = Pendulum(mu=mu)
    rng = np.random.default_rng(1)
    L = U.lipschitz_bound(pend, HARM, BOX)
    r = np.exp(rng.uniform(math.log(1e-9), 0.0, 50000))
    q1, p1, q2, p2, t = U.sample_pairs(rng, BOX, "same", r)
    assert q1.size > 40000 and np.all(np.sign(p1) == np.sign(p2))
    vals = U.rho(pend, HARM, q1, p1, q2, p2, t)
    # an exact bound (Cauchy-Schwarz with a Frobenius-norm Lipschitz constant): no tolerance needed
    # beyond round-off of the differences, ~1e-16 |f| / r <= 1e-6 at r = 1e-9
    assert vals.max() <= L + 1e-5


def test_straddling_pairs_really_straddle_and_stay_below_L():
    pend = Pendulum(mu=0.5)
    rng = np.random.default_rng(2)
    r = np.full(20000, 1e-7)
    q1, p1, q2, p2, t = U.sample_pairs(rng, BOX, "straddle", r)
    assert np.all(p1 > 0) and np.all(p2 < 0)
    np.testing.assert_allclose(np.hypot(q1 - q2, p1 - p2), 1e-7, rtol=1e-8)
    assert U.rho(pend, HARM, q1, p1, q2, p2, t).max() <= U.lipschitz_bound(pend, HARM, BOX)


def test_the_anti_friction_control_violates_with_exponent_minus_one():
    pend = Pendulum(mu=-0.5, allow_negative_mu=True)
    edges = U.distance_bins(1e-9, 1.0, 9)
    rows, summ = U.rho_check(pend, HARM, BOX, edges, 3000, seed=5, r_fit_max=1e-3)
    assert summ["violated"]
    # max rho ~ C / r: the slope of a power law sampled with 3000 pairs per bin; 0.05 covers the
    # scatter of the maximum inside a bin (it sits at the bin's low edge to within a few per cent)
    assert summ["growth_exponent"] == pytest.approx(-1.0, abs=0.05)
    assert 0.5 < summ["observed_coefficient"] / summ["control_coefficient"] <= 1.0 + 1e-6


def test_physical_parameter_sets_never_violate():
    edges = U.distance_bins(1e-9, 1.0, 6)
    for mu in (0.0, 0.5):
        rows, summ = U.rho_check(Pendulum(mu=mu), HARM, BOX, edges, 3000, seed=7, r_fit_max=1e-3)
        assert not summ["violated"] and summ["max_ratio_same"] <= 1.0 and summ["max_ratio_straddle"] <= 1.0


def test_rho_check_is_seeded():
    edges = U.distance_bins(1e-6, 1.0, 3)
    a = U.rho_check(Pendulum(mu=0.1), HARM, BOX, edges, 500, seed=3, r_fit_max=1e-3)
    b = U.rho_check(Pendulum(mu=0.1), HARM, BOX, edges, 500, seed=3, r_fit_max=1e-3)
    assert repr(a) == repr(b)  # NaN growth exponents compare unequal with ==


def test_transversality_sign_and_value():
    res = U.transversality(Pendulum(mu=0.5), HARM, BOX, 50, 50)
    assert res["satisfied"] and res["max_jump"] <= 0.0 and res["max_formula_mismatch"] < 1e-12
    # min = -(2 mu / l) max |N0| <= -(2 mu / l) g at q = pi/2 where N0 = g
    assert res["min_jump"] <= -2 * 0.5 * 9.81 + 1e-12
    bad = U.transversality(Pendulum(mu=-0.5, allow_negative_mu=True), HARM, BOX, 50, 50)
    assert not bad["satisfied"] and bad["max_jump"] > 0.0


@pytest.mark.parametrize("kw, key", [
    ({"q_min": 1.0, "q_max": 1.0}, "q_min"), ({"p_min": 2.0, "p_max": -1.0}, "p_min"), ({"t_max": math.nan}, "t_max"),
])
def test_box_rejects_bad_ranges(kw, key):
    args = dict(q_min=0.0, q_max=1.0, p_min=-1.0, p_max=1.0, t_min=0.0, t_max=1.0) | kw
    with pytest.raises(ValueError, match=key):
        U.Box(**args)


def test_bad_bins_and_counts_are_rejected():
    with pytest.raises(ValueError, match="r_min"):
        U.distance_bins(1.0, 1e-3, 4)
    with pytest.raises(ValueError, match="n_bins"):
        U.distance_bins(1e-3, 1.0, 0)
    with pytest.raises(ValueError, match="n_pairs"):
        U.rho_by_bin(Pendulum(), HARM, BOX, "same", np.array([1e-3, 1e-2]), 0, np.random.default_rng(0))
    with pytest.raises(ValueError, match="kind"):
        U.sample_pairs(np.random.default_rng(0), BOX, "diagonal", np.ones(3))


def test_dense_interpolant_matches_runs_that_end_at_the_query_times():
    # the Hermite interpolant of a max_step = 5e-4 run against runs stopped exactly at t: cubic Hermite
    # error h^4/384 |x''''| ~ 1e-15 * 1e3, plus the solver tolerance 1e-12 -> 1e-10 is a safe margin
    pend, f = Pendulum(mu=1.0), Forcing.harmonic(9.0, 8.0)
    tr = simulate(pend, f, 1.686, 0.0, 0.0, 1.5, rtol=1e-12, atol=1e-12, max_step=5e-4)
    ev = U.dense_interpolant(pend, f, tr)
    for t in (0.1234, 0.5678, 0.91, 1.3):
        end = simulate(pend, f, 1.686, 0.0, 0.0, t, rtol=1e-12, atol=1e-12)
        q, p = ev(np.array([t]))
        assert abs(q[0] - end.q_end) < 1e-10 and abs(p[0] - end.p_end) < 1e-10


def test_all_solvers_converge_to_the_event_solution_at_first_order():
    # stop_and_stick: the time-stepping and regularised errors are O(h) and O(eps) (docs/solvers.md §1); the
    # slope of two points a decade apart is within 0.15 of 1 (measured 1.00 for both)
    lad = {"event": [1e-6, 1e-12], "timestep": [1e-3, 1e-4], "regularized": [1e-3, 1e-4]}
    rows, ref = U.solver_convergence(Pendulum(mu=0.5), Forcing.constant(0.0), 1.2, 1.0, 0.0, 1.0, lad)
    assert ref.count("stick") == 1
    assert all(r["status"] == "survived" for r in rows)
    rates = U.observed_rates(rows, 1e-10)
    assert rates["timestep"] == pytest.approx(1.0, abs=0.15)
    assert rates["regularized"] == pytest.approx(1.0, abs=0.15)
    tight = [r for r in rows if r["solver"] == "event" and r["value"] == 1e-6][0]
    assert tight["sup_error"] < 1e-5


def test_solver_convergence_rejects_unknown_solvers():
    with pytest.raises(ValueError, match="ladders"):
        U.solver_convergence(Pendulum(mu=0.5), Forcing.constant(0.0), 1.2, 1.0, 0.0, 1.0, {"euler": [1e-3]})


def test_backward_pair_merges_in_one_stuck_state():
    res = U.backward_pair(Pendulum(mu=0.5), 0.0, 1.2, 1.0, 1.9, 2.0)
    assert res["start_distance"] > 1.0
    assert abs(res["q_stop_b"] - res["q_star"]) < 1e-10  # brentq on the speed, xtol 1e-13
    assert res["max_gap_after_merge"] < 1e-10
    assert res["t_merge"] == max(res["t_stop_a"], res["t_stop_b"]) > 0.0
    # the merge point lies in the stick band |cot q| <= mu of a = 0
    assert abs(1.0 / math.tan(res["q_star"])) <= 0.5
    with pytest.raises(ValueError, match="q_b"):
        U.backward_pair(Pendulum(mu=0.5), 0.0, 1.2, 1.0, 1.0, 2.0)


def test_headline_numbers_from_small_tables():
    edges = U.distance_bins(1e-8, 1.0, 4)
    _, s_phys = U.rho_check(Pendulum(mu=0.5), HARM, BOX, edges, 500, 1, 1e-3)
    _, s_ctrl = U.rho_check(Pendulum(mu=-0.5, allow_negative_mu=True), HARM, BOX, edges, 500, 2, 1e-3)
    summary = [{"control": False, "mu": 0.5, **s_phys}, {"control": True, "mu": -0.5, **s_ctrl}]
    trans = [{"control": False, **U.transversality(Pendulum(mu=0.5), HARM, BOX, 10, 10)}]
    lad = {"event": [1e-6, 1e-10], "timestep": [1e-3, 1e-4]}
    rows, ref = U.solver_convergence(Pendulum(mu=0.5), Forcing.constant(0.0), 1.2, 1.0, 0.0, 1.0, lad)
    srows = [{"state": "x", "reference_events": U.event_signature(ref), "reference_status": ref.status, **r} for r in rows]
    rates = [{"state": "x", "solver": k, "rate": v} for k, v in U.observed_rates(rows, 1e-10).items()]
    back = U.backward_pair(Pendulum(mu=0.5), 0.0, 1.2, 1.0, 1.9, 2.0)
    n = uniqueness_family.headline_numbers(summary, trans, rates, srows, back)
    assert n["max_rho_over_l"] <= 1.0 and n["control_violates"] and n["physical_violations"] == 0
    assert n["covers_stick"] and not n["covers_exit"]
    assert n["merge_time"] == back["t_merge"]
    assert n["mus"] == "0.5"  # the physical sets' coefficients, not the control's
    assert all(k.replace("_", "").isalpha() and k == k.lower() for k in n)
