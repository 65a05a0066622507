"""The sweeps' class counts: numerically closed orbits, same-side runs and lying flat counted apart."""

from __future__ import annotations

import math

from nofall.families import sweeps as sweeps_family
from nofall.science import sweeps


def _row(i: int, cls: str, **kw) -> dict:
    row = {c: (math.nan if t is float else t()) for c, t in sweeps.COLUMNS.items()}
    row.update(sweep="s", i_mu=0, i_amp=i, status="ok", found=True, survivor_class=cls, confirmed=True,
               min_margin=0.5, prop_two=True, bracket_kind="opposite", kind="moving")
    row.update(kw)
    return row


def _rows() -> list[dict]:
    return [
        _row(0, "permanent_equilibrium", kind="equilibrium", bracket_kind=""),
        _row(1, "periodic", max_multiplier=1.00002),
        _row(2, "periodic", max_multiplier=40.0),
        _row(3, "periodic", max_multiplier=0.5),
        _row(4, "periodic", max_multiplier=7.0, bracket_kind="same_side", confirmed=False),
        _row(5, "boundary", min_margin=1.3e-11, kind="boundary", confirmed=False, prop_two=False, bracket_kind=""),
        _row(6, "boundary", min_margin=2e-13, kind="boundary", prop_two=False, bracket_kind=""),
        _row(7, "finite_horizon", min_margin=4e-15, prop_two=False),
    ]


def test_same_side_runs_are_not_counted_as_all_time():
    num = sweeps_family.class_numbers(_rows())
    assert num["class_periodic"] == 4 and num["count_same_side_periodic"] == 1
    assert num["count_closed_orbit"] == 3
    assert num["all_time_points"] == 1 + 3 + 2


def test_a_multiplier_near_one_is_not_called_unstable():
    num = sweeps_family.class_numbers(_rows())
    assert num["periodic_unstable"] == 1  # 40; not 1.00002, not the same-side run
    assert num["periodic_multiplier_near_one"] == 1 and num["periodic_not_expanding"] == 1
    assert num["multiplier_margin"] == sweeps_family.MULTIPLIER_MARGIN


def test_lying_flat_survivors_report_their_round_off_margin_and_confirmation():
    num = sweeps_family.class_numbers(_rows())
    assert num["lying_flat_max_min_margin"] == 1.3e-11
    assert num["count_lying_flat_unconfirmed"] == 1 and num["unconfirmed_same_side"] == 1


def test_margin_shares_use_the_stated_tolerance():
    num = sweeps_family.headline_numbers(_rows())
    assert num["strong_margin_below_tol"] == 3 and num["strong_margin_above_tol_share"] == 0.0
    assert num["strong_positive_margin_share"] == 1.0  # > 0 in doubles: what the tolerance replaces
    assert num["prop_two_margin_below_tol"] == 0 and num["prop_two_margin_above_tol_share"] == 1.0


def test_a_bracket_confirmed_at_its_own_width_is_not_counted_as_widened():
    rows = [_row(0, "finite_horizon", confirm_width=7.1e-13, bracket_width=7.1e-13),
            _row(1, "finite_horizon", confirm_width=1.45e-7, bracket_width=1.45e-7),  # could not shrink further
            _row(2, "finite_horizon", confirm_width=1e-10, bracket_width=7.1e-13),
            _row(3, "finite_horizon", confirm_width=1e-6, bracket_width=1e-6),  # own width on a widening step
            _row(4, "finite_horizon", confirm_width=1e-6, bracket_width=3e-12)]
    num = sweeps_family.class_numbers(rows)
    assert num["brackets_confirmed"] == 5 and num["brackets_confirmed_unwidened"] == 3
    assert num["brackets_widened_e_ten"] == 1 and num["brackets_widened_e_eight"] == 0
    assert num["brackets_widened_e_six"] == 1
    widened = sum(num[f"brackets_widened_{k}"] for k in ("e_ten", "e_eight", "e_six"))
    assert num["brackets_confirmed_unwidened"] + widened == num["brackets_confirmed"]
