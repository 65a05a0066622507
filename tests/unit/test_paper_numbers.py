"""nofall.artifact.papernumbers: macro names, number formats, the generated TeX files and the LaTeX log checks."""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess

import pytest
from support import ROOT

from nofall.artifact import latexbuild
from nofall.artifact import papernumbers as pn


@pytest.mark.parametrize(
    "family, key, macro",
    [
        ("uniqueness", "max_rho_over_l", "nfUniquenessMaxRhoOverL"),
        ("validation", "order_constant_event", "nfValidationOrderConstantEvent"),
        ("sweeps", "order_2nd", "nfSweepsOrderTwoNd"),  # digits spelled out, one word each
        ("sweeps", "n_10", "nfSweepsNOneZero"),
        ("equilibria", "a", "nfEquilibriaA"),
    ],
)
def test_macro_names(family, key, macro):
    assert pn.macro_name(family, key) == macro
    assert re.fullmatch(r"[A-Za-z]+", macro)  # a TeX control word: letters only


@pytest.mark.parametrize("key", ["Max", "2x", "max-rho", "", "max rho", "é"])
def test_bad_keys_are_rejected_naming_the_key(key):
    with pytest.raises(ValueError, match="key of family 'validation'"):
        pn.macro_name("validation", key)


def test_two_keys_with_one_macro_are_an_error():
    with pytest.raises(ValueError, match=r"validation.x_1 and validation.x_one both map to the macro \\nfValidationXOne"):
        pn.render_numbers({"validation": {"x_one": 1.0, "x_1": 2.0}})
    # across families too: family "a" + key "b_c" and family "a_b" + key "c" -> \nfABC
    with pytest.raises(ValueError, match="both map"):
        pn.macro_table({"a": {"b_c": 1}, "a_b": {"c": 2}})


@pytest.mark.parametrize(
    "value, tex",
    [
        (5.269861252891441, r"\ensuremath{5.27}"),
        (1.2860379428047963e-11, r"\ensuremath{1.29\times10^{-11}}"),
        (0.007898605994136165, r"\ensuremath{0.00790}"),    # 3 significant digits, trailing zero kept
        (0.001, r"\ensuremath{0.00100}"),                   # the boundary itself is fixed-point
        (0.00099949, r"\ensuremath{9.99\times10^{-4}}"),    # below it: scientific
        (0.000999951, r"\ensuremath{0.00100}"),              # rounds up to the boundary: fixed
        (1234.5, r"\ensuremath{1230}"),
        (9999.6, r"\ensuremath{1.00\times10^{4}}"),         # rounds to 1e4: scientific
        (12345.0, r"\ensuremath{1.23\times10^{4}}"),
        (-0.5, r"\ensuremath{-0.500}"),
        (0.0, r"\ensuremath{0}"),
        (1.0, r"\ensuremath{1.00}"),
        (800000, r"\ensuremath{800000}"),                   # ints as they are
        (True, r"\textnormal{yes}"),
        (False, r"\textnormal{no}"),
        ("a_b & c%", r"\textnormal{a\_b \& c\%}"),
        ("-0.4755259872", r"\ensuremath{-0.4755259872}"),  # a decimal kept as written: minus, not hyphen
        ("1.4435077345", r"\ensuremath{1.4435077345}"),
        ("4.4.0+dfsg-2", r"\textnormal{4.4.0+dfsg-2}"),   # a version is text
        ("6719d4cdf847", r"\textnormal{6719d4cdf847}"),
        ("nan", r"\textnormal{n/a}"),                       # write_json stores NaN as "nan"
        (math.nan, r"\textnormal{n/a}"),
        (math.inf, r"\ensuremath{\infty}"),
    ],
)
def test_format_value(value, tex):
    assert pn.format_value(value) == tex


def test_format_rejects_other_types():
    with pytest.raises(ValueError, match="list"):
        pn.format_value([1, 2])
    with pytest.raises(ValueError, match="list"):
        pn.render_numbers({"validation": {"bad": [1]}})


def test_render_numbers_one_macro_per_key_in_family_order():
    numbers = {"sweeps": {"b": 1}, "validation": {"z": 0.5, "a": True}, "extra": {"k": "x"}}
    text = pn.render_numbers(numbers)
    names = re.findall(r"\\newcommand\{\\(\w+)\}", text)
    # fixed family order first (validation before sweeps), unknown families after, keys sorted
    assert names == ["nfValidationA", "nfValidationZ", "nfSweepsB", "nfExtraK"]
    assert r"\newcommand{\nfValidationZ}{\ensuremath{0.500}}% validation.z = 0.5" in text


def test_load_numbers_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="family 'validation'"):
        pn.load_numbers({"validation": tmp_path / "nope.json"})
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="not JSON"):
        pn.load_numbers({"validation": bad})
    bad.write_text(json.dumps({"numbers": [1]}))
    with pytest.raises(ValueError, match="must hold"):
        pn.load_numbers({"validation": bad})


def test_families_file_lists_registered_sections_in_fixed_order():
    text = pn.render_families(["sweeps", "validation", "zeta"])
    inputs = re.findall(r"\\input\{([^}]*)\}", text)
    assert inputs == ["paper/sections/validation.tex", "paper/sections/sweeps.tex", "paper/sections/zeta.tex"]
    assert "nfhas@uniqueness" not in text  # an unregistered family is absent, not an error


def test_buildinfo_checks_its_inputs():
    text = pn.render_buildinfo("https://example.org/x/y", "a" * 40, False)
    assert "https://example.org/x/y/blob/" + "a" * 40 + "/" in text
    with pytest.raises(ValueError, match="repository_url"):
        pn.render_buildinfo("not a url", "a" * 40, False)
    with pytest.raises(ValueError, match="commit"):
        pn.render_buildinfo("https://example.org", "zzz", False)


def test_buildinfo_links_a_rule_to_its_script():
    text = pn.render_buildinfo("https://example.org/x/y", "a" * 40, False,
                               {"b_fig": "workflow/scripts/b_fig.py", "a_fig": "workflow/scripts/a.py"})
    assert r"\expandafter\def\csname nfScript:a_fig\endcsname{workflow/scripts/a.py}" in text
    assert text.index("nfScript:a_fig") < text.index("nfScript:b_fig")  # sorted: the file is deterministic
    assert r"\DeclareRobustCommand{\figsourceof}" in text
    for bad, match in (({"a b": "workflow/scripts/a.py"}, "rule name"), ({"a": "../x.py"}, "relative path"),
                       ({"a": "/abs/x.py"}, "relative path"), ({"a": "workflow/scripts/a.sh"}, "relative path")):
        with pytest.raises(ValueError, match=match):
            pn.render_buildinfo("https://example.org/x/y", "a" * 40, False, bad)


def test_latex_problems_and_warnings():
    log = "\n".join([
        "LaTeX Warning: Citation `foo' on page 2 undefined on input line 12.",
        "LaTeX Warning: Reference `sec:x' on page 3 undefined on input line 40.",
        "Overfull \\hbox (1.0pt too wide) in paragraph at lines 1--2",
        "LaTeX Warning: There were undefined references.",
    ])
    blg = 'Warning--I didn\'t find a database entry for "bar"'
    probs = latexbuild.latex_problems(log, blg)
    assert probs == ["undefined Citation 'foo'", "undefined Reference 'sec:x'", "undefined references",
                     "no bibliography entry 'bar'"]
    assert latexbuild.latex_problems("LaTeX Warning: Float too large for page") == []
    assert len(latexbuild.latex_warnings(log)) == 4


def test_included_files_relative_to_cwd(tmp_path):
    fls = f"PWD {tmp_path}\nINPUT results/a/figures/x.pdf\nINPUT {tmp_path}/results/b.pdf\nINPUT /usr/share/t.sty\nOUTPUT y.aux\n"
    assert latexbuild.included_files(fls, tmp_path) == {"results/a/figures/x.pdf", "results/b.pdf", "/usr/share/t.sty"}


def test_missing_tex_names_the_apt_get_command():
    with pytest.raises(RuntimeError) as exc:
        latexbuild.check_tex(("no-such-program-nofall",))
    msg = str(exc.value)
    assert "sudo apt-get update && sudo apt-get install -y " + " ".join(latexbuild.TEX_DEBS) in msg
    assert "no-such-program-nofall" in msg


def test_makefile_installs_the_tex_packages():
    text = (ROOT / "Makefile").read_text()
    line = next(ln for ln in text.splitlines() if ln.startswith("DEB_PACKAGES"))
    assert set(latexbuild.TEX_DEBS) <= set(line.split(":=", 1)[1].split())


def test_reproducibility_section_renders():
    commit = "0123456789abcdef0123456789abcdef01234567"
    meta = {"git": {"commit": commit, "dirty": True}, "config_hash": "0123456789abcdef",
            "platform": {"system": "Linux_x", "machine": "x86_64", "python": "CPython 3.11", "cpu_count": 2},
            "packages": {"numpy": "2.4.6"}, "wall_times": {"a": 1.5, "b": 2.5}, "toolchain": {"pdflatex": "pdfTeX"}}
    text = pn.render_reproducibility(meta)
    assert "4.0 s summed over 2 jobs" in text
    assert r"Linux\_x" in text and "uncommitted changes: yes" in text
    # the text names the hash's first 12 digits (a 40-digit word runs into the margin), the table all 40
    assert rf"at commit \texttt{{{commit[:12]}}} (with uncommitted changes)." in text
    assert rf"git commit & \texttt{{{commit}}}, uncommitted changes: yes" in text


@pytest.mark.skipif(shutil.which("pdflatex") is None or shutil.which("pdftotext") is None,
                    reason="needs pdflatex and pdftotext (make installs them)")
def test_macros_typeset_to_their_plain_text(tmp_path):
    """Every kind of value compiles in text and in math mode, and pdftotext reads it as plain_text says."""
    numbers = {"validation": {"tiny": 1.2860379428047963e-11, "huge": 123456.0, "mid": -0.0078986,
                              "count": 800000, "flag": True, "label": "event_solver", "missing": "nan",
                              "big_neg": -2.5e7}}
    (tmp_path / "numbers.tex").write_text(pn.render_numbers(numbers))
    body = "\n\n".join(rf"[{m}] \{m} and $x=\{m}$" for m, *_ in pn.macro_table(numbers))
    (tmp_path / "t.tex").write_text("\\documentclass{article}\\input{numbers.tex}\\begin{document}\n"
                                    + body + "\n\\end{document}\n")
    r = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "t.tex"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout[-2000:]
    text = subprocess.run(["pdftotext", "t.pdf", "-"], cwd=tmp_path, capture_output=True, text=True).stdout
    flat = re.sub(r"\s+", "", text).replace("\u2212", "-")
    for macro, family, key, value in pn.macro_table(numbers):
        expected = pn.plain_text(value)
        assert f"[{macro}]{expected}andx={expected}" in flat, (key, expected, flat)
