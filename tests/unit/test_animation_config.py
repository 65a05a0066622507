"""nofall.families.animations: the animations' cases must be cases of the sections they are drawn from."""

from __future__ import annotations

import re

import pytest
from support import ROOT

from nofall.families import animations

SECTION = {"cases": ["moving"], "survivor_pair": {"case": "held"}, "exit_map": {"cases": ["held", "moving"]},
           "sphere_survivor": {"case": "linear"}}
SPHERE = ["linear", "circular"]


def test_cases_of_their_sections_pass():
    animations.check_section(SECTION, ["moving", "saddle"], ["held", "moving"], SPHERE)


@pytest.mark.parametrize(("key", "edit", "section", "name"), [
    ("cases", lambda s: s.update(cases=["moving", "gone"]), "periodic", "gone"),
    ("survivor_pair.case", lambda s: s.update(survivor_pair={"case": "lost"}), "wazewski", "lost"),
    ("exit_map.cases", lambda s: s.update(exit_map={"cases": ["held", "nope"]}), "wazewski", "nope"),
    ("sphere_survivor.case", lambda s: s.update(sphere_survivor={"case": "moving"}), "sphere.wazewski", "moving"),
])
def test_a_case_missing_from_its_section_is_named_with_the_cases_there(key, edit, section, name):
    bad = {k: (dict(v) if isinstance(v, dict) else list(v)) for k, v in SECTION.items()}
    edit(bad)
    there = {"periodic": "moving, saddle", "wazewski": "held, moving", "sphere.wazewski": "circular, linear"}[section]
    with pytest.raises(ValueError, match=re.escape(
            f"config animations.{key}: {name!r} is not a case of section {section} (its cases: {there})")):
        animations.check_section(bad, ["saddle", "moving"], ["moving", "held"], SPHERE)


def test_the_rule_file_checks_through_the_family_module():
    smk = (ROOT / "workflow" / "rules" / "animations.smk").read_text()
    assert "check_section(config[\"animations\"]" in smk
    assert "raise ValueError" not in smk  # no inline copy of the checks
