"""Ważewski's argument on the sphere: exit azimuths over the disk of rest starts and the winding subdivision."""

from __future__ import annotations

import math

import numpy as np
import pytest

from nofall import Forcing
from nofall.core.survivor_classes import CLASSES
from nofall.science import survivors
from nofall.sphere import PivotForcing, SphericalPendulum, simulate_sphere, simulate_sphere_batch
from nofall.sphere.wazewski import _check_rim, wazewski_sphere
from nofall.sphere.winding import Sampler, disk_start, exit_map, loop_winding, rim, segment

PEND = SphericalPendulum(l=1.0, g=9.81, mu=0.5)
LINEAR = PivotForcing(x=Forcing.harmonic(8.0, 3.0), y=Forcing.constant(0.0))


class FakeSampler(Sampler):
    """E(x, y) = k * angle about a centre: a map of known winding k around the centre."""

    def __init__(self, k: int, centre=(0.1, -0.2), survivor=None):
        super().__init__(PEND, LINEAR, 0.0, 1.0, 1e-10)
        self.k, self.centre, self.survivor = k, centre, survivor

    def run(self, points):
        self.n_trajectories += len(points)
        out = []
        for x, y in points:
            if self.survivor is not None and math.dist((x, y), self.survivor) < 1e-12:
                out.append(("survived", math.nan, math.nan))
            else:
                out.append(("exit", self.k * math.atan2(y - self.centre[1], x - self.centre[0]), 1.0))
        return out


def square(x0, x1, y0, y1):
    c = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    return [segment(c[i], c[(i + 1) % 4]) for i in range(4)]


@pytest.mark.parametrize("k", [1, 2, -3, 0])
def test_loop_winding_counts_a_known_map_around_its_centre(k):
    assert loop_winding(FakeSampler(k), square(-1.0, 1.0, -1.0, 1.0), 4, 1e-12).winding == k
    # centre outside; 16 samples an edge: |k| = 3 turns faster than a coarse sampling can see (aliasing)
    assert loop_winding(FakeSampler(k), square(0.3, 1.0, -1.0, 1.0), 16, 1e-12).winding == 0
    assert loop_winding(FakeSampler(k), rim(), 8, 1e-12).winding == k


def test_the_rim_check_refuses_a_rim_that_does_not_wind_once():
    s = FakeSampler(2, centre=(0.0, 0.0))
    w = loop_winding(s, rim(), 8, 1e-12)
    assert w.winding == 2
    with pytest.raises(RuntimeError, match="the rim winds 2 times"):
        _check_rim(s, False, w)
    assert "need not wind once" in _check_rim(s, True, w)


def test_a_sample_that_survives_is_reported_as_the_survivor():
    s = FakeSampler(1, survivor=(0.0, -1.0))  # the midpoint of the bottom edge of [-1, 1]^2
    w = loop_winding(s, square(-1.0, 1.0, -1.0, 1.0), 4, 1e-12)
    assert w.winding is None and w.survivor == (0.0, -1.0) and not w.jump


def test_a_shared_edge_gets_the_same_samples_both_ways():
    s = FakeSampler(2)
    a = loop_winding(s, square(-1.0, 0.0, -1.0, 1.0), 16, 1e-12)
    n = s.n_trajectories
    b = loop_winding(s, square(0.0, 1.0, -1.0, 1.0), 16, 1e-12)
    whole = loop_winding(s, square(-1.0, 1.0, -1.0, 1.0), 16, 1e-12)
    assert (a.winding, b.winding, whole.winding) == (0, 2, 2)
    shared = segment((0.0, -1.0), (0.0, 1.0))[0]
    assert shared(0.25) == segment((0.0, 1.0), (0.0, -1.0))[0](0.25) and n > 0


def test_a_start_on_the_horizontal_falls_at_once_at_its_own_azimuth():
    phi = np.linspace(-math.pi, math.pi, 13)[:-1]
    U = np.c_[np.cos(phi), np.sin(phi), np.zeros_like(phi)]
    b = simulate_sphere_batch(PEND, LINEAR, U, np.zeros_like(U), 0.5, 20.0)
    assert list(b["status"]) == ["exit"] * phi.size
    assert np.all(b["exit_time"] == 0.5) and np.abs(b["exit_azimuth"] - phi).max() <= 1e-15
    tr = simulate_sphere(PEND, LINEAR, U[3], t0=0.5, t1=20.0)
    assert tr.status == "exit" and tr.events == [(0.5, "exit")]


def test_a_start_held_on_the_horizontal_stays_there():
    f = PivotForcing(x=Forcing.constant(30.0), y=Forcing.constant(0.0))  # mu |a| = 15 > g: lying flat holds
    tr = simulate_sphere(PEND, f, [-1.0, 0.0, 0.0], t1=1.0)
    assert tr.status == "survived" and tr.u[-1].tolist() == [-1.0, 0.0, 0.0]


def test_a_slow_stop_below_the_step_floor_is_a_stop_at_tight_rtol():
    u = np.array([0.12706470362873296, 0.013155617496424965, 0.9918071842954305])
    tr = simulate_sphere(PEND, LINEAR, u, t1=6.5, rtol=1e-12)
    loose = simulate_sphere(PEND, LINEAR, u, t1=6.5, rtol=1e-10)
    assert tr.status == loose.status == "exit" and abs(tr.exit_time - loose.exit_time) < 1e-8


def test_a_release_lying_flat_falls_at_once_at_its_own_azimuth():
    f = PivotForcing(x=Forcing.harmonic(25.0, 3.0, phase=math.pi / 2), y=Forcing.harmonic(25.0, 3.0))
    tr = simulate_sphere(PEND, f, [1.0, 0.0, 0.0], t1=4.0)  # held at t = 0 (mu |a| > g), until a turns away
    (t_rel, k_rel), (t_exit, k_exit) = tr.events
    assert (k_rel, k_exit) == ("release", "exit") and 0.0 < t_rel == t_exit == tr.exit_time
    assert tr.status == "exit" and tr.exit_azimuth == 0.0


def test_lying_flat_held_for_all_time_is_class_boundary():
    f = PivotForcing(x=Forcing.constant(30.0), y=Forcing.constant(0.0))  # mu |a| = 15 > g at every t
    r = wazewski_sphere(PEND, f, t1=2.0, tol=1e-3, rtol=1e-10)
    assert r.survivor_class == "boundary" and r.t_direct == 2.0 and r.start[0] == 0.5 * math.pi
    assert abs(math.remainder(r.start[1], math.pi)) < 1e-12 and "mu sup|a| >= g" in r.rim_check


def test_lying_flat_held_only_for_a_while_is_not_class_boundary():
    f = PivotForcing(x=Forcing.harmonic(25.0, 3.0, phase=math.pi / 2), y=Forcing.harmonic(25.0, 3.0))
    r = wazewski_sphere(PEND, f, t1=2.0, tol=1e-3, rtol=1e-10)  # mu sup|a| > g, yet a(t) turns
    assert r.rim_winding == 1 and r.survivor_class != "boundary" and "mu sup|a| >= g" in r.rim_check


def test_exit_map_marks_starts_outside_the_disk_and_maps_the_rest():
    x, y = np.meshgrid(np.linspace(-1.0, 1.0, 5), np.linspace(-1.0, 1.0, 5))
    m = exit_map(PEND, LINEAR, x, y, t1=3.0)
    outside = np.hypot(x, y) > 1.0
    assert np.all(m.status[outside] == "outside") and np.all(np.isnan(m.exit_azimuth[outside]))
    rim_pts = np.isclose(np.hypot(x, y), 1.0)
    assert np.allclose(m.exit_azimuth[rim_pts], np.arctan2(y, x)[rim_pts], atol=1e-15)
    assert set(m.status[~outside]) <= {"exit", "survived"}
    centre = m.status[2, 2] == "survived" or m.exit_time[2, 2] > 0.0
    assert centre and m.theta[2, 2] == 0.0


def test_bad_arguments_are_refused_by_name():
    with pytest.raises(ValueError, match="t1 must be > t0"):
        wazewski_sphere(PEND, LINEAR, 0.0)
    with pytest.raises(ValueError, match="tol"):
        wazewski_sphere(PEND, LINEAR, 1.0, tol=-1.0)
    with pytest.raises(ValueError, match="n_edge"):
        wazewski_sphere(PEND, LINEAR, 1.0, n_edge=1)
    with pytest.raises(ValueError, match="pend must be"):
        wazewski_sphere("pend", LINEAR, 1.0)
    with pytest.raises(ValueError, match="x and y must be finite"):
        exit_map(PEND, LINEAR, [math.nan], [0.0], 1.0)


def test_the_survivor_classes_are_the_planar_ones():
    assert CLASSES == survivors.CLASSES


def test_disk_start_puts_points_off_the_disk_on_the_horizontal():
    assert disk_start(3.0, 4.0).tolist() == [0.6, 0.8, 0.0]
    assert abs(np.linalg.norm(disk_start(0.3, -0.4)) - 1.0) < 1e-15


@pytest.mark.parametrize("forcing", ["linear", "circular"])
def test_the_subdivision_locates_a_start_in_a_cell_of_non_zero_winding(forcing):
    f = LINEAR if forcing == "linear" else PivotForcing(x=Forcing.harmonic(8.0, 3.0, phase=math.pi / 2),
                                                        y=Forcing.harmonic(8.0, 3.0))
    pend = PEND if forcing == "linear" else SphericalPendulum(l=1.0, g=9.81, mu=0.3)
    r = wazewski_sphere(pend, f, t1=4.0, tol=1e-3, rtol=1e-10)
    assert r.rim_winding == 1 and r.cells[0].winding == 1 and all(c.winding != 0 for c in r.cells)
    assert [c.size for c in r.cells] == sorted((c.size for c in r.cells), reverse=True)
    assert r.survivor_class in CLASSES and r.n_trajectories > sum(c.n_new for c in r.cells)
    if r.located == "cell_centre":
        assert r.cell_size <= 1e-3
    if r.located == "survivor_sample":
        assert r.t_direct == 4.0
    x, y = r.start_xy
    last = r.cells[-1]
    assert last.x0 - 1e-15 <= x <= last.x1 + 1e-15 and last.y0 - 1e-15 <= y <= last.y1 + 1e-15
    assert math.isclose(math.sin(r.start[0]), min(1.0, math.hypot(x, y)), abs_tol=1e-15)
    assert "the rim winds once" in r.rim_check
    # the located start stays up as long as its neighbours 0.01 away, and longer than those 0.05 away
    for d, far in ((0.01, False), (0.05, True)):
        U = np.array([disk_start(x + dx, y + dy) for dx, dy in ((d, 0.0), (-d, 0.0), (0.0, d), (0.0, -d))])
        b = simulate_sphere_batch(pend, f, U, np.zeros_like(U), 0.0, 4.0, 1e-10)
        t_up = np.where(b["status"] == "exit", b["exit_time"], 4.0)
        assert t_up.max() < r.t_direct if far else t_up.max() <= r.t_direct, (d, t_up, r.t_direct)


def _same(a, b):
    return [v[0] for v in a] == [v[0] for v in b] and np.array_equal([v[1:] for v in a], [v[1:] for v in b],
                                                                     equal_nan=True)


def test_the_sampler_counts_survival_against_its_horizon_without_running_again():
    pts = [(0.3, 0.1), (0.05, 0.02), (-0.6, 0.4), (0.0, 0.9)]
    s = Sampler(PEND, LINEAR, 0.0, 3.0, 1e-10, horizon=0.5)
    early = s.run(pts)
    n = s.n_trajectories
    s.raise_horizon(3.0)
    late = s.run(pts)
    assert s.n_trajectories == n == len(pts)
    assert _same(late, Sampler(PEND, LINEAR, 0.0, 3.0, 1e-10).run(pts))  # the same runs as a horizon of t1
    moved = 0
    for a, b in zip(early, late):
        if b[0] == "exit" and b[2] <= 0.5:
            assert _same([a], [b])
        else:
            assert a[0] == "survived"
            moved += b[0] == "exit"
    assert moved >= 1  # a start that falls between the two horizons counts as a survivor of the first
    with pytest.raises(ValueError, match="horizon must lie in"):
        s.raise_horizon(2.0)
    with pytest.raises(ValueError, match="horizon must lie in"):
        Sampler(PEND, LINEAR, 0.0, 3.0, 1e-10, horizon=4.0)


CIRCULAR = PivotForcing(x=Forcing.harmonic(8.0, 3.0, phase=math.pi / 2), y=Forcing.harmonic(8.0, 3.0))


def test_a_rising_horizon_lets_the_splits_pass_beside_the_survivors():
    # Under circular forcing the starts that stay up to the horizon gather around the cone's stable set,
    # shrinking ~534 times a period: at t1 = 2 s a split of a cell of ~0.05 already meets one; with the
    # horizon free to rise to 6 s the splits pass beside them down to a cell of 1e-6.
    pend = SphericalPendulum(l=1.0, g=9.81, mu=0.3)
    fixed = wazewski_sphere(pend, CIRCULAR, t1=2.0, tol=1e-6, rtol=1e-12)
    risen = wazewski_sphere(pend, CIRCULAR, t1=2.0, tol=1e-6, rtol=1e-12, t1_max=6.0)
    assert fixed.located == "survivor_sample" and fixed.cell_size > 1e-3 and fixed.horizon == 2.0
    # the located start stays up to the horizon, in (or on the edge of a child of) a cell of size <= tol
    assert risen.located in ("cell_centre", "survivor_sample") and risen.cell_size <= 1e-6
    assert 2.0 < risen.horizon <= 6.0 and risen.t_direct == risen.horizon and risen.t1 == 2.0
    assert all(c.winding != 0 for c in risen.cells) and risen.survivor_class == "periodic"
    hs = [c.t1 for c in risen.cells]
    assert hs == sorted(hs) and hs[0] == 2.0 and hs[-1] == risen.horizon
    k = hs.count(2.0)  # up to the first rise, the same cells as at the fixed horizon
    assert [(c.x0, c.x1, c.y0, c.y1, c.winding) for c in risen.cells[:k]] == \
        [(c.x0, c.x1, c.y0, c.y1, c.winding) for c in fixed.cells[:k]]
    with pytest.raises(ValueError, match="t1_max must be >= t1"):
        wazewski_sphere(pend, CIRCULAR, t1=4.0, t1_max=3.0)


def test_the_cell_floor_is_h_min_for_equal_moduli_and_coarser_for_unequal_ones():
    from nofall.sphere.wazewski import cell_floor

    assert cell_floor(534.0, 534.0, 1e-10) == pytest.approx(1e-10, rel=1e-12)
    assert cell_floor(2.43, 89.8, 1e-10) == pytest.approx(1e-10 ** (math.log(2.43) / math.log(89.8)))
    assert 0.01 < cell_floor(89.8, 2.43, 1e-10) < 0.012  # the planar orbit seen in the sphere
    assert math.isnan(cell_floor(89.8, 1.0, 1e-10)) and math.isnan(cell_floor(math.nan, 2.0, 1e-10))


def test_under_linear_forcing_the_subdivision_stops_near_the_cell_floor_and_keeps_its_survivor():
    # The planar stick-slip orbit (multipliers 89.8 in the plane, 2.43 across) bounds the cells doubles
    # can decide near ~0.01 (cell_floor): the rising horizon ends in an undecided split there, and the
    # survivor that made the horizon rise last, which stays up to its horizon, is the located start.
    from nofall.sphere.wazewski import H_MIN_RTOL, cell_floor

    r = wazewski_sphere(PEND, LINEAR, t1=2.0, tol=1e-6, rtol=1e-12, t1_max=14.0)
    assert r.located == "survivor_sample" and r.cell_size > 1e-6 and 2.0 < r.horizon < 14.0
    assert r.t_direct == r.horizon and r.survivor_class == "periodic" and r.orbit.kind == "stick_slip"
    m1, m2 = (abs(z) for z in r.orbit.multipliers[:2])
    assert 0.1 < r.cell_size / cell_floor(m1, m2, H_MIN_RTOL * 1e-12) < 10.0
