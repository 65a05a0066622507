# Computer-assisted proofs in ball arithmetic: each configured case is attempted and written
# to results/certificates/<name>.json (the certificate, or the reason it failed); a summary re-checks
# every certificate from its file alone. Wall times go only to *_timing.csv.


config.setdefault("certificates", {})
validate(config["certificates"], "../schemas/certificates.schema.yaml")

from nofall.rigorous import family as certificates_lib

certificates_lib.check_section(config["certificates"])

CERTIFICATES = f"{RESULTS}/certificates"
CERTIFICATE_CASES = {c["name"]: c for c in config["certificates"]["cases"]}
CERTIFICATES_OUTPUTS = (
    [f"{CERTIFICATES}/{n}.json" for n in CERTIFICATE_CASES]
    + [f"{CERTIFICATES}/timing/{n}_timing.csv" for n in CERTIFICATE_CASES]
    + [f"{CERTIFICATES}/{n}" for n in ("summary.csv", "check_timing.csv", "numbers.json")]
)


rule certificates_case:
    "Computer-assisted proof in ball arithmetic (python-flint) of one configured case: a certificate or why it failed."
    input:
        lib=library_sources("../scripts/certificates_case.py"),
    output:
        record=f"{CERTIFICATES}/{{name}}.json",
        timing=f"{CERTIFICATES}/timing/{{name}}_timing.csv",
    log:
        log_path("certificates_case_{name}"),
    benchmark:
        benchmark_path("certificates_case_{name}")
    wildcard_constraints:
        name="|".join(CERTIFICATE_CASES) or "no-case",
    conda:
        NOFALL_ENV
    params:
        case=lambda wc: CERTIFICATE_CASES[wc.name],
        pendulum=config["pendulum"],
        precision_bits=config["certificates"]["precision_bits"],
        radius=config["certificates"]["radius"],
    script:
        "../scripts/certificates_case.py"


rule certificates_summary:
    "Re-check every certificate from its file alone; summary table, check timings and numbers.json."
    input:
        lib=library_sources("../scripts/certificates_summary.py"),
        records=[f"{CERTIFICATES}/{n}.json" for n in CERTIFICATE_CASES],
    output:
        summary=report(
            f"{CERTIFICATES}/summary.csv",
            caption="../report/certificates_summary_table.rst",
            category="Certificates",
            subcategory="Tables",
        ),
        summary_meta=f"{CERTIFICATES}/summary.json",
        timing=f"{CERTIFICATES}/check_timing.csv",
        timing_meta=f"{CERTIFICATES}/check_timing.json",
        numbers=f"{CERTIFICATES}/numbers.json",
    log:
        log_path("certificates_summary"),
    benchmark:
        benchmark_path("certificates_summary")
    conda:
        NOFALL_ENV
    params:
        pendulum=config["pendulum"],
        section=config["certificates"],
    script:
        "../scripts/certificates_summary.py"


TARGETS["certificates"] = list(CERTIFICATES_OUTPUTS)
NUMBERS["certificates"] = str(rules.certificates_summary.output.numbers)
if "stick_slip" in CERTIFICATE_CASES:  # the notebook re-proves this case's certificate live
    NOTEBOOK_INPUTS["certificates"] = {
        "numbers": f"{CERTIFICATES}/numbers.json",
        "summary": f"{CERTIFICATES}/summary.csv",
        "certificate": f"{CERTIFICATES}/stick_slip.json",
    }
