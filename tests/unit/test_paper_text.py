"""The paper's shape and text: section order, the lemmas of the other friction laws and the numbers they
print, the cases the computer-assisted proofs cover, and the bibliography entries on periodic solutions."""

from __future__ import annotations

import re

import yaml
from support import ROOT

from nofall.artifact import papernumbers as pn
from nofall.families import friction as ff

PAPER = ROOT / "paper"


def section(name: str) -> str:
    return (PAPER / "sections" / f"{name}.tex").read_text()


def test_sections_follow_model_theory_methods_equilibria_periodic_proofs_shooting_friction():
    every = ["friction", "sweeps", "wazewski", "certificates", "periodic", "equilibria", "continuity",
             "uniqueness", "validation", "sphere"]
    assert pn.family_order(every) == ["validation", "uniqueness", "continuity", "equilibria", "periodic",
                                      "certificates", "wazewski", "sweeps", "friction", "sphere"]
    main = (PAPER / "nofall.tex").read_text()
    order = [main.index(s) for s in (r"\label{sec:model}", r"\label{sec:theory}", r"\label{sec:methods}",
                                      "\n\\nfSections\n", r"\label{sec:conclusion}")]
    assert order == sorted(order)


def test_the_friction_lemmas_are_stated_and_print_the_numbers_the_family_writes():
    tex = section("friction")
    for label in ("lem:stribeck-unique", "lem:stribeck-nonunique", "lem:viscous"):
        assert rf"\label{{{label}}}" in tex and rf"\ref{{{label}}}" in tex
    # every edge-branch macro of the section is a key headline_numbers writes for a law named cusp
    used = set(re.findall(r"\\nfFrictionCuspBranch(\w+)", tex))
    keys = {pn.camel(k) for k in ff.BRANCH_KEYS}
    assert used and used <= keys, used - keys


def test_wazewski_and_periodic_name_the_cases_the_certificates_prove_and_the_config_agrees():
    for name in ("wazewski", "periodic"):
        tex = section(name)
        assert r"\ref{thm:certified-orbit}" in tex and r"\ref{thm:certified-slip}" in tex, name
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    cert = {c["name"]: c for c in cfg["certificates"]["cases"]}
    same = lambda a, b: (a["mu"], a["forcing"]) == (b["mu"], b["forcing"])
    for family in ("wazewski", "periodic"):
        cases = {c["name"]: c for c in cfg[family]["cases"]}
        assert same(cases["moving"], cert["stick_slip"]) and same(cases["frictionless"], cert["slip_frictionless"])


def test_friction_names_the_stribeck_certificate_of_its_moving_case_and_the_config_agrees():
    assert r"\ref{thm:certified-stribeck}" in section("friction")
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    cert = {c["name"]: c for c in cfg["certificates"]["cases"]}["stribeck_moving"]
    moving = {c["name"]: c for c in cfg["friction"]["shooting"]["cases"]}["moving"]
    assert moving["forcing"] == cert["forcing"]
    assert all(moving["law"][k] == cert["law"][k] for k in ("mu_s", "mu_d", "v_s", "delta"))
    assert moving["law"].get("viscous", 0.0) == cert["law"].get("viscous", 0.0) == 0.0


def test_the_bibliography_has_the_seeds_references_on_periodic_solutions():
    bib = (PAPER / "references.bib").read_text()
    for key, fields in (("polekhin2015forced", ("Nonlinear Analysis", "2015")),
                        ("polekhin2016groups", ("groups of interacting nonlinear systems", "2016")),
                        ("bolotin2015whitney", ("Calculus of variations in the large", "2015"))):
        entry = re.search(r"@\w+\{" + key + r",(.*?)\n\}", bib, re.S)
        assert entry and all(f in entry.group(1) for f in fields), key
