"""What the tests share: the repository's paths, snakemake on its Snakefile, the quick config's
results directory and the comparison of two runs' results.

``tests/`` is on ``sys.path`` (``pythonpath`` in pyproject's [tool.pytest.ini_options]), so a test
in any sub-folder imports these as ``from support import ROOT``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from nofall.artifact import runcompare
from nofall.artifact.archive import NONDETERMINISTIC, is_nondeterministic  # noqa: F401 (re-exported to the tests)

#: The repository's root (the directory holding the Snakefile, src/ and tests/).
ROOT = Path(__file__).resolve().parents[2]
#: Test data files kept in the repository (schemas the tests validate against).
DATA = ROOT / "tests" / "data"
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
QUICK = ROOT / "config" / "quick.yaml"
#: The JSON schemas (YAML) of the config, one per family and one for the top level.
SCHEMAS = ROOT / "workflow" / "schemas"
#: Where the quick config writes (its results_dir, e.g. results-quick), read from config/quick.yaml: the
#: slow tests read the quick run's outputs below this directory of the run's working directory.
QUICK_RESULTS = yaml.safe_load(QUICK.read_text())["results_dir"]

#: Targets of the DAG-level tests: the default target (everything) unless NOFALL_TEST_TARGETS names
#: some (space-separated paths or rule names), e.g. to iterate locally while a family is unfinished.
TARGETS = os.environ.get("NOFALL_TEST_TARGETS", "").split()

#: Hang guard of one quick DAG run (s): the run takes 1-4 min on 2 cores, idle to loaded; at a load
#: of 20 on 2 cores (several sessions at once) it took 22 min, and 1500 s cut a -j1 run short.
DAG_TIMEOUT = 3600


def snakemake_cmd(workdir: Path, *args: str, config: Path = QUICK) -> list[str]:
    """``snakemake`` on this repository's Snakefile in ``workdir`` (targets before --configfile)."""
    return [str(SNAKEMAKE), "--snakefile", str(ROOT / "Snakefile"), "--directory", str(workdir), *TARGETS, *args,
            "--configfile", str(config)]


def run_snakemake(workdir: Path, *args: str, timeout: float = DAG_TIMEOUT) -> subprocess.CompletedProcess:
    """``snakemake_cmd(workdir, *args)`` run to its end, output captured as text."""
    return subprocess.run(snakemake_cmd(workdir, *args), cwd=workdir, capture_output=True, text=True, timeout=timeout)


def needs_outputs(workdir: Path, *paths: str) -> None:
    """Skip when NOFALL_TEST_TARGETS restricted the shared run and it did not build ``paths``.

    Without NOFALL_TEST_TARGETS the whole DAG ran, so a missing output is a failure (left to the
    test's own assertions), never a skip.
    """
    if TARGETS:
        missing = [p for p in paths if not (workdir / p).exists()]
        if missing:
            pytest.skip(f"NOFALL_TEST_TARGETS={' '.join(TARGETS)!r} did not build {missing}")


def copy_run(src: Path, dst: Path) -> Path:
    """A copy of a finished run (results and Snakemake's metadata, mtimes kept) that a test may modify."""
    shutil.copytree(src, dst, symlinks=True)
    return dst


def _local(rel: str) -> str:
    """The quick-run path ``QUICK_RESULTS/...`` of an archive name ``results/...`` (nofall.artifact.runcompare's keys)."""
    return f"{QUICK_RESULTS}/{rel[len('results/'):]}"


def result_files(workdir: Path) -> dict[str, Path]:
    """Every file under workdir/QUICK_RESULTS, by its path relative to workdir (posix)."""
    return {_local(rel): p for rel, p in runcompare.result_files(workdir, QUICK_RESULTS).items()}


def member(rel: str) -> str:
    """The archive's name ``results/...`` of a quick-run path ``QUICK_RESULTS/...`` (NONDETERMINISTIC's
    patterns are written for it)."""
    prefix = f"{QUICK_RESULTS}/"
    assert rel.startswith(prefix), rel
    return "results/" + rel[len(prefix):]


def compare_results(a: Path, b: Path) -> tuple[list[str], list[str], list[str]]:
    """(files only in one run, deterministic files that differ, non-deterministic files skipped), as
    quick-run paths; the comparison is nofall.artifact.runcompare's, the one ``make slurm-test`` prints."""
    cmp = runcompare.compare_runs(a, b, results=QUICK_RESULTS)
    return (sorted(map(_local, cmp.only_a + cmp.only_b)), [_local(r) for r in cmp.differ],
            [_local(r) for r in cmp.skipped])


def alive(pid: int) -> bool:
    """Process ``pid`` exists and is not a zombie (read from /proc)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return False


def descendants(pid: int) -> list[int]:
    """Processes whose parent chain reaches ``pid`` (from /proc)."""
    parents = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                parents[int(d.name)] = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, ValueError, IndexError):
                pass
    out, frontier = [], {pid}
    while frontier:
        kids = [p for p, pp in parents.items() if pp in frontier]
        out += kids
        frontier = set(kids)
    return out


def notebook_kernel() -> str:
    """The Jupyter kernel the notebook tests run on: "nofall" when its spec is installed (``make``
    installs it), else the venv's "python3"."""
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel

    try:
        KernelSpecManager().get_kernel_spec("nofall")
        return "nofall"
    except NoSuchKernel:
        return "python3"


def need_ffmpeg() -> None:
    """Skip without ffmpeg, except under CI (CI=true), where make setup installs it and its absence is a failure."""
    if shutil.which("ffmpeg") is None:
        if os.environ.get("CI"):
            pytest.fail("ffmpeg not on PATH under CI: make setup (DEB_PACKAGES) should have installed it")
        pytest.skip("ffmpeg (Debian package, make setup) not installed")
