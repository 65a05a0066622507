"""nofall.figures.animation_sphere and its rules: the pivot as a double integral of a(t), the frames of a
sphere run (on the sphere between samples, stick and fall states), GIF/MP4 files with one frame per frame
time, config errors naming the key, and the sphere animations and notebook as jobs of the quick DAG."""

from __future__ import annotations

import copy
import math
import re
import subprocess

import jsonschema
import numpy as np
import pytest
from PIL import Image
from support import QUICK, QUICK_RESULTS, ROOT, SNAKEMAKE, need_ffmpeg, run_snakemake

from nofall.artifact import schemas
from nofall.artifact.configerrors import describe
from nofall.core.forcing import Forcing
from nofall.figures import animation_sphere as asph
from nofall.science.sphere_validation import circular
from nofall.sphere import PivotForcing

CIRCLE = circular(8.0, 3.0)
MIXED = PivotForcing(Forcing.multiharmonic([2.0, 1.0], [3.0, 5.0], [0.3, -1.0], offset=0.4),
                     Forcing.harmonic(5.0, 2.0, phase=0.7))


def _run(n_turns=1.0):
    """A synthetic run: u on the cone theta = 0.3 turning once per 2 s; samples at t = 0, 0.25, ..., 3 s;
    stuck (mode 0) from the sample at t = 1 until the sample at t = 1.5 (u held there)."""
    t = np.arange(13) * 0.25
    psi = math.pi * n_turns * np.where(t < 1.0, t, np.where(t < 1.5, 1.0, t - 0.5))
    u = np.stack([np.sin(0.3) * np.cos(psi), np.sin(0.3) * np.sin(psi), np.full_like(t, np.cos(0.3))], axis=-1)
    mode = np.where((t >= 1.0) & (t < 1.5), 0, 1)
    return t, u, mode


def test_the_pivot_path_has_the_forcing_as_second_derivative():
    t, h = np.linspace(0.0, 7.0, 301), 1e-3
    for f in (CIRCLE, MIXED):
        P2 = (asph.pivot_path(f, t + h) - 2 * asph.pivot_path(f, t) + asph.pivot_path(f, t - h)) / h**2
        # central difference: error h^2/12 max|P''''| <= 1e-6/12 * 8 * 81, plus rounding ~ 4 eps |P| / h^2
        np.testing.assert_allclose(P2, np.stack([f(s) for s in t]), atol=1e-4)
    # circular forcing: the circle of radius A/w^2, opposite to a (zero mean position and velocity)
    P = asph.pivot_path(CIRCLE, t)
    np.testing.assert_allclose(P[:, :2], -8.0 / 9.0 * np.stack([np.cos(3 * t), np.sin(3 * t)], axis=-1), atol=1e-14)
    assert np.all(P[:, 2] == 0.0)
    with pytest.raises(ValueError, match="forcing must be a PivotForcing"):
        asph.pivot_path(Forcing.harmonic(1.0, 1.0), t)


def test_frames_follow_the_samples_on_the_sphere_with_stick_and_fall_states():
    t, u, mode = _run()
    fr = asph.sphere_frames(t, u, mode, CIRCLE, fps=4, speed=0.5)
    assert len(fr.t) == 3 * 8 + 1 and fr.t[-1] == 3.0  # floor(3 s / 0.5 * 4) + 1 frames, the last at t[-1]
    np.testing.assert_allclose(np.diff(fr.t), 0.125)
    np.testing.assert_allclose(np.linalg.norm(fr.u, axis=1), 1.0, atol=1e-15)
    at = np.isin(fr.t, t)  # a frame at a sample time is that sample
    np.testing.assert_allclose(fr.u[at], u[np.searchsorted(t, fr.t[at])], atol=1e-15)
    # the state of a frame is the mode of the last sample at or before it: stuck on [1, 1.5)
    np.testing.assert_array_equal(fr.stuck, (fr.t >= 1.0) & (fr.t < 1.5))
    assert not fr.fallen.any()
    np.testing.assert_allclose(fr.pivot, asph.pivot_path(CIRCLE, fr.t))
    np.testing.assert_allclose(fr.tip(2.0), fr.pivot + 2.0 * fr.u)
    fell = asph.sphere_frames(t, u, np.where(t >= 1.0, 0, 1), CIRCLE, fps=4, speed=0.5, exit_time=2.5)
    np.testing.assert_array_equal(fell.fallen, fell.t >= 2.5)
    assert not (fell.stuck & fell.fallen).any() and fell.stuck[fell.t == 2.0].all()
    assert [asph.state_label(fell, i) for i in (0, 8, 20)] == ["slip", "stick", "fallen"]


@pytest.mark.parametrize("edit, match", [
    (lambda t, u, m, kw: kw.update(fps=0), "fps must be"),
    (lambda t, u, m, kw: kw.update(speed=math.inf), "speed must be"),
    (lambda t, u, m, kw: m.__setitem__(3, 2), "mode must hold"),
    (lambda t, u, m, kw: kw.update(u=u[:, :2]), "must hold n >= 2 samples"),
    (lambda t, u, m, kw: t.__setitem__(5, 0.0), "non-decreasing"),
    (lambda t, u, m, kw: u.__setitem__((2, 0), np.nan), "finite"),
])
def test_bad_frame_input_is_named(edit, match):
    t, u, mode = _run()
    kw = {"fps": 4.0, "speed": 1.0}
    edit(t, u, mode, kw)
    with pytest.raises(ValueError, match=match):
        asph.sphere_frames(t, kw.pop("u", u), mode, CIRCLE, **kw)


def test_the_gif_has_one_frame_per_frame_time_and_the_same_bytes_twice(tmp_path):
    t, u, mode = _run()
    fr = asph.sphere_frames(t, u, mode, CIRCLE, fps=3)
    out = tmp_path / "a" / "sphere.gif"
    asph.write_sphere_animation(out, fr, 1.0, "test\nsecond line", fps=3, trail=0.5, dpi=40)
    with Image.open(out) as im:
        assert im.n_frames == len(fr.t) == 10 and im.size == (192, 160)
    assert [f.name for f in out.parent.iterdir()] == ["sphere.gif"]  # no temporary file left
    again = tmp_path / "b.gif"
    asph.write_sphere_animation(again, fr, 1.0, "test\nsecond line", fps=3, trail=0.5, dpi=40)
    assert again.read_bytes() == out.read_bytes()  # deterministic: archived byte for byte
    for kw, name in (({"l": 0.0}, "l must be"), ({"trail": -1.0}, "trail must be"), ({"fps": 0}, "fps must be")):
        args = {"l": 1.0, "title": "t", "fps": 3, "trail": 0.5, **kw}
        with pytest.raises(ValueError, match=name):
            asph.write_sphere_animation(tmp_path / "x.gif", fr, **args)
    assert not (tmp_path / "x.gif").exists()


def test_an_mp4_is_written(tmp_path):
    need_ffmpeg()
    t, u, mode = _run()
    out = tmp_path / "sphere.mp4"
    asph.write_sphere_animation(out, asph.sphere_frames(t, u, mode, CIRCLE, fps=2), 1.0, "test", fps=2, dpi=40)
    assert out.read_bytes()[4:8] == b"ftyp"


@pytest.mark.parametrize("bad, key", [({"sphere_cone": {"trail": -1.0}}, "sphere_cone.trail"),
                                      ({"sphere_survivor": {"fps": 0}}, "sphere_survivor.fps"),
                                      ({"sphere_survivor": {"case": "Linear"}}, "sphere_survivor.case")])
def test_a_bad_sphere_animation_value_gets_an_error_naming_its_key(bad, key):
    with pytest.raises(jsonschema.ValidationError) as err:
        schemas.load(ROOT / "workflow" / "schemas").validate(copy.deepcopy(bad), "animations.schema.yaml")
    assert key in describe(err.value, "animations")


def test_a_survivor_case_missing_from_the_sphere_section_is_a_config_error(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("animations:\n  sphere_survivor:\n    case: circle\n")
    r = subprocess.run([str(SNAKEMAKE), "-n", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
                        "--configfile", str(QUICK), str(bad)], cwd=tmp_path, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode != 0
    assert ("config animations.sphere_survivor.case: 'circle' is not a case of section sphere.wazewski "
            "(its cases: circular, linear)") in r.stdout + r.stderr


def test_the_sphere_animations_and_notebook_are_jobs_of_the_quick_dag(tmp_path):
    targets = [f"{QUICK_RESULTS}/animations/sphere_{n}.{ext}" for n in ("cone", "survivor") for ext in ("gif", "mp4")]
    r = run_snakemake(tmp_path, "-n", *targets, f"{QUICK_RESULTS}/notebooks/sphere.html", timeout=600)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out[-3000:]
    for rule, n in (("animations_sphere_cone", 2), ("animations_sphere_survivor", 2), ("notebook_run", 1),
                    ("notebook_html", 1), ("sphere_trajectories", 1), ("sphere_never_fall", 1)):
        assert re.search(rf"^{rule}\s+{n}$", out, re.M), (rule, out[-3000:])
