"""Shared helpers of the DAG-level tests: the one shared quick -j2 run, running snakemake, comparing results."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
QUICK = ROOT / "config" / "quick.yaml"

try:  # the archive's list (issue 6) is the single source of truth when it exists
    from nofall.archive import NONDETERMINISTIC, is_nondeterministic
except ImportError:  # pragma: no cover - before the archive module landed
    import fnmatch

    NONDETERMINISTIC = ("results/*_timing.csv", "results/benchmarks/*", "results/logs/*", "results/archive/*")

    def is_nondeterministic(path: str, patterns=NONDETERMINISTIC) -> bool:
        return any(fnmatch.fnmatchcase(path, p) for p in patterns)


#: Targets of the DAG-level tests: the default target (everything) unless NOFALL_TEST_TARGETS names
#: some (space-separated paths or rule names), e.g. to iterate locally while a family is unfinished.
TARGETS = os.environ.get("NOFALL_TEST_TARGETS", "").split()


def snakemake_cmd(workdir: Path, *args: str, config: Path = QUICK) -> list[str]:
    """``snakemake`` on this repository's Snakefile in ``workdir`` (targets before --configfile)."""
    return [str(SNAKEMAKE), "--snakefile", str(ROOT / "Snakefile"), "--directory", str(workdir), *TARGETS, *args,
            "--configfile", str(config)]


def run_snakemake(workdir: Path, *args: str, timeout: float = 1500) -> subprocess.CompletedProcess:
    return subprocess.run(snakemake_cmd(workdir, *args), cwd=workdir, capture_output=True, text=True, timeout=timeout)


def result_files(workdir: Path) -> dict[str, Path]:
    """Every file under workdir/results, by its path relative to workdir (posix)."""
    base = workdir / "results"
    return {p.relative_to(workdir).as_posix(): p for p in sorted(base.rglob("*")) if p.is_file()}


def compare_results(a: Path, b: Path) -> tuple[list[str], list[str], list[str]]:
    """(files only in one run, deterministic files that differ, non-deterministic files skipped)."""
    fa, fb = result_files(a), result_files(b)
    missing = sorted(set(fa) ^ set(fb))
    differ, skipped = [], []
    for rel in sorted(set(fa) & set(fb)):
        if is_nondeterministic(rel):
            skipped.append(rel)
        elif fa[rel].read_bytes() != fb[rel].read_bytes():
            differ.append(rel)
    return missing, differ, skipped


@dataclass(frozen=True)
class QuickRun:
    """The shared quick run: its directory and how long ``snakemake -j2`` took (s, wall clock)."""

    workdir: Path
    elapsed: float


@pytest.fixture(scope="session")
def quick_run_info(tmp_path_factory) -> QuickRun:
    """The quick DAG run once to completion with -j2, for every slow test that only reads its outputs.

    Tests must not modify this directory (tests that tamper copy it first, see ``copy_run``), or
    the determinism and interruption comparisons against it would be wrong.
    """
    work = tmp_path_factory.mktemp("quick_j2")
    start = time.perf_counter()
    r = run_snakemake(work, "-j2")
    elapsed = time.perf_counter() - start
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-4000:]
    return QuickRun(work, elapsed)


@pytest.fixture(scope="session")
def quick_run(quick_run_info) -> Path:
    """The directory of the shared quick -j2 run (see ``quick_run_info``)."""
    return quick_run_info.workdir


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
