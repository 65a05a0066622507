"""Periodic non-falling solutions: closed forms, the stick–slip orbit of the moving case,
a slip-only orbit, period-k, far starts and bad input.

Tolerances. The event solver runs at rtol 1e-12, atol 1e-14. Multipliers of slip orbits come from the
variational equations (DOP853 at rtol 1e-12): the large multiplier carries ~1e-12 relative error
(compared to 1e-9), the small one m_s = 1/m_l (mu = 0) is an eigenvalue of a matrix with entries
~m_l, so its relative error is up to ~1e-12 m_l / m_s = 1e-12 e^(2 lambda T) <= 3e-7 at T = 2 s
(compared to 1e-6; measured 5e-12). Stick–slip multipliers are a central difference of the stick
map with step 1e-7 rad: noise ~1e-14 / 1e-7 = 1e-7 absolute on a slope ~90.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from nofall import Forcing, Pendulum, simulate
from nofall.science.periodic import (
    PeriodicOrbit,
    departure_time,
    find_periodic,
    orbit_state,
    stick_episodes,
    stick_start,
    variational_monodromy,
)
from nofall.science.wazewski import LinearCurve, ShootOptions, shoot

G = 9.81
MOVING = (Pendulum(mu=0.5), Forcing.harmonic(8.0, 3.0))
FRICTIONLESS = (Pendulum(mu=0.0), Forcing.harmonic(3.0, 3.0))


@pytest.fixture(scope="module")
def moving_survivor():
    pend, f = MOVING
    return shoot(pend, f, LinearCurve(1.0), horizon=20.0, options=ShootOptions(confirm=False))


@pytest.fixture(scope="module")
def moving_orbit(moving_survivor):
    pend, f = MOVING
    return find_periodic(pend, f, moving_survivor.q0, moving_survivor.p0, t0=moving_survivor.t0)


def _closes(pend, f, orbit: PeriodicOrbit, tol: float) -> bool:
    """An independent re-run of one period from the orbit's point with the event solver."""
    tr = simulate(pend, f, orbit.q0, orbit.p0, orbit.t0, orbit.t0 + orbit.period, rtol=1e-12, atol=1e-14)
    return tr.status == "survived" and math.hypot(tr.q_end - orbit.q0, tr.p_end - orbit.p0) <= tol


@pytest.mark.parametrize("a", [2.0, -3.0, 0.0])
@pytest.mark.parametrize("period", [0.5, 1.0, 2.0])
def test_frictionless_saddle_under_constant_forcing(a, period):
    """mu = 0, constant a: the equilibrium q* = atan2(g, a) is a saddle, multipliers exp(+-sqrt(R/l) T)."""
    pend, f = Pendulum(l=1.0, g=G, mu=0.0), Forcing.constant(a)
    q_star = math.atan2(G, a)
    orbit = find_periodic(pend, f, q_star + 1e-3, 0.0, period=period)
    assert orbit is not None
    assert orbit.kind == "slip"
    assert orbit.q0 == pytest.approx(q_star, abs=1e-12)
    assert abs(orbit.p0) <= 1e-12
    assert orbit.period == period
    lam = math.sqrt(math.hypot(a, G) / pend.l)
    m = sorted(abs(z) for z in orbit.multipliers)
    assert m[1] == pytest.approx(math.exp(lam * period), rel=1e-9)
    assert m[0] == pytest.approx(math.exp(-lam * period), rel=1e-6)
    assert not orbit.stable
    assert orbit.residual <= 1e-12
    assert orbit.q_range[0] == pytest.approx(q_star, abs=1e-12) and orbit.q_range[1] == pytest.approx(q_star, abs=1e-12)
    assert orbit.min_margin == pytest.approx(min(q_star, math.pi - q_star), abs=1e-12)


def test_saddle_depends_on_length():
    pend, f = Pendulum(l=2.5, g=G, mu=0.0), Forcing.constant(1.5)
    orbit = find_periodic(pend, f, math.atan2(G, 1.5) - 2e-3, 0.0, period=1.0)
    lam = math.sqrt(math.hypot(1.5, G) / 2.5)
    assert orbit.max_multiplier == pytest.approx(math.exp(lam), rel=1e-9)


def test_rest_state_in_the_permanent_stick_set():
    """A = 2 <= mu g: q = 1.5 sticks for every t (closed form below), so it is a period-T rest state.

    R(q) = q on a neighbourhood (every nearby rest state is one too), so the monodromy is (1, 0): the
    collapsed p direction gives 0, the continuum of rest states 1. Lyapunov stable, not attracting.
    """
    pend, f = Pendulum(mu=0.5), Forcing.harmonic(2.0, 3.0)
    lo = math.pi / 2 + math.atan(2.0 / G) - math.atan(0.5)
    hi = math.pi / 2 - math.atan(2.0 / G) + math.atan(0.5)
    assert lo < 1.5 < hi
    orbit = find_periodic(pend, f, 1.5, 0.0)
    assert orbit is not None
    assert orbit.kind == "rest"
    assert (orbit.q0, orbit.p0, orbit.residual) == (1.5, 0.0, 0.0)
    assert orbit.multipliers == (1.0, 0.0)
    assert orbit.neutral and orbit.stable
    assert orbit.n_stick == 1 and orbit.trajectory.count("release") == 0
    assert orbit.q_range == (1.5, 1.5)


@pytest.mark.parametrize("f,period", [
    (Forcing.constant(-25.0), 1.0),  # mu |a| = 12.5 >= g
    (Forcing.multiharmonic([4.0], [3.0], offset=-25.0), None),  # mu (|a0| - A) = 10.5 >= g
])
def test_lying_flat_held_by_friction(f, period):
    """q = 0, p = 0 sticks for all t iff mu inf|a| >= g (the boundary case of Proposition 1): a rest
    state with min_margin 0 (it stays in the closed strip [0, pi])."""
    orbit = find_periodic(Pendulum(mu=0.5), f, 0.0, 0.0, period=period)
    assert orbit is not None and orbit.kind == "rest"
    assert (orbit.q0, orbit.p0, orbit.residual, orbit.min_margin) == (0.0, 0.0, 0.0, 0.0)
    assert orbit.multipliers == (1.0, 0.0) and orbit.neutral


def test_lying_flat_is_not_held_when_friction_is_too_weak():
    """mu (|a0| - A) = 8 < g: the flat rest state is released within the period, and falls."""
    f = Forcing.multiharmonic([9.0], [3.0], offset=-25.0)
    assert find_periodic(Pendulum(mu=0.5), f, 0.0, 0.0) is None


def test_stick_slip_orbit_of_the_moving_case(moving_survivor, moving_orbit):
    """mu = 0.5, a = 8 sin 3t: from the Ważewski survivor, the orbit that sticks twice per period near
    q = 1.4435 and 1.6981, with return-map multiplier ~90 (unstable)."""
    pend, f = MOVING
    orbit = moving_orbit
    assert orbit is not None
    assert orbit.kind == "stick_slip"
    assert orbit.period == pytest.approx(2.0 * math.pi / 3.0, rel=1e-15)
    assert moving_survivor.t0 <= orbit.t0 < moving_survivor.t0 + orbit.period
    assert orbit.p0 == 0.0
    assert orbit.n_stick == 2
    angles = sorted(q for _, _, q in stick_episodes(orbit.trajectory))
    assert angles[0] == pytest.approx(1.4435, abs=1e-4) and angles[-1] == pytest.approx(1.6981, abs=1e-4)
    assert orbit.q_range[0] == pytest.approx(1.4435, abs=1e-4) and orbit.q_range[1] == pytest.approx(1.6981, abs=1e-4)
    assert orbit.min_margin == pytest.approx(1.4435, abs=1e-4)
    assert orbit.residual <= 1e-12
    assert 80.0 < orbit.multipliers[0] < 100.0 and orbit.multipliers[1] == 0.0
    assert not orbit.stable and not orbit.neutral
    assert _closes(pend, f, orbit, 1e-12)


def test_moving_orbit_closes_under_the_reference_solver(moving_orbit):
    """scipy's solve_ivp (independent code) closes the same orbit to its own tolerance times the
    multiplier: rtol 1e-10 local errors, amplified <= 90 over the period, give <= ~1e-8."""
    pend, f = MOVING
    o = moving_orbit
    tr = simulate(pend, f, o.q0, o.p0, o.t0, o.t0 + o.period, solver="reference", rtol=1e-10, atol=1e-12)
    assert tr.status == "survived"
    assert abs(tr.q_end - o.q0) <= 1e-8 and tr.p_end == 0.0
    assert tr.count("stick") == 2


def test_the_survivor_shadows_the_orbit_until_round_off_grows(moving_survivor, moving_orbit):
    """The survivor comes within 1e-8 rad of the orbit and leaves it once round-off has grown by ~90 per
    period: departures at thresholds 1e-8 and 1e-4 are ~ln(1e4)/ln(90) periods apart."""
    o, tr = moving_orbit, moving_survivor.trajectory
    t8, t4 = departure_time(o, tr, 1e-8), departure_time(o, tr, 1e-4)
    assert 2.0 < t8 < t4 < tr.t_end
    periods = (t4 - t8) / o.period
    assert periods == pytest.approx(math.log(1e4) / math.log(o.multipliers[0]), abs=0.75)
    # the orbit's own trajectory, extended by periodicity, is within interpolation error of itself
    q, p = orbit_state(o, o.trajectory.t + 3 * o.period)
    np.testing.assert_allclose(q, o.trajectory.q, rtol=0, atol=1e-9)


def test_period_two_of_the_moving_orbit(moving_survivor, moving_orbit):
    """period = 2 T finds the same orbit; its multiplier is the square of the period-1 one."""
    pend, f = MOVING
    o2 = find_periodic(pend, f, moving_survivor.q0, moving_survivor.p0, period=2 * f.period(), tol=1e-11)
    assert o2 is not None and o2.kind == "stick_slip"
    assert o2.period == pytest.approx(2 * f.period(), rel=1e-15)
    assert min(abs(o2.q0 - q) for _, _, q in stick_episodes(moving_orbit.trajectory)) <= 1e-12
    assert o2.multipliers[0] == pytest.approx(moving_orbit.multipliers[0] ** 2, rel=1e-4)
    assert o2.n_stick == 4


@pytest.fixture(scope="module")
def frictionless_survivor():
    pend, f = FRICTIONLESS
    return shoot(pend, f, LinearCurve(1.0), horizon=20.0, options=ShootOptions(confirm=False))


def test_slip_only_orbit_of_the_frictionless_case(frictionless_survivor):
    """mu = 0, a = 3 sin 3t: an unstable slip-only orbit near the upright, found from the survivor.
    With mu = 0 the flow preserves area, so the two multipliers multiply to 1."""
    pend, f = FRICTIONLESS
    sv = frictionless_survivor
    orbit = find_periodic(pend, f, sv.q0, sv.p0, t0=sv.t0)
    assert orbit is not None
    assert orbit.kind == "slip" and orbit.n_stick == 0
    assert orbit.t0 == sv.t0
    assert orbit.residual <= 1e-12
    assert orbit.min_margin > 1.0 and orbit.q_range[0] < math.pi / 2 < orbit.q_range[1]
    m = sorted(abs(z) for z in orbit.multipliers)
    assert m[1] > 10.0 and not orbit.stable
    assert m[0] * m[1] == pytest.approx(1.0, rel=1e-8)
    assert _closes(pend, f, orbit, 1e-12)


def test_period_two_of_the_frictionless_orbit(frictionless_survivor):
    """period = 2 T: the same orbit, multiplier squared. Its multiplier ~5.6e5 puts the residual floor at
    ~5.6e5 * ulp(pi/2) ~ 1.2e-10 (adjacent floats), so tol is 1e-9 here."""
    pend, f = FRICTIONLESS
    sv = frictionless_survivor
    o1 = find_periodic(pend, f, sv.q0, sv.p0, t0=sv.t0)
    o2 = find_periodic(pend, f, sv.q0, sv.p0, t0=sv.t0, period=2 * f.period(), tol=1e-9)
    assert o2 is not None and o2.kind == "slip" and o2.residual <= 1e-9
    assert math.hypot(o2.q0 - o1.q0, o2.p0 - o1.p0) <= 1e-9
    assert o2.max_multiplier == pytest.approx(o1.max_multiplier ** 2, rel=1e-8)


@pytest.mark.parametrize("mu,q0,kinds", [(0.1, 1.3, ["cross"]), (0.3, 1.4, ["cross", "normal_flip"])])
def test_variational_monodromy_matches_finite_differences(mu, q0, kinds):
    """Through a reversal (saltation diag(1, p'+/p'-)) and a normal flip, against central differences of
    the event solver's end state (step 1e-6: error ~1e-12/1e-6 + O(h^2) ~1e-6 relative at most)."""
    pend, f = Pendulum(mu=mu), Forcing.harmonic(12.0, 3.0)
    run = lambda q, p: simulate(pend, f, q, p, 0.0, 1.0, rtol=1e-12, atol=1e-14)
    tr = run(q0, -1.0)
    assert tr.status == "survived" and [e.kind for e in tr.events] == kinds
    M = variational_monodromy(pend, f, tr)
    h, J = 1e-6, np.zeros((2, 2))
    for j, (dq, dp) in enumerate([(h, 0.0), (0.0, h)]):
        a, b = run(q0 + dq, -1.0 + dp), run(q0 - dq, -1.0 - dp)
        J[:, j] = [(a.q_end - b.q_end) / (2 * h), (a.p_end - b.p_end) / (2 * h)]
    np.testing.assert_allclose(M, J, rtol=0, atol=1e-6 * np.max(np.abs(J)))


def test_variational_monodromy_refuses_a_sticking_run(moving_orbit):
    pend, f = MOVING
    assert variational_monodromy(pend, f, moving_orbit.trajectory) is None


@pytest.mark.parametrize("q0,p0", [(0.3, 0.0), (1.0, 0.0), (2.5, 1.0), (3.0, 0.0), (1.2, -2.0)])
def test_far_start_gives_none_or_a_closed_orbit(q0, p0):
    pend, f = MOVING
    orbit = find_periodic(pend, f, q0, p0)
    if orbit is not None:
        assert orbit.residual <= 1e-12 and orbit.min_margin > 0.0
        assert _closes(pend, f, orbit, 1e-12)


def test_deterministic(moving_orbit, moving_survivor):
    pend, f = MOVING
    again = find_periodic(pend, f, moving_survivor.q0, moving_survivor.p0, t0=moving_survivor.t0)
    assert (again.q0, again.t0, again.residual, again.multipliers) == (
        moving_orbit.q0, moving_orbit.t0, moving_orbit.residual, moving_orbit.multipliers)


@pytest.mark.parametrize("kwargs,word", [
    ({"q0": 4.0}, "q0"),
    ({"q0": float("nan")}, "q0"),
    ({"p0": float("inf")}, "p0"),
    ({"t0": None}, "t0"),
    ({"period": 0.0}, "period"),
    ({"period": -1.0}, "period"),
    ({"period": 1.0}, "period"),  # not a multiple of 2 pi / 3
    ({"tol": 0.0}, "tol"),
    ({"rtol": -1.0}, "rtol"),
    ({"pend": "pendulum"}, "pend"),
    ({"forcing": 8.0}, "forcing"),
    ({"forcing": Forcing.random_smooth(4.0, 10.0)}, "random_smooth"),
    ({"forcing": Forcing.constant(2.0)}, "period"),  # a constant law needs a period
])
def test_bad_input_names_the_argument(kwargs, word):
    args = {"pend": MOVING[0], "forcing": MOVING[1], "q0": 1.44, "p0": 0.0, "t0": 0.0, "period": None, "tol": 1e-12}
    extra = {k: kwargs.pop(k) for k in list(kwargs) if k == "rtol"}
    args.update(kwargs)
    with pytest.raises(ValueError, match=word):
        find_periodic(args["pend"], args["forcing"], args["q0"], args["p0"], args["t0"], args["period"], args["tol"], **extra)


def test_departure_time_arguments(moving_orbit, moving_survivor):
    with pytest.raises(ValueError, match="threshold"):
        departure_time(moving_orbit, moving_survivor.trajectory, 0.0)
    assert math.isnan(departure_time(moving_orbit, moving_orbit.trajectory, 1e-6))  # never leaves itself


def test_orbit_row_and_figure(tmp_path, moving_orbit, moving_survivor):
    from nofall.figures import periodic as fp
    from nofall.science.periodic import orbit_row, shadowing_distance

    row = orbit_row(moving_orbit)
    assert row["kind"] == "stick_slip" and row["n_stick"] == 2 and row["min_multiplier"] == 0.0
    assert row["max_multiplier"] == moving_orbit.max_multiplier
    tr, o = moving_survivor.trajectory, moving_orbit
    panel = dict(label="moving", orbit_q=o.trajectory.q, orbit_p=o.trajectory.p, survivor_t=tr.t,
                 survivor_q=tr.q, survivor_p=tr.p, t_departure=departure_time(o, tr, 1e-6),
                 distance=shadowing_distance(o, tr), threshold=1e-6)
    fig = fp.periodic_orbits_figure([panel, {**panel, "t_departure": math.nan}])
    top = fig.axes[0]
    assert any(l.get_label() == "leaves the orbit" for l in top.get_lines())
    assert not any(l.get_label() == "leaves the orbit" for l in fig.axes[1].get_lines())
    assert any(l.get_label() == "stick" and len(l.get_xdata()) == 2 for l in top.get_lines())
    fp.plot_periodic_orbits([panel], [tmp_path / "o.png", tmp_path / "o.pdf"])
    assert (tmp_path / "o.png").stat().st_size > 1000 and (tmp_path / "o.pdf").stat().st_size > 1000
    with pytest.raises(ValueError, match="panels"):
        fp.periodic_orbits_figure([])


def test_figure_panels_survive_the_tables(tmp_path, moving_orbit, moving_survivor):
    """The figure job draws from orbits.csv + orbit_trajectories.csv: the panels read back are the ones written."""
    from nofall.core import io
    from nofall.families.periodic import ORBIT_COLUMNS, TRAJECTORY_COLUMNS, panels_from_tables, trajectory_columns
    from nofall.families.validation import rows_from_columns
    from nofall.science.periodic import orbit_row, shadowing_distance

    tr, o = moving_survivor.trajectory, moving_orbit
    panel = dict(orbit_t=o.trajectory.t, orbit_q=o.trajectory.q, orbit_p=o.trajectory.p, survivor_t=tr.t,
                 survivor_q=tr.q, survivor_p=tr.p, distance=shadowing_distance(o, tr))
    row = {k: math.nan for k in ORBIT_COLUMNS}
    row.update(orbit_row(o), name="moving", found=True, t_departure=departure_time(o, tr, 1e-6))
    lost = {**row, "name": "lost", "found": False}
    io.write_table(tmp_path / "orbits.csv", [row, lost], columns=list(ORBIT_COLUMNS))
    io.write_table(tmp_path / "traj.csv", trajectory_columns([panel], ["moving"]), columns=list(TRAJECTORY_COLUMNS))
    back = panels_from_tables(rows_from_columns(io.read_table(tmp_path / "orbits.csv")),
                              io.read_table(tmp_path / "traj.csv"), [{"name": "moving", "label": "M"}], 1e-6)
    assert len(back) == 1 and back[0]["label"] == "M" and back[0]["threshold"] == 1e-6
    for k in ("orbit_q", "orbit_p", "survivor_t", "survivor_q", "survivor_p", "distance"):
        np.testing.assert_array_equal(back[0][k], np.asarray(panel[k], float), err_msg=k)  # repr round-trips floats
    assert back[0]["t_departure"] == row["t_departure"] or math.isnan(row["t_departure"])
    with pytest.raises(ValueError, match="no survivor rows"):
        io.write_table(tmp_path / "t2.csv", {**trajectory_columns([panel], ["moving"]),
                                             "what": ["orbit"] * len(trajectory_columns([panel], ["moving"])["what"])})
        panels_from_tables([row], io.read_table(tmp_path / "t2.csv"), [], 1e-6)
    with pytest.raises(ValueError, match="one name per panel"):
        trajectory_columns([panel], [])


def test_multipliers_of_a_viscous_slip_orbit_obey_liouville():
    """mu = 0 with viscous torque -c p: div f = dp'/dp = -c everywhere, so the multipliers of a period-T
    orbit multiply to det M = exp(-c T) (0.351 for c = 0.5, T = 2 pi / 3). Measured rel. error 1.3e-10."""
    from nofall import Friction

    pend, f = Pendulum(friction=Friction.stribeck(0.0, 0.0, 1.0, viscous=0.5)), FRICTIONLESS[1]
    sv = shoot(pend, f, LinearCurve(1.0), horizon=20.0, options=ShootOptions(confirm=False))
    orbit = find_periodic(pend, f, sv.q0, sv.p0, t0=sv.t0)
    assert orbit is not None and orbit.kind == "slip" and orbit.residual <= 1e-12
    m = orbit.multipliers
    assert m[0] * m[1] == pytest.approx(math.exp(-0.5 * orbit.period), rel=1e-8)
    assert not orbit.stable and orbit.max_multiplier > 10.0


@pytest.mark.parametrize("law_kw", [dict(mu_s=0.3, mu_d=0.1, v_s=0.5), dict(mu_s=0.3, mu_d=0.1, v_s=2.0, viscous=0.4)])
def test_variational_monodromy_of_a_stribeck_law_matches_finite_differences(law_kw):
    """Through a reversal and a normal flip under mu(|p|) and -c p, against central differences of the
    event solver's end state (as above)."""
    from nofall import Friction

    pend, f = Pendulum(friction=Friction.stribeck(**law_kw)), Forcing.harmonic(12.0, 3.0)
    run = lambda q, p: simulate(pend, f, q, p, 0.0, 1.0, rtol=1e-12, atol=1e-14)
    tr = run(1.4, -1.0)
    assert tr.status == "survived" and [e.kind for e in tr.events] == ["cross", "normal_flip"]
    M = variational_monodromy(pend, f, tr)
    h, J = 1e-6, np.zeros((2, 2))
    for j, (dq, dp) in enumerate([(h, 0.0), (0.0, h)]):
        a, b = run(1.4 + dq, -1.0 + dp), run(1.4 - dq, -1.0 - dp)
        J[:, j] = [(a.q_end - b.q_end) / (2 * h), (a.p_end - b.p_end) / (2 * h)]
    np.testing.assert_allclose(M, J, rtol=0, atol=1e-6 * np.max(np.abs(J)))


def test_variational_monodromy_refuses_a_reversal_under_an_infinite_stribeck_slope():
    from nofall import Friction

    pend, f = Pendulum(friction=Friction.stribeck(0.1, 0.05, 0.5, delta=0.5)), Forcing.harmonic(12.0, 3.0)
    tr = simulate(pend, f, 1.3, -1.0, 0.0, 1.0, rtol=1e-12, atol=1e-14)
    assert tr.status == "survived" and "cross" in [e.kind for e in tr.events]
    assert variational_monodromy(pend, f, tr) is None


@pytest.mark.parametrize("key, value", [("solver", "timestep"), ("stop_on_exit", False)])
def test_find_periodic_refuses_a_solver_choice_naming_the_argument(key, value):
    pend, f = MOVING
    with pytest.raises(ValueError, match=f"find_periodic takes no argument {key}"):
        find_periodic(pend, f, 1.44, 0.0, **{key: value})



def test_stick_start_is_the_middle_of_the_longest_stick_of_a_sticking_orbit(moving_orbit):
    pend, f = MOVING
    T, tr = moving_orbit.period, moving_orbit.trajectory
    # from a slipping state of the orbit the start lands on one of its stick episodes, a period on at most
    k = int(np.flatnonzero(tr.p != 0.0)[0])
    got = stick_start(pend, f, float(tr.q[k]), float(tr.p[k]), float(tr.t[k]), T)
    assert got is not None
    q_s, tau = got
    assert tr.t[k] <= tau < tr.t[k] + T
    t_k = float(tr.t[k])
    episodes = [ep for ep in stick_episodes(simulate(pend, f, float(tr.q[k]), float(tr.p[k]), t_k, t_k + 2 * T,
                                                     rtol=1e-12, atol=1e-14)) if t_k <= ep[0] < t_k + T]
    longest = max(episodes, key=lambda ep: ep[1] - ep[0])
    assert len(episodes) >= 2 and q_s == longest[2]
    assert math.isclose(math.remainder(tau - 0.5 * (longest[0] + longest[1]), T), 0.0, abs_tol=1e-12)

def test_stick_start_is_none_for_an_orbit_that_never_sticks(frictionless_survivor):
    pend, f = FRICTIONLESS
    orbit = find_periodic(pend, f, frictionless_survivor.q0, frictionless_survivor.p0, t0=frictionless_survivor.t0)
    assert orbit is not None and orbit.kind == "slip"
    assert stick_start(pend, f, orbit.q0, orbit.p0, orbit.t0, orbit.period) is None


def test_stick_start_names_a_bad_period():
    with pytest.raises(ValueError, match="period"):
        stick_start(*MOVING, 1.4, 0.0, 0.0, 0.0)
