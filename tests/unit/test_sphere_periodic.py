"""Periodic motions of the spherical pendulum: the stick–slip and slip orbit searches, against the planar
orbit search and the cone's closed form, and the class ``periodic`` of the winding subdivision."""

from __future__ import annotations

import math

import numpy as np
import pytest

from nofall import Forcing, Pendulum
from nofall.science.periodic import find_periodic
from nofall.science.sphere_validation import circular, planar_start
from nofall.sphere import PivotForcing, SphericalPendulum, find_periodic_sphere, simulate_sphere
from nofall.sphere.closed import cone, cone_state
from nofall.sphere.cones import cone_multipliers
from nofall.sphere.periodic import chart_state, stick_episodes
from nofall.sphere.wazewski import classify_run

ZERO = Forcing.constant(0.0)
LINEAR = PivotForcing(Forcing.harmonic(8.0, 3.0), ZERO)
PEND = SphericalPendulum(l=1.0, g=9.81, mu=0.5)
CONE_PEND = SphericalPendulum(l=1.0, g=9.81, mu=0.3)
CIRCULAR = circular(8.0, 3.0)


@pytest.fixture(scope="module")
def planar():
    """The planar stick–slip orbit of mu = 0.5, a = 8 sin 3t (multiplier 89.8)."""
    orbit = find_periodic(Pendulum(1.0, 9.81, 0.5), Forcing.harmonic(8.0, 3.0), 1.4435, 0.0, t0=0.1875)
    assert orbit is not None and orbit.kind == "stick_slip"
    return orbit


@pytest.fixture(scope="module")
def in_sphere(planar):
    u0, _ = planar_start(planar.q0, 0.0)
    return find_periodic_sphere(PEND, LINEAR, u0, t0=planar.t0)


def test_the_planar_orbit_seen_in_the_sphere_has_the_planar_multiplier_in_plane(planar, in_sphere):
    o = in_sphere
    assert o is not None and o.kind == "stick_slip" and o.residual <= 1e-12 and not o.stable
    assert np.abs(o.trajectory.u[:, 1]).max() <= 1e-12  # it stays in the plane y = 0
    assert math.atan2(o.u0[2], o.u0[0]) == pytest.approx(planar.q0, abs=1e-9)
    in_plane, transverse = (abs(z) for z in o.multipliers[:2])
    # both are central differences at step 1e-7 of maps with |R''| ~ 1e3: agreement to ~1e-7 relative
    assert in_plane == pytest.approx(planar.multipliers[0], rel=1e-6)
    assert 1.0 < transverse < in_plane and o.multipliers[2:] == (0.0, 0.0)
    assert o.v0.tolist() == [0.0, 0.0, 0.0] and o.n_stick == planar.n_stick


def test_the_slip_search_finds_the_cone_of_the_closed_form():
    theta, beta = cone(CONE_PEND, 8.0, 3.0)
    u, v = cone_state(theta, beta, 3.0, 0.0)
    o = find_periodic_sphere(CONE_PEND, CIRCULAR, u, 1.001 * v)  # 0.1 % too fast: off the cone
    assert o is not None and o.kind == "slip" and o.residual <= 1e-10
    assert max(abs(o.theta_range[0] - theta), abs(o.theta_range[1] - theta)) <= 1e-10
    assert np.linalg.norm(o.u0 - u) <= 1e-10
    ref = cone_multipliers(CONE_PEND, 8.0, 3.0).multipliers
    assert o.max_multiplier == pytest.approx(float(np.abs(ref).max()), rel=1e-6) and not o.stable


def test_a_start_that_falls_has_no_orbit():
    u = np.array([math.cos(0.2), 0.0, math.sin(0.2)])  # 0.2 rad above the horizontal, pushed down
    assert find_periodic_sphere(PEND, LINEAR, u, 3.0 * np.array([-math.sin(0.2), 0.0, math.cos(0.2)]) * -1) is None


def test_a_rest_held_all_period_is_a_rest_among_rests():
    f = PivotForcing(Forcing.harmonic(1.0, 3.0), ZERO)  # mu g = 4.9 > 1: the upright region sticks
    o = find_periodic_sphere(PEND, f, np.array([0.0, 0.0, 1.0]))
    assert o is not None and o.kind == "rest" and o.multipliers == (1.0, 1.0, 0.0, 0.0) and o.stable


def test_stick_episodes_of_a_run_that_starts_at_rest_and_sticks_again():
    tr = simulate_sphere(PEND, LINEAR, planar_start(1.4435, 0.0)[0], t0=0.1875, t1=0.1875 + 2 * math.pi / 3,
                         rtol=1e-12)
    eps = stick_episodes(tr)
    assert eps[0][0] == 0.1875 and len(eps) >= 2 and all(b < e for b, e, _ in eps)


def test_chart_states_are_tangent():
    u, v = chart_state(np.array([0.3, -0.2, 0.5, 0.7]))
    assert abs(np.linalg.norm(u) - 1.0) < 1e-15 and abs(u @ v) < 1e-15


def test_bad_input_is_refused_by_name():
    with pytest.raises(ValueError, match="u0 must be a unit vector"):
        find_periodic_sphere(PEND, LINEAR, [0.0, 0.0, 2.0])
    with pytest.raises(ValueError, match="period must be"):
        find_periodic_sphere(PEND, LINEAR, [0.0, 0.0, 1.0], period=-1.0)
    with pytest.raises(ValueError, match="tol must be"):
        find_periodic_sphere(PEND, LINEAR, [0.0, 0.0, 1.0], tol=0.0)
    with pytest.raises(ValueError, match="no period"):
        find_periodic_sphere(PEND, PivotForcing(ZERO, ZERO), [0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="pend must be"):
        find_periodic_sphere(Pendulum(1.0, 9.81, 0.5), LINEAR, [0.0, 0.0, 1.0])


@pytest.mark.parametrize("case", ["linear", "circular"])
def test_a_run_that_shadows_an_orbit_to_t1_is_classed_periodic(planar, case):
    if case == "linear":
        pend, f, (u, v), t0 = PEND, LINEAR, planar_start(planar.q0, 0.0), planar.t0
    else:
        theta, beta = cone(CONE_PEND, 8.0, 3.0)
        pend, f, (u, v), t0 = CONE_PEND, CIRCULAR, cone_state(theta, beta, 3.0, 0.0), 0.0
    tr = simulate_sphere(pend, f, u, v, t0=t0, t1=t0 + 8.0, rtol=1e-12)
    assert tr.status == "survived"  # started on the orbit, round-off grows by the multiplier per period
    cls, why, orbit = classify_run(pend, f, tr, 1e-8, 1e-12)
    assert cls == "periodic" and "numerically closed" in why and "nothing is certified" in why
    assert orbit is not None and orbit.kind == ("stick_slip" if case == "linear" else "slip")


def test_a_survivor_without_a_period_stays_finite_horizon():
    f = PivotForcing(Forcing.multiharmonic([2.0, 2.0], [1.0, math.sqrt(2.0)], [0.0, 0.0]), ZERO)
    tr = simulate_sphere(SphericalPendulum(l=1.0, g=9.81, mu=0.0), f, [0.0, 0.0, 1.0], t1=0.5, rtol=1e-12)
    cls, _, orbit = classify_run(SphericalPendulum(l=1.0, g=9.81, mu=0.0), f, tr, 1e-8, 1e-12)
    assert tr.status == "survived" and cls == "finite_horizon" and orbit is None
