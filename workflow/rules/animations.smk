# Animations (issue 18): a periodic orbit of section periodic on its moving pivot, beside the
# phase-strip trace -> results/animations/orbit_<case>.gif / .mp4. Drawn from the periodic tables, so
# an animation change reruns no orbit search. Not a result family (no numbers, no paper section): it
# is listed in ARTIFACT_KEYS (paper.smk) and included after paper.smk, before archive.smk (archived).

config.setdefault("animations", {})
validate(config["animations"], "../schemas/animations.schema.yaml")

ANIMATIONS_DIR = f"{RESULTS}/animations"
_periodic_cases = {c["name"]: c for c in config["periodic"]["cases"]}
for _case in config["animations"]["cases"]:
    if _case not in _periodic_cases:
        raise ValueError(f"config animations.cases: {_case!r} is not a case of section periodic "
                         f"(its cases: {', '.join(sorted(_periodic_cases))})")

ANIMATION_TARGETS = [f"{ANIMATIONS_DIR}/orbit_{c}.{ext}" for c in config["animations"]["cases"]
                     for ext in config["animations"]["formats"]]


wildcard_constraints:
    anim_case="|".join(sorted(_periodic_cases)) or "(?!)",
    anim_format="gif|mp4",


rule animations_orbit:
    "Animation of one periodic orbit: the rod on its moving pivot beside the phase-strip trace (GIF or MP4)."
    input:
        lib=library_sources("../scripts/animations_orbit.py"),
        orbits=f"{PERIODIC}/orbits.csv",
        trajectories=f"{PERIODIC}/orbit_trajectories.csv",
    output:
        animation=report(f"{ANIMATIONS_DIR}/orbit_{{anim_case}}.{{anim_format}}",
                         caption="../report/animations_orbit.rst", category="Animations"),
    log:
        log_path("animations_orbit_{anim_case}_{anim_format}"),
    benchmark:
        benchmark_path("animations_orbit_{anim_case}_{anim_format}")
    params:
        case=lambda wc: _periodic_cases[wc.anim_case],
        section=config["animations"],
        l=config["pendulum"]["l"],
    conda:
        NOFALL_ENV
    script:
        "../scripts/animations_orbit.py"


TARGETS["animations"] = lambda: list(ANIMATION_TARGETS)
