"""The proved atlas: certificate attempts on sweep rows, the atlas table's columns, its counts, the figure."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest

from nofall.families import certificates as family
from nofall.science import atlas, sweeps

MU, R = 0.5, 8.0 / 9.81  # the stick-slip orbit of a = 8 sin 3t (A = (A/g) g as a double)
SWEEP = sweeps.Sweep(name="w3", forcing={"family": "harmonic", "omega": 3.0}, mu=(MU,), amp_over_g=(R,))


def _row(cls: str = "periodic", **kw) -> dict:
    row = {c: (math.nan if t is float else t()) for c, t in sweeps.COLUMNS.items()}
    row.update(sweep="w3", i_mu=0, i_amp=0, mu=MU, amp_over_g=R, status="ok", found=True, survivor_class=cls,
               bracket_kind="opposite", orbit_q0=1.4435, orbit_p0=0.0, orbit_t0=0.1875, orbit_period=2 * math.pi / 3)
    row.update(kw)
    return row


@pytest.fixture(scope="module")
def good() -> tuple[dict, float]:
    return atlas.attempt(SWEEP, _row(), radii=(1e-7,))


def test_a_stick_slip_row_is_certified_unique_and_unstable(good):
    row, cpu = good
    assert list(row) == list(atlas.COLUMNS)
    assert row["certified"] and row["cert_reason"] == "certified" and row["orbit_kind"] == "stick_slip"
    assert row["radius"] == 1e-7 and row["unique"] and row["unstable"]
    from flint import arb

    m = arb(row["multiplier"])
    assert m > 89.7 and m < 89.9  # the floating-point multiplier is 89.808
    assert 0.0 < float(row["q_lo"]) < 1.4435 < float(row["q_hi"]) < math.pi
    assert cpu > 0.0


def test_a_row_away_from_any_orbit_fails_with_the_reason():
    row, _ = atlas.attempt(SWEEP, _row(orbit_q0=1.30), radii=(1e-7, 1e-5), fine_radii=())
    assert row["attempted"] and not row["certified"]
    assert "no stick-slip orbit" in row["cert_reason"] and row["radius"] == 1e-5  # both radii tried
    row, _ = atlas.attempt(SWEEP, _row(orbit_q0=1.30), radii=(1e-7,), fine_radii=(1e-11,))
    assert not row["certified"] and row["radius"] == 1e-11  # the fine radius is tried after the others


def test_a_slip_orbit_is_attempted_with_the_slip_radii():
    sw = sweeps.Sweep(name="w3", forcing={"family": "harmonic", "omega": 3.0}, mu=(0.0,), amp_over_g=(3.0 / 9.81,))
    row, _ = atlas.attempt(sw, _row(mu=0.0, amp_over_g=3.0 / 9.81, orbit_q0=math.pi / 2, orbit_p0=-0.4755, orbit_t0=0.0),
                           slip_radii=(1e-9,))
    assert row["orbit_kind"] == "slip" and row["certified"] and row["radius"] == 1e-9 and row["unique"]


def test_rows_that_are_not_periodic_or_lack_the_orbit_are_not_proved():
    row, cpu = atlas.attempt(SWEEP, _row("finite_horizon"))
    assert (row["attempted"], row["certified"], row["cert_reason"], cpu) == (False, False, "not periodic", 0.0)
    row, _ = atlas.attempt(SWEEP, _row(orbit_q0=math.nan))
    assert row["attempted"] and not row["certified"] and "no orbit point" in row["cert_reason"]


def test_a_law_whose_common_period_is_too_long_is_refused_with_a_reason():
    # 1.0 and 1.001 rad/s have the common period 2 pi / 0.001, 1001 periods of the faster mode
    sw = sweeps.Sweep(name="w3", forcing={"family": "multiharmonic", "weights": [1.0, 0.5], "omegas": [1.0, 1.001]},
                      mu=(MU,), amp_over_g=(R,))
    row, _ = atlas.attempt(sw, _row(orbit_period=2000 * math.pi))
    assert not row["certified"] and row["cert_reason"].startswith("not certifiable")
    assert "no common period within 1000" in row["cert_reason"]


def test_the_cpu_budget_ends_an_attempt_with_that_reason():
    row, cpu = atlas.attempt(SWEEP, _row(), radii=(1e-7,), budget=0.01)
    assert not row["certified"] and row["cert_reason"] == "CPU budget of 0.01 s exceeded"


@pytest.mark.parametrize("kw, match", [({"radii": ()}, "radii"), ({"slip_radii": (0.0,)}, r"slip_radii\[0\]"),
                                       ({"fine_radii": (-1e-11,)}, r"fine_radii\[0\]"),
                                       ({"budget": -1.0}, "budget")])
def test_bad_options_name_the_argument(kw, match):
    with pytest.raises(ValueError, match=match):
        atlas.attempt(SWEEP, _row(), **kw)


def _atlas_rows() -> list[dict]:
    base = {c: (t() if t is not float else math.nan) for c, t in atlas.COLUMNS.items()}
    rows = []
    for i, (att, cert, same, uniq, unst, reason) in enumerate([
            (True, True, False, True, True, "certified"), (True, True, False, False, False, "certified"),
            (True, False, False, False, False, "R(J_lo) - J_lo = 1 and R(J_hi) - J_hi = 2 are not of proved opposite signs: no"),
            (True, False, True, False, False, "CPU budget of 10 s exceeded"), (False, False, False, False, False, "not periodic")]):
        rows.append({**base, "sweep": "a" if i < 4 else "b", "i_amp": i, "attempted": att, "certified": cert,
                     "same_side": same, "unique": uniq, "unstable": unst, "cert_reason": reason})
    return rows


def test_the_counts_per_sweep_keep_same_side_runs_apart():
    n = atlas.numbers(_atlas_rows())
    assert (n["atlas_a_attempted"], n["atlas_a_certified"], n["atlas_a_failed"]) == (3, 2, 1)
    assert (n["atlas_a_certified_unique"], n["atlas_a_certified_unstable"]) == (1, 1)
    assert (n["atlas_a_same_side_attempted"], n["atlas_a_same_side_certified"]) == (1, 0)
    assert n["atlas_b_attempted"] == 0 and n["atlas_attempted"] == 3
    assert n["atlas_a_failed_no_proved_sign_change"] == 1 and n["atlas_failed_no_proved_sign_change"] == 1
    assert n["atlas_b_failed_no_proved_sign_change"] == 0 and n["atlas_failed_other"] == 0
    assert sum(v for k, v in n.items() if k.startswith("atlas_a_failed_")) == n["atlas_a_failed"]
    assert atlas.reason_class("something new") == "other"


def test_the_family_counts_the_points_certified_at_a_fine_radius():
    from nofall.families.certificates import atlas_numbers

    rows = _atlas_rows()
    rows[0]["radius"], rows[1]["radius"] = 1e-11, 1e-7  # certified; the other rows are not
    rows[2]["radius"] = 1e-11
    sec = {"radii": (1e-7, 1e-5), "slip_radii": (1e-8,), "fine_radii": (1e-11,), "budget": 10.0, "sweeps": ("a", "b")}
    n = atlas_numbers(rows, sec)
    assert n["atlas_certified_fine"] == 1 and n["atlas_n_fine_radii"] == 1 and n["atlas_fine_radius_first"] == 1e-11
    n = atlas_numbers(rows, {**sec, "fine_radii": ()})
    assert n["atlas_certified_fine"] == 0 and n["atlas_n_fine_radii"] == 0 and "atlas_fine_radius_first" not in n


@pytest.mark.parametrize("reason, key", [
    ("R(q) - q has no sign change within 0.002 of q = 0.0962170281204: no periodic orbit near q0", "no_orbit_near_start"),
    ("not certifiable: the constant law of amplitude 9.81 has no period", "not_certifiable"),
    ("forcing law 'random_smooth' {} has incommensurate frequencies: it has no period", "not_certifiable"),
    ("orbit period 2.5 s is not a multiple of the forcing period 2.0 s", "not_certifiable")])
def test_a_missing_orbit_is_not_counted_as_a_law_without_a_period(reason, key):
    assert atlas.reason_class(reason) == key


def test_run_chunk_gives_a_timing_row_per_point_and_refuses_another_sweep():
    rows, timing = atlas.run_chunk(SWEEP, [_row("none"), _row("boundary", i_amp=1)])
    assert [r["i_amp"] for r in rows] == [0, 1] and [t["i_amp"] for t in timing] == [0, 1]
    with pytest.raises(ValueError, match="sweep"):
        atlas.run_chunk(SWEEP, [_row(sweep="other")])


def test_a_sweep_row_records_the_orbit_point_of_its_survivor():
    surv = SimpleNamespace(s=1.5, q0=1.4, p0=0.0, bracket=(1.4, 1.5), interval=None, t_survived=1.0, min_margin=0.1,
                           kind="moving", survival_fraction=0.0, confirmed=False, confirmation="", horizon=1.0,
                           survivor_class="periodic", orbit_point=(1.44, 0.0, 0.19, 2.09), bracket_sides=(-1, 1))
    fields = sweeps._survivor_fields(surv, SWEEP)
    assert [fields[c] for c in sweeps.ORBIT_COLUMNS] == [1.44, 0.0, 0.19, 2.09]
    assert set(sweeps.ORBIT_COLUMNS) <= set(sweeps.COLUMNS)
    fields = sweeps._survivor_fields(SimpleNamespace(**{**vars(surv), "orbit_point": ()}), SWEEP)
    assert all(math.isnan(fields[c]) for c in sweeps.ORBIT_COLUMNS)


SWEEPS = {"w1": SWEEP, "c": sweeps.Sweep(name="c", forcing={"family": "constant"}, mu=(0.5,), amp_over_g=(1.0,))}


def test_the_atlas_section_has_defaults_and_names_bad_keys():
    a = family.atlas_section({"atlas": {"figure_sweep": "w1"}}, SWEEPS)
    assert a["sweeps"] == ["w1", "c"] and a["radii"] == [1e-9, 1e-7, 1e-5] and a["budget"] == 10.0
    assert a["fine_radii"] == [1e-11] and family.atlas_section({"atlas": {"figure_sweep": "w1", "fine_radii": []}},
                                                              SWEEPS)["fine_radii"] == []
    for sec, match in [({"sweeps": ["w1", "x"], "figure_sweep": "w1"}, r"atlas.sweeps\[1\].*'x'"),
                       ({"figure_sweep": "c"}, "figure_sweep.*'c'"),
                       ({"figure_sweep": "w1", "radii": [1e-5, 1e-7]}, "atlas.radii"),
                       ({"figure_sweep": "w1", "fine_radii": [0.0]}, "atlas.fine_radii"),
                       ({"figure_sweep": "w1", "budget": 0}, "atlas.budget")]:
        with pytest.raises(ValueError, match=match):
            family.atlas_section({"atlas": sec}, SWEEPS)
    assert family.atlas_paths(SWEEPS, ["w1"], "d") == ["d/chunks/w1/mu0.csv"]


def test_the_figure_draws_classes_certified_points_and_boxes(tmp_path, good):
    from nofall.figures.atlas import plot_atlas

    srow = {**_row(), "flat_permanent": False, "family": "harmonic"}
    fig = plot_atlas([srow], [good[0]], [tmp_path / "a.pdf", tmp_path / "a.png"], title="t",
                     boxes=[(0.45, 0.55, 0.8, 0.83)])
    assert (tmp_path / "a.pdf").stat().st_size > 0 and (tmp_path / "a.png").stat().st_size > 0
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "certified, proved unstable" in labels and "proved parameter box" in labels
    assert not any("_" in s for s in labels)
    with pytest.raises(ValueError, match=r"boxes\[0\]"):
        plot_atlas([srow], [], boxes=[(1.0, 0.0, 0.0, 1.0)])


def test_a_strongly_expanding_slip_orbit_is_handed_to_the_proof():
    # mu = 0.4, a = 19.62 sin 3t: a slip orbit with multiplier ~4e3, whose float residual cannot reach
    # the 1e-12 of Newton's stopping test; the sweep's orbit point closes to 1e-13 and the box proves it
    sw = sweeps.Sweep(name="w3", forcing={"family": "harmonic", "omega": 3.0}, mu=(0.4,), amp_over_g=(2.0,))
    row, _ = atlas.attempt(sw, _row(mu=0.4, amp_over_g=2.0, orbit_q0=1.4158169707392898, orbit_p0=-2.2729271318947375,
                                    orbit_t0=0.0), slip_radii=(1e-10,))
    assert row["orbit_kind"] == "slip" and row["certified"], row["cert_reason"]
    assert row["unique"] and row["unstable"]


# mu = 1, a = 23.544 sin 3t: the sweep's orbit point is a slipping state (p != 0) of an orbit that sticks
# twice a period, so the slip-only box cannot hold it; the stick-slip proof starts from its longest stick
STICKY = sweeps.Sweep(name="w3", forcing={"family": "harmonic", "omega": 3.0}, mu=(1.0,), amp_over_g=(2.4000000000000004,))
STICKY_ROW = dict(mu=1.0, amp_over_g=2.4000000000000004, orbit_q0=1.3402656800340609, orbit_p0=-1.4346067880983095,
                  orbit_t0=0.0)


def test_a_slipping_orbit_point_of_an_orbit_that_sticks_gets_the_stick_slip_proof(tmp_path):
    import json

    from nofall.rigorous.certify import check_certificate

    row, _ = atlas.attempt(STICKY, _row(**STICKY_ROW), radii=(1e-9,))
    assert row["orbit_kind"] == "stick_slip" and row["certified"], row["cert_reason"]
    start = atlas._stick_slip_start(STICKY, _row(**STICKY_ROW))
    assert start is not None and 0.0 <= start[1] < 2 * math.pi / 3
    cert = atlas._prove(STICKY, _row(**STICKY_ROW), 1e-9, 128, start)
    assert [cert["q_bounds"][0], cert["q_bounds"][1]] == [row["q_lo"], row["q_hi"]]
    path = tmp_path / "c.json"
    path.write_text(json.dumps(cert))
    assert check_certificate(str(path)) is True


def test_the_slip_only_proof_of_that_orbit_still_fails_on_its_stick():
    from nofall.rigorous.balls import CertificationFailed

    with pytest.raises(CertificationFailed, match="not slip-only|does not slip"):
        atlas._prove(STICKY, _row(**STICKY_ROW), 1e-10, 128, None)


def test_a_stop_near_a_tangency_is_proved_with_a_fine_j_and_rechecks(tmp_path):
    # mu = 0.8, a = 13.734 sin t: a stop comes so close to a tangency that with J of radius 1e-9 or wider
    # the sign of p on a step stays undecided; J of radius 1e-11 proves the orbit
    import json

    from nofall.rigorous.certify import check_certificate

    sw = sweeps.Sweep(name="w3", forcing={"family": "harmonic", "omega": 1.0}, mu=(0.8,), amp_over_g=(1.4000000000000001,))
    r = _row(mu=0.8, amp_over_g=1.4000000000000001, orbit_q0=1.834935672040408, orbit_p0=0.0,
             orbit_t0=10.065547311283641, orbit_period=2 * math.pi)
    row, _ = atlas.attempt(sw, r, radii=(1e-9,), fine_radii=())
    assert not row["certified"] and "cannot prove the sign of stop" in row["cert_reason"]
    row, _ = atlas.attempt(sw, r, radii=(1e-9,), fine_radii=(1e-11,))
    assert row["certified"] and row["radius"] == 1e-11 and row["orbit_kind"] == "stick_slip", row["cert_reason"]
    path = tmp_path / "c.json"
    path.write_text(json.dumps(atlas._prove(sw, r, 1e-11, 128, atlas._stick_slip_start(sw, r))))
    assert check_certificate(str(path)) is True
