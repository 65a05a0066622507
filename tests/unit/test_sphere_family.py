"""The sphere result family (nofall.families.sphere, workflow/rules/sphere.smk): config errors, the
validation items it runs (one-sided Lipschitz sampling, eps(delta), work-precision), the motions that never
fall (Ważewski per case, rest or a proved cone), its numbers, its figures, that its rules are wired (one
``snakemake -n``), and its notebook under papermill on a small result set made with the same library calls
(its live checks pass; a tampered table fails them)."""

from __future__ import annotations

import copy
import math
import re
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from support import QUICK_RESULTS, ROOT, notebook_kernel, run_snakemake
from support.sphere import KEY, schemas_of_the_repository, section

from nofall.artifact import notebook_params
from nofall.artifact.configerrors import describe
from nofall.artifact.summary import HEADLINES
from nofall.core import io
from nofall.families import sphere as sf
from nofall.families import sphere_survivors as ss
from nofall.science import sphere_precision as P
from nofall.science.sphere_validation import circular, fitted_order
from nofall.sphere import SphericalPendulum

PEND = {"l": 1.0, "g": 9.81}


# -- config errors -----------------------------------------------------------------------------------
def test_the_default_section_passes_the_cross_key_checks():
    sf.check_section(section())


@pytest.mark.parametrize("over, key", [
    ({"planar_limit": {"cases": [{"name": "a", "q0": 1.0, "p0": 0.0, "amplitude": 1.0, "omega": 1.0, "mu": 0.1}] * 2}},
     "sphere.planar_limit.cases names"),
    ({"cones": {"mu": 1.0, "amplitude": 5.0}}, "sphere.cones.amplitude"),
    ({"stick_caps": {"mu": 2.0, "a": [15.0, 0.0]}}, "sphere.stick_caps"),
    ({"lipschitz": {"v_max": 1.0, "regions": {"fast": [0.5, 2.0]}}}, "sphere.lipschitz.regions.fast"),
    ({"eps_delta": {"theta": 0.1, "deltas": [0.1, 1e-3]}}, "sphere.eps_delta.deltas"),
])
def test_cross_key_errors_name_the_key(over, key):
    with pytest.raises(ValueError, match=re.escape(key)):
        sf.check_section(section(**over))


@pytest.mark.parametrize("over, key", [({"cones": {"periods": 0}}, "sphere.cones.periods"),
                                       ({"stick_caps": {"n_start": 4}}, "n_start"),
                                       ({"regularized": {"eps": [1e-2]}}, "sphere.regularized.eps")])
def test_a_bad_value_gets_an_error_naming_its_key(over, key):
    with pytest.raises(jsonschema.ValidationError) as err:
        schemas_of_the_repository().validate(copy.deepcopy(over), "sphere.schema.yaml")
    assert key in describe(err.value, "sphere")


def test_an_item_reads_only_its_subsection_and_the_seed():
    sec = section()
    assert sf.item_section(sec, "cones") == {"seed": sec["seed"], "cones": sec["cones"]}


def test_an_unknown_item_is_refused_by_name():
    with pytest.raises(ValueError, match="'planar'"):
        sf.run_item("planar", PEND, section())


# -- the one-sided Lipschitz bound, sampled ------------------------------------------------------------
def test_the_slip_field_is_one_sided_lipschitz_and_the_reversed_friction_is_not():
    pend, f = SphericalPendulum(1.0, 9.81, 0.5), circular(8.0, 3.0)
    rows = P.lipschitz_rows(pend, f, 3.0, 300, 11, {"near_rest": (1e-9, 1e-3), "moving": (0.1, 3.0)})
    L = P.lipschitz_bound(pend, f, 3.0)
    # L = c1/2 + c2, c1 = 1 + ((2 + mu) G + l V^2)/l, c2 = 2 V (1 + mu); G = |(g, sup|a|)| with sup|a|
    # bounded by the components' bounds, |(8, 8)|
    assert L == pytest.approx(0.5 * (1 + 2.5 * math.hypot(9.81, math.hypot(8.0, 8.0)) + 9.0) + 6.0 * 1.5, rel=1e-14)
    slip = {r["region"]: r for r in rows if r["field"] == "slip"}
    control = {r["region"]: r for r in rows if r["field"] == "reversed"}
    assert all(r["within_bound"] and r["bound"] == L for r in slip.values())
    assert not control["near_rest"]["within_bound"] and control["near_rest"]["max_ratio"] > 2 * L


def test_eps_of_delta_at_a_stop_is_linear_in_delta():
    rows = P.eps_delta_rows(SphericalPendulum(1.0, 9.81, 0.5), 0.3, 0.0, 0.5, 1.0, [1e-3, 1e-6])
    assert all(r["events"] == "stick" and r["status"] == "survived" for r in rows)
    assert all(0.0 < r["ratio"] <= 1.1 for r in rows)
    assert max(r["stop_time_diff"] for r in rows if r["delta"] == 1e-6) < 1e-6


def test_the_event_solvers_error_falls_with_its_work_at_a_high_order():
    rows = P.work_precision_rows(SphericalPendulum(1.0, 9.81, 0.5), 8.0, 3.0, 0.3, 0.2, 0.4,
                                 [1e-5, 1e-7, 1e-9], [1e-3, 1e-5], 1e-2)
    event = [r for r in rows if r["solver"] == "event"]
    assert [r["error"] for r in event] == sorted((r["error"] for r in event), reverse=True)
    assert event[0]["order"] > 3.0 and all(r["status"] == "survived" for r in event)


def test_the_fitted_order_is_the_log_log_slope():
    assert fitted_order([1.0, 10.0, 100.0], [1.0, 1e-2, 1e-4]) == pytest.approx(-2.0)
    assert math.isnan(fitted_order([1.0, 2.0], [0.0, 1.0]))


# -- every item through the family, and its numbers ----------------------------------------------------
CHEAP = {
    "planar_limit": {"t1": 5.0, "cases": [{"name": "cross", "q0": 1.9, "p0": -1.0, "amplitude": 9.0, "omega": 5.0, "mu": 0.2}]},
    "conservation": {"t1": 2.0}, "stick_caps": {"n_starts": 12}, "cones": {"periods": 2},
    "symmetry": {"alphas": [0.7], "t1": 2.0}, "regularized": {"eps": [1e-1, 1e-2], "t1": 0.2, "rtol": 1e-6, "atol": 1e-9},
    "work_precision": {"t1": 0.3, "event_rtols": [1e-6, 1e-8], "regularized_rtols": [1e-3, 1e-4], "eps": 1e-1},
    "lipschitz": {"n_pairs": 40}, "eps_delta": {"t1": 1.0, "deltas": [1e-3, 1e-5]},
}


@pytest.fixture(scope="module")
def tables():
    sec = section(**CHEAP)
    return {item: sf.run_item(item, PEND, sec) for item in sf.ITEMS}


def test_the_headline_numbers_have_macro_keys_and_the_summary_headlines(tables):
    out = sf.headline_numbers(tables, section(**CHEAP))
    assert all(KEY.match(k) for k in out)
    assert set(HEADLINES["sphere"]) <= set(out)
    assert out["planar_rtol"] == 1e-12
    assert out["planar_cases"] == out["planar_same_events"] == 1 and out["planar_max_time_diff"] <= 1e-9
    assert out["caps_agree"] == out["caps_starts"] and out["caps_starts"] + out["caps_skipped"] == 12
    assert out["cone_periods"] == 2 and out["cone_max_growth"] > 100 and out["cone_deviation_first"] <= 1e-8
    assert out["lipschitz_slip_holds"] is True and out["symmetry_max_diff"] <= 1e-8
    assert out["regularized_error_large"] > out["regularized_error_small"] > 0 and out["regularized_eps_small"] == 1e-2
    assert 0.0 < out["eps_delta_min_ratio"] <= out["eps_delta_max_ratio"] <= 1.1 and out["eps_delta_smallest_delta"] == 1e-5


def test_the_trajectory_rows_hold_the_cone_and_a_rest_start():
    rows = sf.trajectory_rows(PEND, section(cones={"periods": 1}, figure_t1=1.0))
    cases = {r["case"] for r in rows}
    assert cases == {"cone", "random_rest"}
    u = np.array([[r["u_x"], r["u_y"], r["u_z"]] for r in rows])
    assert np.abs(np.linalg.norm(u, axis=1) - 1.0).max() <= 1e-12


# -- figures and rules ------------------------------------------------------------------------------------
def test_figures_write_pdf_and_png_from_table_rows(tmp_path, tables):
    from nofall.figures import sphere as fig

    traj = [{"case": c, "t": t, "u_x": math.sin(0.3) * math.cos(t), "u_y": math.sin(0.3) * math.sin(t),
             "u_z": math.cos(0.3), "mode": float(t > 0.5)} for c in ("cone", "random_rest") for t in np.linspace(0, 6, 30)]
    for name, draw in (("trajectories", lambda p: fig.plot_trajectories(traj, p)),
                       ("work_precision", lambda p: fig.plot_work_precision(tables["work_precision"], p))):
        paths = [tmp_path / f"{name}.pdf", tmp_path / f"{name}.png"]
        draw(paths)
        assert all(p.stat().st_size > 1000 for p in paths)


def test_the_family_rules_are_wired(tmp_path):
    r = run_snakemake(tmp_path, "-n", f"{QUICK_RESULTS}/sphere/numbers.json",
                      f"{QUICK_RESULTS}/sphere/figures/trajectories.png",
                      f"{QUICK_RESULTS}/sphere/figures/exit_map.png", timeout=600)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    for rule, n in (("sphere_validation", len(sf.ITEMS)), ("sphere_trajectories", 1), ("sphere_figures", 1),
                    ("sphere_numbers", 1), ("sphere_wazewski", 2), ("sphere_wazewski_table", 1),
                    ("sphere_never_fall", 1), ("sphere_wazewski_figure", 1), ("sphere_sweep_chunk", 4),
                    ("sphere_sweep_merge", 1)):
        assert re.search(rf"^{rule}\s+{n}$", out, re.M), (rule, out[-3000:])


# -- motions that never fall: Ważewski per case, rest or a proved cone -----------------------------------
WAZ_CHEAP = {"t1": 3.0, "t1_max": 3.0, "tol": 1e-3, "rtol": 1e-10, "map_n": 9,
             "cases": [{"name": "circular", "forcing": "circular", "mu": 0.3, "amplitude": 8.0, "omega": 3.0}]}


@pytest.mark.parametrize("over, key", [
    ({"wazewski": {"cases": [WAZ_CHEAP["cases"][0]] * 2}}, "sphere.wazewski.cases names"),
    ({"wazewski": {"tol": 1e-11, "rtol": 1e-12}}, "sphere.wazewski.tol"),
    ({"wazewski": {"t1": 8.0, "t1_max": 6.0}}, "sphere.wazewski.t1_max"),
])
def test_never_fall_cross_key_errors_name_the_key(over, key):
    with pytest.raises(ValueError, match=re.escape(key)):
        ss.check_section(section(**over))


def test_a_case_reads_only_its_own_settings_and_an_unknown_case_is_refused():
    cs = ss.case_section(section(), "linear")
    assert cs["case"]["name"] == "linear" and "cases" not in cs
    with pytest.raises(ValueError, match="case must be one of"):
        ss.case_section(section(), "nope")


@pytest.fixture(scope="module")
def waz_case():
    return ss.run_case(PEND, ss.case_section(section(wazewski=WAZ_CHEAP), "circular"))


@pytest.fixture(scope="module")
def nf_rows():
    return ss.never_fall_rows(PEND, section(never_fall={"ratios": [0.5, 2.0], "n_phi": 13}))


def test_the_wazewski_case_gives_its_summary_cells_and_exit_map(waz_case):
    summary, cells, emap = waz_case
    assert set(summary) == set(ss.SUMMARY_COLUMNS) and summary["rim_winding"] == 1
    assert [c["level"] for c in cells] == list(range(len(cells))) and all(c["winding"] != 0 for c in cells)
    assert len(emap) == sum(1 for x in np.linspace(-1, 1, 9) for y in np.linspace(-1, 1, 9) if math.hypot(x, y) <= 1)
    rim = [r for r in emap if math.isclose(math.hypot(r["x"], r["y"]), 1.0)]
    assert rim and all(abs(math.remainder(r["exit_azimuth"] - math.atan2(r["y"], r["x"]), 2 * math.pi)) < 1e-12
                       for r in rim)


def test_rest_below_mu_g_and_a_proved_unstable_cone_above(nf_rows):
    below, above = nf_rows
    assert below["motion"] == "rest" and below["rest_linear"] and below["rest_cap_theta"] > 0.0
    assert above["motion"] == "cone" and not above["rest_linear"] and above["theta_lo"] < above["theta_hi"]
    assert above["h_lo_upper"] < 0.0 < above["h_hi_lower"] and above["stable"] is False
    assert below["band_diff"] <= 1e-12 and above["cone_deviation"] < 1e-8


def test_the_never_fall_numbers_have_macro_keys(waz_case, nf_rows):
    sec = section(wazewski=WAZ_CHEAP)
    out = ss.numbers([waz_case[0]], nf_rows, sec)
    assert all(KEY.match(k) for k in out)
    assert out["nf_rest_iff_below"] is True and out["nf_cone_iff_above"] is True and out["nf_every_amplitude"] is True
    assert out["wazewski_circular_rim_winding"] == 1 and out["nf_rows"] == 2 and out["nf_all_unstable"] is True
    assert out["wazewski_t1_max"] == 3.0 and out["wazewski_circular_horizon"] == float(waz_case[0]["horizon"])


def test_a_case_is_reported_against_its_cell_floor(waz_case, nf_rows):
    sec = section(wazewski={"tol": 1e-10, "rtol": 1e-12})
    row = {**waz_case[0], "orbit_multiplier_1": "89.8", "orbit_multiplier_2": "2.43", "cell_size": "0.0069"}
    out = ss.numbers([row], nf_rows, sec)
    assert out["wazewski_circular_at_tol"] == 0
    assert out["wazewski_circular_cell_floor"] == pytest.approx(1e-10 ** (math.log(2.43) / math.log(89.8)))
    assert out["wazewski_circular_h_needed"] == pytest.approx(1e-10 ** (math.log(89.8) / math.log(2.43)))
    assert ss.numbers([{**row, "cell_size": "8e-12"}], nf_rows, sec)["wazewski_circular_at_tol"] == 1
    no_orbit = ss.numbers([{**row, "orbit_multiplier_1": "nan", "orbit_multiplier_2": "nan"}], nf_rows, sec)
    assert "wazewski_circular_cell_floor" not in no_orbit and "wazewski_circular_h_needed" not in no_orbit


def test_the_exit_map_figure_writes_pdf_and_png(tmp_path, waz_case):
    from nofall.figures import sphere_exit_map as fig

    summary, cells, emap = waz_case
    paths = [tmp_path / "exit_map.pdf", tmp_path / "exit_map.png"]
    fig.plot_exit_maps([(emap, cells, summary)], paths)
    assert all(p.stat().st_size > 1000 for p in paths)


def test_the_shadowed_orbit_gets_numbers_and_a_case_without_one_gets_none():
    row = {"orbit_kind": "stick_slip", "orbit_runs": "30", "orbit_residual": "5e-15", "orbit_theta_min": "0.0003",
           "orbit_theta_max": "0.127", "orbit_multiplier_1": "89.80764", "orbit_multiplier_2": "2.43",
           "orbit_y_max": "1e-16", "cone_theta_diff": "nan", "cone_multiplier": "nan", "planar_multiplier": "89.80765"}
    out = ss._orbit_numbers("wazewski_linear_", row)
    assert out["wazewski_linear_orbit_kind"] == "stick-slip" and out["wazewski_linear_orbit_runs"] == 30
    assert out["wazewski_linear_planar_multiplier_rel_diff"] == pytest.approx(1e-5 / 89.80765)
    assert math.isnan(out["wazewski_linear_cone_theta_diff"])  # numbers() drops NaN entries
    assert out["wazewski_linear_orbit_found"] == 1 and out["wazewski_linear_orbit_in_plane"] == 1
    assert out["wazewski_linear_orbit_on_cone"] == 0
    none = {"wazewski_linear_orbit_found": 0, "wazewski_linear_orbit_in_plane": 0, "wazewski_linear_orbit_on_cone": 0}
    assert ss._orbit_numbers("wazewski_linear_", {**row, "orbit_kind": ""}) == none
    assert ss._orbit_numbers("wazewski_linear_", {**row, "orbit_kind": "nan"}) == none
    cone = ss._orbit_numbers("wazewski_c_", {**row, "orbit_kind": "slip", "planar_multiplier": "nan",
                                             "cone_theta_diff": "7e-13", "cone_multiplier": "534.0"})
    assert cone["wazewski_c_orbit_on_cone"] == 1 and cone["wazewski_c_orbit_in_plane"] == 0


def test_the_survivor_run_is_the_run_that_gave_t_direct(waz_case):
    import dataclasses

    from nofall.sphere.wazewski import time_up
    from nofall.sphere.winding import disk_start

    summary = waz_case[0]
    cs = ss.case_section(section(wazewski=WAZ_CHEAP), "circular")
    forcing, run = ss.survivor_run(PEND, cs, summary)
    assert forcing == circular(8.0, 3.0) and run.t[0] == 0.0
    np.testing.assert_array_equal(run.u[0], disk_start(summary["x"], summary["y"]))
    assert time_up(run, cs["t1"]) == summary["t_direct"]  # deterministic: the same run, the same time
    assert math.isnan(time_up(dataclasses.replace(run, status="failed"), cs["t1"]))
    fell = dataclasses.replace(run, status="exit", exit_time=1.25)
    assert time_up(fell, cs["t1"]) == 1.25
    with pytest.raises(ValueError, match="case 'circular' located no start"):
        ss.survivor_run(PEND, cs, {**summary, "x": math.nan, "survivor_class": "none"})


# -- the notebook ------------------------------------------------------------------------------------------
NOTEBOOK = ROOT / "notebooks" / "sphere.ipynb"
NEVER_FALL = {"ratios": [0.5, 2.0], "n_phi": 13}


def inputs(tmp_path: Path) -> dict[str, str]:
    """The notebook's inputs under tmp_path/r, as the sphere rules write them; {parameter: path}."""
    sec = section(**CHEAP, wazewski=WAZ_CHEAP, never_fall=NEVER_FALL)
    res = tmp_path / "r"
    res.mkdir()
    params = {}
    tables = {item: sf.run_item(item, PEND, sec) for item in sf.ITEMS}
    for item, rows in tables.items():
        io.write_table(res / f"{item}.csv", rows)
        params[item] = f"r/{item}.csv"
    summary, cells, emap = ss.run_case(PEND, ss.case_section(sec, "circular"))
    nf = ss.never_fall_rows(PEND, sec)
    for name, rows in (("wazewski", [summary]), ("cells", cells), ("exit_map", emap), ("never_fall", nf)):
        io.write_table(res / f"{name}.csv", rows)
        params[name] = f"r/{name}.csv"
    numbers = {**sf.headline_numbers(tables, sec), **ss.numbers([summary], nf, sec)}
    io.write_json(res / "numbers.json", {"numbers": numbers})
    io.write_json(res / "config.json", {"pendulum": PEND, "sphere": sec})
    return {**params, "numbers": "r/numbers.json", "config": "r/config.json"}


def run_notebook(tmp_path: Path, params: dict) -> str:
    """The text output of the notebook run with ``params`` in ``tmp_path`` (papermill; skipped without it)."""
    papermill = pytest.importorskip("papermill")
    nb = papermill.execute_notebook(str(NOTEBOOK), str(tmp_path / "out.ipynb"), parameters=params,
                                    kernel_name=notebook_kernel(), cwd=str(tmp_path), progress_bar=False,
                                    execution_timeout=300)
    return "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("sphere_nb")
    return tmp, inputs(tmp)


def test_the_notebook_declares_what_the_workflow_passes():
    declared = notebook_params.notebook_parameters(NOTEBOOK)
    smk = (ROOT / "workflow" / "rules" / "sphere.smk").read_text()
    assert 'NOTEBOOK_INPUTS["sphere"]' in smk
    assert set(declared) == {"numbers", "config", *sf.ITEMS, "wazewski", "cells", "exit_map", "never_fall", "ratio"}


def test_the_notebook_runs_its_live_checks(made):
    tmp, params = made
    text = run_notebook(tmp, {**params, "ratio": 2.0})
    assert "OK: the live run reproduces the stored t_direct" in text
    assert "OK: rest for every A <= mu g and a proved cone for every A > mu g in the table" in text
    assert "OK: the live row agrees with the stored row" in text
    # a ratio the table does not hold is computed, not compared
    text = run_notebook(tmp, {**params, "ratio": 0.7})
    assert "(<= mu g): rest" in text and "agrees with the stored row" not in text


@pytest.mark.parametrize("table, edit", [
    ("wazewski", lambda rows: rows[0].update(t_direct=rows[0]["t_direct"] - 1e-6)),
    ("never_fall", lambda rows: rows[1].update(theta_lo=rows[1]["theta_lo"] + 1e-9)),
    ("never_fall", lambda rows: rows[0].update(motion="none")),
], ids=["t_direct", "cone_theta", "motion"])
def test_a_tampered_table_fails_the_notebook(made, tmp_path, table, edit):
    src, params = made
    work = tmp_path / "w"
    (work / "r").mkdir(parents=True)
    for p in (src / "r").iterdir():
        (work / "r" / p.name).write_bytes(p.read_bytes())
    rows = io.read_rows(work / "r" / f"{table}.csv")
    edit(rows)
    io.write_table(work / "r" / f"{table}.csv", rows)
    papermill = pytest.importorskip("papermill")
    with pytest.raises(papermill.PapermillExecutionError, match="AssertionError"):
        run_notebook(work, {**params, "ratio": 2.0})
