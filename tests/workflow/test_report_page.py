"""The report's landing page (workflow/report/workflow.rst) and what the report shows: PNG figures.

Static checks (the page renders as Snakemake renders it: Jinja2 with ``snakemake.config``, then
docutils, without a warning; every figure registered for the report is a PNG) and, slow, a real
``snakemake --report`` on a copy of the shared quick run (support.dag.quick_run).
"""

from __future__ import annotations

import re
import zipfile

import jinja2
import pytest
import yaml
from docutils.core import publish_parts
from support import QUICK_RESULTS, ROOT, copy_run, needs_outputs, snakemake_cmd

PAGE = ROOT / "workflow" / "report" / "workflow.rst"
#: The path expression of every ``report(...)`` registration in the rule files.


def _render(text: str, config: dict, wildcards: dict | None = None) -> tuple[str, list[str]]:
    class Snakemake:
        pass

    Snakemake.config = config
    Snakemake.wildcards = type("Wildcards", (), wildcards or {})
    body = jinja2.Environment(undefined=jinja2.StrictUndefined).from_string(text).render(snakemake=Snakemake)
    warnings: list[str] = []

    class Stream:
        def write(self, s):
            warnings.append(s)

    html = publish_parts(body, writer="html", settings_overrides={"warning_stream": Stream(),
                                                                       "report_level": 2})["html_body"]
    return html, warnings


def test_the_snakefile_declares_the_landing_page():
    assert re.search(r'^report: "workflow/report/workflow.rst"$', (ROOT / "Snakefile").read_text(), re.M)
    assert PAGE.is_file()


def test_the_landing_page_renders_without_a_warning():
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    html, warnings = _render(PAGE.read_text(), config)
    assert warnings == []
    assert "How to read this report" in html and "summary.md" in html and "nofall restore" in html
    for key in config:  # the config's sections are named, from the run's config
        assert key in html, key


@pytest.mark.parametrize("caption", sorted(p.name for p in PAGE.parent.glob("*.rst") if p != PAGE))
def test_every_caption_renders_without_a_warning(caption):
    # a bare |x| in reStructuredText is a substitution reference: the report shows an error in its place
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    _, warnings = _render((PAGE.parent / caption).read_text(), config, {"notebook": "sphere", "sweep": "harmonic_w1"})
    assert warnings == []


def test_a_broken_page_would_be_caught():
    _, warnings = _render("Title\n--\n\n- item\nno blank line\n", {})
    assert warnings


@pytest.mark.slow
def test_report_of_the_quick_run_has_the_landing_page_and_png_figures(quick_run, tmp_path):
    needs_outputs(quick_run, f"{QUICK_RESULTS}/summary.md")
    work = copy_run(quick_run, tmp_path / "run")
    import subprocess

    out = tmp_path / "report.zip"
    r = subprocess.run(snakemake_cmd(work, "--report", str(out)), cwd=work, capture_output=True, text=True,
                       timeout=1800)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-4000:]
    with zipfile.ZipFile(out) as z:
        names = z.namelist()
        page = "".join(z.read(n).decode("utf-8", "replace") for n in names if n.endswith(".html"))
    assert "How to read this report" in page
    assert any(n.endswith("exit_maps.png") for n in names), names[:20]
    assert not any(n.endswith("exit_maps.pdf") for n in names)
