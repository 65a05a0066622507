"""The periodic family's counts are integers, so the text can phrase them ("sticks twice per period")."""

from __future__ import annotations

import math

from nofall.families import periodic as periodic_family


def _orbit(name: str, n_stick) -> dict:
    row = {c: 1.0 for c in ("residual", "max_multiplier", "q_min", "q_max", "period", "t_departure", "t_direct")}
    return {**row, "name": name, "n_stick": n_stick, "found": True, "survivor_class": "periodic"}


def test_stick_count_is_an_integer_and_a_missing_one_stays_nan():
    out = periodic_family.headline_numbers([_orbit("moving", 2.0), _orbit("lost", math.nan), _orbit("blank", "")], [])
    assert out["moving_n_stick"] == 2 and type(out["moving_n_stick"]) is int
    assert math.isnan(out["lost_n_stick"]) and math.isnan(out["blank_n_stick"])
    assert type(out["horizon_class_changes"]) is int


def test_case_parameters_come_from_the_row_for_the_text_to_print():
    rows = [{**_orbit("moving", 2.0), "mu": 0.5, "forcing": "harmonic:amplitude=8.0,omega=3.0"},
            {**_orbit("saddle", 1.0), "mu": 0.0, "forcing": "constant:a=3.0"}]
    out = periodic_family.headline_numbers(rows, [])
    assert out["moving_mu"] == 0.5 and out["moving_forcing_amplitude"] == 8.0 and out["moving_forcing_omega"] == 3.0
    assert out["saddle_mu"] == 0.0 and out["saddle_forcing_a"] == 3.0 and "saddle_forcing_omega" not in out


def test_horizon_rows_shoot_a_point_of_a_parsed_grid():
    from nofall.families.sweeps import parse_section

    sec = {"grids": [{"name": "h", "forcing": {"family": "harmonic", "omega": 3.0},
                      "mu": {"min": 0.0, "max": 2.0, "n": 3}, "amp_over_g": {"min": 0.0, "max": 2.0, "n": 3}}],
           "n_grid": 9, "confirm": False}
    rows = periodic_family.horizon_rows(parse_section(sec)[0], [(1.0, 0.5)], [2.0])
    assert len(rows) == 1 and rows[0]["survivor_class"] == "permanent_equilibrium"
