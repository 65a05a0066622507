"""The friction result family (nofall.families.friction, workflow/rules/friction.smk): config errors, the
library functions of its scripts, and that its rules are wired (one ``snakemake -n``)."""

from __future__ import annotations

import copy
import math
import re
import subprocess

import numpy as np
import pytest
from snakemake.utils import validate
from support import QUICK_RESULTS, ROOT, SNAKEMAKE

from nofall import Forcing, Friction, Pendulum
from nofall.families import friction as ff
from nofall.science import periodic

SCHEMA = ROOT / "workflow" / "schemas" / "friction.schema.yaml"
PEND = {"l": 1.0, "g": 9.81}
KEY = re.compile(r"^[a-z][a-z0-9_]*$")


def section(**over) -> dict:
    """The schema's default-filled section with ``over`` merged in (one level deep)."""
    sec = {k: copy.deepcopy(v) for k, v in over.items()}
    validate(sec, str(SCHEMA), set_default=True)
    return sec


# -- config errors -----------------------------------------------------------------------------------
def test_the_default_section_passes_the_cross_key_checks():
    ff.check_section(section())


@pytest.mark.parametrize("over, key", [
    ({"agreement": {"law": {"mu_s": 0.2, "mu_d": 0.3, "v_s": 0.1}}}, "friction.agreement.law: mu_d"),
    ({"shooting": {"cases": [{"name": "x", "law": {"mu_s": 0.1, "mu_d": 0.3, "v_s": 0.1},
                              "forcing": {"family": "constant", "a": 0.0}}]}}, "friction.shooting.cases[0].law: mu_d"),
    ({"shooting": {"cases": [{"name": "gauss", "law": {"mu_s": 0.5, "mu_d": 0.3, "v_s": 0.1},
                              "forcing": {"family": "constant", "a": 0.0}}]}}, "friction.shooting.cases names must differ"),
    ({"uniqueness": {"laws": [{"name": "a", "mu_s": 0.5, "mu_d": 0.3, "v_s": 0.1},
                              {"name": "a", "mu_s": 0.4, "mu_d": 0.3, "v_s": 0.1}]}}, "friction.uniqueness.laws names"),
    ({"uniqueness": {"laws": [{"name": "a", "mu_s": 0.1, "mu_d": 0.3, "v_s": 0.1}]}}, "friction.uniqueness.laws[0]: mu_d"),
    ({"uniqueness": {"r_min": 1.0, "r_max": 0.1}}, "friction.uniqueness.r_max"),
    ({"uniqueness": {"domain": {"p": [4.0, -4.0]}}}, "friction.uniqueness.domain.p"),
    ({"sweep": {"mu_d": 5.0, "ratios": [1.0, 3.0]}}, "friction.sweep.ratios"),
])
def test_cross_key_errors_name_the_key(over, key):
    with pytest.raises(ValueError, match=re.escape(key)):
        ff.check_section(section(**over))


def test_a_law_without_a_coefficient_names_it():
    with pytest.raises(ValueError, match="friction.x needs the key 'v_s'"):
        ff.law_from({"mu_s": 0.5, "mu_d": 0.3}, "friction.x")


# -- the Coulomb limit and the solvers -----------------------------------------------------------------
@pytest.mark.parametrize("solver, opts", [("event", {"rtol": 1e-12, "atol": 1e-12}), ("timestep", {"h": 1e-3}),
                                          ("reference", {"rtol": 1e-10, "atol": 1e-10})])
def test_coulomb_limit_row_of_an_arc_with_a_stick_is_zero(solver, opts):
    arc = {"mu": 0.5, "forcing": {"family": "harmonic", "amplitude": 3.0, "omega": 2.0}, "q0": 1.0, "p0": 2.0, "t1": 1.5}
    row = ff.limit_row(PEND, arc, 0, solver, opts, v_s=0.1)
    assert row["same_status"] and row["same_events"]
    # equal coefficients: mu_d + 0 * exp(..) is mu in every double, so the runs are the same (l = 1)
    assert row["max_dq"] == 0.0 and row["max_dp"] == 0.0 and row["max_dt"] == 0.0


def test_agreement_summary_has_first_order_python_solvers_and_a_close_reference():
    case = section()["agreement"]
    case.update(event=[1e-6, 1e-8, 1e-10], timestep=[4e-4, 2e-4], regularized=[1e-3, 4e-4])
    rows, summary = ff.agreement(PEND, case)
    assert summary["same_status"] and summary["n_stick"] >= 1 and summary["n_release"] >= 1
    assert 0.7 < summary["rates"]["timestep"] < 1.5 and 0.7 < summary["rates"]["regularized"] < 1.5
    assert summary["reference_distance"] < 1e-7 and summary["same_events_reference"]
    assert {r["solver"] for r in rows} == {"event", "timestep", "regularized", "reference"}


# -- uniqueness ---------------------------------------------------------------------------------------
def test_uniqueness_rows_finite_bound_holds_and_the_cusp_grows_like_delta_minus_one():
    sec = section(uniqueness={"n_bins": 6, "r_min": 1e-8, "r_max": 1e-3, "n_pairs": 800})["uniqueness"]
    summaries, bins = ff.uniqueness_rows(PEND, {**sec, "seed": 5})
    by = {s["name"]: s for s in summaries}
    assert set(by) == {"coulomb", "gauss", "exponential", "cusp"}
    for name in ("coulomb", "gauss", "exponential"):
        assert math.isfinite(by[name]["L"]) and not by[name]["violated"] and by[name]["max_ratio_same"] <= 1.0
    # the equal-coefficient law has the Coulomb bound, and a falling curve a larger one
    assert by["coulomb"]["L"] < by["gauss"]["L"]
    assert by["cusp"]["L"] == math.inf
    assert by["cusp"]["growth_exponent_near"] == pytest.approx(-0.5, abs=0.1)
    assert by["cusp"]["max_rho_near"] > 100.0 * by["coulomb"]["L"]
    assert len(bins) == 4 * 3 * 6
    # the cusp (delta = 0.5) leaves rest at the edge of the static band like t^2; the others have no branch
    assert by["cusp"]["branch_exponent"] == pytest.approx(by["cusp"]["branch_exponent_predicted"], rel=1e-3)
    assert by["cusp"]["branch_exponent_predicted"] == 2.0 and by["cusp"]["branch_max_rel_dev"] < 0.05
    assert all(math.isnan(by[n][f"branch_{k}"]) for n in ("coulomb", "gauss", "exponential") for k in ff.BRANCH_KEYS)
    assert set(ff.UNIQUENESS_COLUMNS) >= set(summaries[0])


# -- multipliers of a slip orbit ------------------------------------------------------------------------
def test_fd_multipliers_agree_with_the_variational_ones_for_an_equal_coefficient_law():
    # a slip orbit (mu = 0.3, A = g, omega = 3); for mu_s = mu_d the variational equations of
    # find_periodic are right, so the map's finite differences must reproduce them (to ~1e-7)
    forcing = Forcing.harmonic(9.81, 3.0)
    coulomb = Pendulum(1.0, 9.81, 0.3)
    orbit = periodic.find_periodic(coulomb, forcing, 1.4302554081707197, -1.2090245656847516, t0=4.1887902047863905)
    assert orbit is not None and orbit.kind == "slip"
    stribeck = Pendulum(1.0, 9.81, friction=Friction.stribeck(0.3, 0.3, 0.1))
    fd = ff.fd_multipliers(stribeck, forcing, orbit.q0, orbit.p0, orbit.t0, orbit.period)
    assert np.max(np.abs(fd)) == pytest.approx(orbit.max_multiplier, rel=1e-5)
    # the other multiplier (~1.5e-7) is at the differences' absolute error (~1e-7): only its smallness is seen
    assert np.min(np.abs(fd)) < 1e-5 and min(abs(complex(z)) for z in orbit.multipliers) < 1e-5


def test_fd_multipliers_of_a_viscous_slip_orbit_have_the_liouville_determinant():
    # viscous friction only: the field's divergence is -c, so det P' = exp(-c T) along any period
    # (Liouville). Variational equations without the viscous term (mu = 0) would give det 1.
    c, forcing = 0.5, Forcing.harmonic(3.0, 3.0)
    pend = Pendulum(1.0, 9.81, friction=Friction.stribeck(0.0, 0.0, 1.0, viscous=c))
    row = ff.shoot_row(PEND, pend.friction, {"family": "harmonic", "amplitude": 3.0, "omega": 3.0}, {"slope": 1.0},
                       20.0, {"n_grid": 129, "rtol": 1e-12, "atol": 1e-14}, name="viscous")
    assert row["survivor_class"] == "periodic" and row["multiplier_method"] == "fd_map"
    T = 2.0 * math.pi / 3.0
    fd = ff.fd_multipliers(pend, forcing, row["orbit_q"], row["orbit_p"], row["orbit_t"], T)
    # the determinant of a 2 x 2 difference quotient with entries ~|lambda_1| ~ 450 known to ~1e-9 relative
    # loses |lambda_1|^2 / det ~ 6e5: about 1e-3 relative (measured 3.7e-4). det = 1 would be off by 185 %.
    assert abs(np.prod(fd)) == pytest.approx(math.exp(-c * T), rel=2e-3)
    assert np.max(np.abs(fd)) == pytest.approx(row["max_multiplier"], rel=1e-12)


# -- shooting and classes ------------------------------------------------------------------------------
OPTS = {"n_grid": 65, "rtol": 1e-12, "atol": 1e-14}


def test_shooting_under_stribeck_finds_a_closed_periodic_orbit():
    law = Friction.stribeck(0.5, 0.3, 0.1)
    row = ff.shoot_row(PEND, law, {"family": "harmonic", "amplitude": 8.0, "omega": 3.0}, {"slope": 1.0}, 10.0,
                       OPTS, name="moving")
    assert row["kind"] == "moving" and row["survivor_class"] == "periodic"
    assert row["period_residual"] <= 1e-10 and row["max_multiplier"] > 1.0  # unstable: known as a fixed point only
    assert row["t_resolved"] > 0.0 and row["multiplier_method"] in ("stick_map", "fd_map")
    assert set(row) == set(ff.SHOOT_COLUMNS)


def test_permanent_equilibria_use_mu_s():
    # A = 3 m/s^2: above mu_d g = 2.94, below mu_s g = 4.9. Only the static coefficient holds the rod.
    spec = {"family": "harmonic", "amplitude": 3.0, "omega": 3.0}
    row = ff.shoot_row(PEND, Friction.stribeck(0.5, 0.3, 0.1), spec, {"slope": 1.0}, 10.0, OPTS)
    assert row["survivor_class"] == "permanent_equilibrium" and row["p0"] == 0.0
    coul = ff.shoot_row(PEND, Friction.stribeck(0.3, 0.3, 0.1), spec, {"slope": 1.0}, 10.0, OPTS)
    assert coul["survivor_class"] != "permanent_equilibrium"


# -- numbers --------------------------------------------------------------------------------------------
def _shoot(cls, ratio, t=10.0):
    row = {k: math.nan for k in ff.SHOOT_COLUMNS}
    row.update(name="sweep", mu_d=0.3, survivor_class=cls, ratio=ratio, t_survived=t, horizon=10.0, kind="moving",
               multiplier_method="", period_residual=1e-13 if cls == "periodic" else math.nan)
    return row


def test_headline_numbers_count_classes_and_have_macro_keys():
    limit = [{"arc": 0, "solver": s, "max_dq": 0.0, "max_dp": d, "same_events": True, "same_status": True}
             for s, d in (("event", 0.0), ("timestep", 0.0), ("reference", 2e-15))]
    agree = [{"solver": "event", "value": v, "sup_error": e} for v, e in ((1e-6, 1e-6), (1e-8, 1e-8), (1e-12, 0.0))]
    uniq = [{"name": "gauss", "mu_s": 0.5, "mu_d": 0.3, "v_s": 0.1, "L": 50.0, "max_ratio_same": 0.3, "max_ratio_straddle": -0.1, "max_ratio_near": 0.3,
             "max_rho_near": 15.0, "growth_exponent_near": 0.0, "violated": False, "delta": 2.0}]
    branch = {f"branch_{k}": v for k, v in zip(ff.BRANCH_KEYS, (0.0, 1.999, 2.0, 0.016, 4.6e-7, 1e-14, 1e-4))}
    uniq.append({**uniq[0], "name": "cusp", "delta": 0.5, **branch})
    uniq[0].update({f"branch_{k}": math.nan for k in ff.BRANCH_KEYS})
    sweep = [_shoot("periodic", 1.0), _shoot("permanent_equilibrium", 2.0), _shoot("finite_horizon", 2.0, 4.0)]
    sweep[0]["amp_over_g"], sweep[1]["amp_over_g"], sweep[2]["amp_over_g"] = 0.5, 0.5, 0.1
    shooting = [{**_shoot("periodic", 1.0), "name": "moving"}]
    out = ff.headline_numbers(limit, agree, uniq, shooting, sweep)
    assert all(KEY.match(k) for k in out)
    assert out["limit_max_diff_compiled"] == 0.0 and out["limit_max_diff_python"] == 2e-15
    assert out["agree_event_value"] == 1e-8 and out["agree_event_error"] == 1e-8  # not the reference rung
    assert out["sweep_n_points"] == 3 and out["sweep_n_periodic"] == 1 and out["sweep_n_all_time"] == 2
    assert out["sweep_n_reached_horizon"] == 2 and out["sweep_n_ratio_above_one_all_time"] == 1
    assert out["moving_class"] == "periodic" and out["gauss_l"] == 50.0
    assert out["moving_multiplier_source"] == "no computed multiplier"  # words, not the identifier ""
    assert out["sweep_n_static_only"] == 1  # the equilibrium at A/g = 0.5 > mu_d = 0.3
    # the edge slip branch: numbers for the law that has one (delta < 1) only
    assert out["cusp_branch_exponent"] == 1.999 and out["cusp_branch_max_rel_dev"] == 0.016
    assert not any(k.startswith("gauss_branch") for k in out)


def test_the_class_and_the_multiplier_source_read_as_words():
    rows = [{**_shoot("finite_horizon", 1.0), "name": "moving", "multiplier_method": "stick_map"},
            {**_shoot("periodic", 1.0), "name": "viscous", "multiplier_method": "fd_map"}]
    limit = [{"arc": 0, "solver": "event", "max_dq": 0.0, "max_dp": 0.0, "same_events": True, "same_status": True}]
    out = ff.headline_numbers(limit, [], [], rows, rows)
    assert out["moving_class"] == "finite horizon" and out["viscous_class"] == "periodic"
    assert out["moving_multiplier_source"] == "the slope of the stick-angle map"
    assert out["viscous_multiplier_source"] == "central differences of the period map"
    assert not any("_" in str(out[k]) for k in ("moving_class", "moving_multiplier_source", "viscous_multiplier_source"))


# -- the rules are wired ---------------------------------------------------------------------------------
TARGETS = [f"{QUICK_RESULTS}/friction/numbers.json", f"{QUICK_RESULTS}/friction/figures/sweep.png"]


def _dry_run(tmp_path, *extra):
    cmd = [str(SNAKEMAKE), "--snakefile", str(ROOT / "Snakefile"), "--directory", str(tmp_path), "-n", *TARGETS,
           "--configfile", str(ROOT / "config" / "quick.yaml"), *extra]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=tmp_path)


def test_the_family_rules_are_wired_and_a_bad_law_fails_before_the_dag(tmp_path):
    r = _dry_run(tmp_path)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    for rule in ("friction_validation", "friction_uniqueness", "friction_shooting", "friction_figures",
                 "friction_numbers"):
        assert re.search(rf"^{rule}\s+1$", out, re.M), (rule, out[-3000:])
    bad = tmp_path / "bad.yaml"
    bad.write_text("friction: {shooting: {cases: [{name: x, law: {mu_s: 0.2, mu_d: 0.3, v_s: 0.1}, "
                   "forcing: {family: constant, a: 0.0}}]}}\n")
    r = _dry_run(tmp_path, str(bad))
    out = r.stdout + r.stderr
    assert r.returncode != 0 and "friction.shooting.cases[0].law" in out and "mu_d" in out, out[-3000:]
    assert "Job stats" not in out and not (tmp_path / QUICK_RESULTS).exists()


# -- figures -------------------------------------------------------------------------------------------
def test_figures_write_pdf_and_png_from_table_rows(tmp_path):
    from nofall.figures import friction as fig

    agree = [{"solver": s, "value": v, "sup_error": e} for s, v, e in
             (("event", 1e-6, 1e-6), ("event", 1e-8, 1e-8), ("timestep", 1e-4, 1e-3), ("reference", 1e-11, 0.0))]
    summaries = [{"name": "gauss", "mu_s": 0.5, "mu_d": 0.3, "delta": 2.0, "L": 50.0},
                 {"name": "cusp", "mu_s": 0.5, "mu_d": 0.3, "delta": 0.5, "L": math.inf}]
    bins = [{"name": n, "kind": k, "r_at_max": r, "max_rho": v} for n in ("gauss", "cusp") for k in ("near", "same")
            for r, v in ((1e-6, 10.0), (1e-3, -1.0), (1e-2, 12.0))]
    sweep = [{**_shoot(c, ratio), "v_s": v, "amp_over_g": a, "mu_d": 0.3} for v in (0.05, 0.5)
             for ratio, a, c in ((1.0, 0.2, "permanent_equilibrium"), (2.0, 1.0, "periodic"), (2.0, 1.2, "none"))]
    for name, draw in (("agreement", lambda p: fig.agreement_figure(agree, p)),
                       ("uniqueness", lambda p: fig.uniqueness_figure(bins, summaries, p)),
                       ("sweep", lambda p: fig.sweep_figure(sweep, p))):
        paths = [tmp_path / f"{name}.pdf", tmp_path / f"{name}.png"]
        draw(paths)
        assert all(p.stat().st_size > 1000 for p in paths)
    with pytest.raises(ValueError, match="must not be empty"):
        fig.sweep_figure([], [tmp_path / "x.png"])
