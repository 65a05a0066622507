"""The paper's generated inputs: result numbers as TeX macros, the family sections, build information.

Every number the paper quotes comes from a family's ``results/<family>/numbers.json``
(``{"numbers": {key: value}, "metadata": {...}}``). ``render_numbers`` turns family ``F`` and key ``k``
into the macro ``\\nf`` + CamelCase(F) + CamelCase(k) (``uniqueness`` / ``max_rho_over_l`` ->
``\\nfUniquenessMaxRhoOverL``; a digit d is spelled out, 2 -> ``Two``), with the value formatted by
``format_value``:

- floats: 3 significant digits; scientific, ``\\ensuremath{1.23\\times10^{-11}}``, when the rounded
  |x| < 1e-3 or >= 1e4; 0 as ``0``; NaN as ``n/a``; +-inf as ``\\ensuremath{\\infty}``;
- ints (not bool) as they are; booleans as ``yes`` / ``no``;
- strings TeX-escaped, in ``\\textnormal`` so that every macro also works in math mode; a string that
  is a decimal numeral kept as written ("-0.4755259872", a certificate's digits) is set in math, so its
  sign is a minus, not a hyphen
  (``write_json`` stores NaN/inf as the strings "nan"/"inf": those read as floats).

Numbers are wrapped in ``\\ensuremath`` so a macro works in text and in math. Two keys that map to
one macro (``x_one`` and ``x_1``) are an error, as is a key outside ``[a-z][a-z0-9_]*``.

The module also writes the other generated TeX files (the list of family sections, the build
information behind ``\\figsourceof``, the reproducibility section); running and checking the LaTeX
build is :mod:`nofall.artifact.latexbuild`'s job. The Snakemake scripts only glue.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any, Iterable, Mapping

#: The fixed order of the result-family sections in the paper (methods and validation, equilibria,
#: periodic orbits, computer-assisted proofs, shooting and sweeps, other friction laws, the sphere);
#: registered families not listed here follow in alphabetical order.
FAMILY_ORDER = ("validation", "uniqueness", "continuity", "equilibria", "periodic", "certificates", "wazewski",
                "sweeps", "friction", "sphere")

_DIGITS = ("Zero", "One", "Two", "Three", "Four", "Five", "Six", "Seven", "Eight", "Nine")
_NAME = re.compile(r"[a-z][a-z0-9_]*\Z")


# -- macro names and values --------------------------------------------------------------------------
def camel(name: str, what: str = "name") -> str:
    """CamelCase of a ``[a-z][a-z0-9_]*`` name with digits spelled out: ``order_2nd`` -> ``OrderTwoNd``."""
    if not isinstance(name, str) or not _NAME.match(name):
        raise ValueError(f"{what} must match [a-z][a-z0-9_]*, got {name!r}")
    out = []
    for part in name.split("_"):
        for run in re.findall(r"[0-9]|[a-z]+", part):
            out.append(_DIGITS[int(run)] if run.isdigit() else run[0].upper() + run[1:])
    return "".join(out)


def macro_name(family: str, key: str) -> str:
    """The macro (without the backslash) of number ``key`` of ``family``."""
    return "nf" + camel(family, "family") + camel(key, f"key of family {family!r}")


_TEX_ESCAPES = {
    "\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
    "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}",
    "<": r"\textless{}", ">": r"\textgreater{}",
}


def tex_escape(text: str) -> str:
    """``text`` with the TeX special characters escaped (for text mode)."""
    return "".join(_TEX_ESCAPES.get(c, c) for c in str(text))


_FLOAT_STRINGS = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf, "infinity": math.inf,
                  "-infinity": -math.inf}


def format_float(x: float) -> str:
    """3 significant digits; scientific (``m\\times10^{e}``) if the rounded |x| < 1e-3 or >= 1e4."""
    x = float(x)
    if math.isnan(x):
        return r"\textnormal{n/a}"
    if math.isinf(x):
        return r"\ensuremath{\infty}" if x > 0 else r"\ensuremath{-\infty}"
    if x == 0.0:
        return r"\ensuremath{0}"
    mantissa, exp = f"{x:.2e}".split("e")  # rounds to 3 significant digits first
    e = int(exp)
    if e < -3 or e >= 4:
        return rf"\ensuremath{{{mantissa}\times10^{{{e}}}}}"
    return rf"\ensuremath{{{float(mantissa + 'e' + exp):.{max(0, 2 - e)}f}}}"


#: A decimal numeral written as a string to keep its digits: a point, or a leading minus sign.
_DECIMAL_STRING = re.compile(r"-?[0-9]*\.[0-9]+|-[0-9]+")


def format_value(value: Any) -> str:
    """The TeX text of one number: see the module docstring for the rules."""
    if isinstance(value, bool):
        return r"\textnormal{yes}" if value else r"\textnormal{no}"
    if isinstance(value, int):
        return rf"\ensuremath{{{value}}}"
    if isinstance(value, float):
        return format_float(value)
    if isinstance(value, str):
        if value.strip().lower() in _FLOAT_STRINGS:
            return format_float(_FLOAT_STRINGS[value.strip().lower()])
        if _DECIMAL_STRING.fullmatch(value):
            return rf"\ensuremath{{{value}}}"
        return rf"\textnormal{{{tex_escape(value)}}}"
    raise ValueError(f"a number must be a float, int, bool or str, got {type(value).__name__} {value!r}")


def plain_text(value: Any) -> str:
    """What ``format_value(value)`` reads as in the PDF's text, without spaces (for tests and checks).

    ``\\ensuremath{1.23\\times10^{-11}}`` -> ``1.23×10-11`` (pdftotext's minus sign, U+2212, maps to -);
    compare with the PDF's text with all whitespace removed.
    """
    tex = format_value(value)
    t = re.fullmatch(r"\\textnormal\{(.*)\}", tex)
    if t:
        tex = t.group(1)
    m = re.fullmatch(r"\\ensuremath\{(.*)\}", tex)
    if m:
        tex = m.group(1).replace(r"\times", "×").replace(r"\infty", "∞")
        tex = re.sub(r"\^\{(-?\d+)\}", r"\1", tex)
        return tex
    tex = tex.replace(r"\_", " ")  # \_ is a rule in the OT1 fonts: pdftotext reads a space
    for k, v in _TEX_ESCAPES.items():
        tex = tex.replace(v, k)
    return re.sub(r"\s+", "", tex)


def load_numbers(paths: Mapping[str, str | Path]) -> dict[str, dict[str, Any]]:
    """``{family: {key: value}}`` from ``{family: path of numbers.json}``; clear errors for bad files."""
    import json

    out: dict[str, dict[str, Any]] = {}
    for family, path in paths.items():
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"numbers file of family {family!r} not found: {str(path)!r}")
        try:
            data = json.loads(path.read_text())
        except json.JSONDecodeError as exc:
            raise ValueError(f"numbers file of family {family!r} ({str(path)!r}) is not JSON: {exc}") from None
        if not isinstance(data, dict) or not isinstance(data.get("numbers"), dict):
            raise ValueError(f"numbers file of family {family!r} ({str(path)!r}) must hold "
                             f'{{"numbers": {{key: value}}, "metadata": ...}}')
        out[family] = data["numbers"]
    return out


def macro_table(numbers: Mapping[str, Mapping[str, Any]]) -> list[tuple[str, str, str, Any]]:
    """Rows (macro, family, key, value) in family order, keys sorted; raises on a macro collision."""
    rows: list[tuple[str, str, str, Any]] = []
    seen: dict[str, tuple[str, str]] = {}
    for family in family_order(numbers):
        for key in sorted(numbers[family]):
            name = macro_name(family, key)
            if name in seen:
                f0, k0 = seen[name]
                raise ValueError(f"numbers {f0}.{k0} and {family}.{key} both map to the macro \\{name}: "
                                 "rename one of the keys")
            seen[name] = (family, key)
            value = numbers[family][key]
            format_value(value)  # reject unsupported types here, naming the key
            rows.append((name, family, key, value))
    return rows


#: TeX that phrases generated text from a count (its argument is a macro name without the backslash):
#: ``\nfplural{nfX}{orbit}{orbits}`` picks the form for the value, ``\nfcount{nfX}{orbit}{orbits}`` prints
#: the value and the form ("one orbit", "3 orbits"), ``\nftimes{nfX}`` gives "once", "twice", "3 times",
#: ``\nfifzero{nfX}{zero}{else}`` branches on 0. A macro that is not a count stops the LaTeX run.
COUNT_MACROS = "\n".join([
    # expandable (it is read inside \ifnum): an undefined control sequence names the failure
    r"\newcommand*{\nfraw}[1]{\ifcsname nfraw@#1\endcsname\csname nfraw@#1\endcsname"
    r"\else\nfNotACountOfNumbersTex{#1}0\fi}",
    r"\newcommand*{\nfplural}[3]{\ifnum\nfraw{#1}=1 #2\else #3\fi}",
    r"\newcommand*{\nfcount}[3]{\ifnum\nfraw{#1}=1 one #2\else\csname #1\endcsname{} #3\fi}",
    r"\newcommand*{\nftimes}[1]{\ifcase\nfraw{#1} no times\or once\or twice\else\csname #1\endcsname{} times\fi}",
    r"\newcommand*{\nfifzero}[3]{\ifnum\nfraw{#1}=0 #2\else #3\fi}",
])


def render_numbers(numbers: Mapping[str, Mapping[str, Any]]) -> str:
    """``numbers.tex``: one ``\\newcommand`` per number, the raw value in a trailing comment; a count
    (an int, not a bool) also gets its bare value for ``COUNT_MACROS``."""
    lines = ["% Generated by nofall.artifact.papernumbers.render_numbers from the families' numbers.json: do not edit.",
             COUNT_MACROS]
    for name, family, key, value in macro_table(numbers):
        lines.append(rf"\newcommand{{\{name}}}{{{format_value(value)}}}% {family}.{key} = {value!r}")
        if isinstance(value, int) and not isinstance(value, bool):
            lines.append(rf"\expandafter\def\csname nfraw@{name}\endcsname{{{value}}}")
    return "\n".join(lines) + "\n"


def render_numbers_table(numbers: Mapping[str, Mapping[str, Any]]) -> str:
    """A longtable of every macro and its value (the paper's appendix): each number visible once."""
    lines = [
        "% Generated by nofall.artifact.papernumbers.render_numbers_table: do not edit.",
        r"\begingroup\small",
        r"\begin{longtable}{@{}lll@{}}",
        r"\toprule family & macro & value\\ \midrule\endhead",
        r"\bottomrule\endfoot",
    ]
    for name, family, _key, _value in macro_table(numbers):
        lines.append(rf"{tex_escape(family)} & \texttt{{\char92 {name}}} & \{name}\\")
    lines += [r"\end{longtable}", r"\endgroup"]
    return "\n".join(lines) + "\n"


# -- family sections --------------------------------------------------------------------------------
def family_order(families: Iterable[str]) -> list[str]:
    """``families`` in the paper's order: ``FAMILY_ORDER`` first, any other family alphabetically after."""
    fams = set(families)
    return [f for f in FAMILY_ORDER if f in fams] + sorted(fams - set(FAMILY_ORDER))


def render_families(families: Iterable[str], section_dir: str = "paper/sections") -> str:
    """``families.tex`` (read in the preamble): ``\\nfSections`` inputs each registered family's section.

    Also defines ``\\nfHasF`` flags and ``\\famref{F}``: "Section N" for a family of this build, a plain
    mention for one that is not registered yet (so the main text never makes an undefined reference).
    """
    fams = family_order(families)
    lines = ["% Generated by nofall.artifact.papernumbers.render_families from the registry NUMBERS: do not edit."]
    for f in fams:
        camel(f, "family")
        lines.append(rf"\expandafter\def\csname nfhas@{f}\endcsname{{}}")
    lines.append(r"\makeatletter")
    lines.append(r"\newcommand{\famref}[1]{\@ifundefined{nfhas@#1}{the #1 results (not part of this build)}"
                 r"{Section~\ref{sec:#1}}}")
    lines.append(r"\newcommand{\iffamily}[2]{\@ifundefined{nfhas@#1}{}{#2}}")
    lines.append(r"\makeatother")
    body = "".join(rf"\input{{{section_dir}/{f}.tex}}" + "\n" for f in fams)
    lines.append(r"\newcommand{\nfSections}{%" + "\n" + body + "}")
    return "\n".join(lines) + "\n"


# -- build information ------------------------------------------------------------------------------
def render_buildinfo(repository_url: str, commit: str, dirty: bool,
                     scripts: Mapping[str, str] | None = None) -> str:
    """``buildinfo.tex``: the commit of the build, ``\\figsource{rule}{script}`` and ``\\figsourceof{rule}``.

    ``\\figsource`` prints the rule name and links the script at that commit
    (``<repository_url>/blob/<commit>/<script>``), the way showyourwork links a figure to its code.
    ``\\figsourceof{rule}`` does the same with the script the workflow runs for that rule, taken from
    ``scripts`` (rule name -> repository path of its script); a rule not in it stops the LaTeX run.
    """
    if not re.fullmatch(r"https?://\S+", repository_url or ""):
        raise ValueError(f"repository_url must be an http(s) URL, got {repository_url!r}")
    if not re.fullmatch(r"[0-9a-f]{7,40}|unknown", commit):
        raise ValueError(f"commit must be a hex git hash or 'unknown', got {commit!r}")
    url = repository_url.rstrip("/")
    ref = commit if commit != "unknown" else "HEAD"
    short = commit[:12]
    return "\n".join([
        "% Generated by nofall.artifact.papernumbers.render_buildinfo: do not edit.",
        rf"\newcommand{{\nfBuildCommit}}{{{commit}}}",
        rf"\newcommand{{\nfBuildCommitShort}}{{{short}}}",
        rf"\newcommand{{\nfBuildDirty}}{{{'yes' if dirty else 'no'}}}",
        rf"\newcommand{{\nfRepositoryUrl}}{{\url{{{url}}}}}",
        rf"\newcommand{{\nfBlobBase}}{{{url}/blob/{ref}/}}",
        # the rule name is printed verbatim (it has underscores); the script path goes into the URL
        r"\newcommand{\figsource}[2]{{\footnotesize[\href{\nfBlobBase\detokenize{#2}}"
        r"{\texttt{\detokenize{#1}}\,$\nearrow$}\,@\,\texttt{" + short[:7] + r"}]}}",
        *_figsourceof(scripts or {}),
    ]) + "\n"


def _figsourceof(scripts: Mapping[str, str]) -> list[str]:
    """TeX lines of ``\\figsourceof{rule}``: one ``nfScript:<rule>`` control sequence per rule's script."""
    lines = []
    for rule, script in sorted(scripts.items()):
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", str(rule)):
            raise ValueError(f"scripts: rule name must be an identifier, got {rule!r}")
        if not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_./-]*\.py", str(script)) or ".." in str(script):
            raise ValueError(f"scripts[{rule!r}] must be a relative path to a .py file, got {script!r}")
        lines.append(rf"\expandafter\def\csname nfScript:{rule}\endcsname{{{script}}}")
    # robust: captions are moving arguments; the script path is expanded before \figsource detokenizes it
    lines += [
        r"\newcommand{\nfFigSourceSwap}[2]{\figsource{#2}{#1}}",
        r"\DeclareRobustCommand{\figsourceof}[1]{\ifcsname nfScript:#1\endcsname"
        r"\edef\nfFigScript{\csname nfScript:#1\endcsname}\expandafter\nfFigSourceSwap\expandafter{\nfFigScript}{#1}"
        r"\else\errmessage{figsourceof: the workflow has no rule #1 with a script}\fi}",
    ]
    return lines


def _fmt_seconds(s: float) -> str:
    s = float(s)
    if s < 120:
        return f"{s:.1f} s"
    if s < 7200:
        return f"{s / 60:.1f} min"
    return f"{s / 3600:.2f} h"


def render_reproducibility(meta: Mapping[str, Any]) -> str:
    """The body of the reproducibility section from ``nofall.artifact.archive.collect_metadata``-style data.

    ``meta`` holds ``git`` ({commit, dirty}), ``config_hash``, ``packages`` ({name: version}),
    ``platform`` ({system, machine, python, cpu_count}), ``wall_times`` ({rule: s}) and optionally
    ``toolchain`` ({program: version line}).
    """
    git, plat = meta["git"], meta["platform"]
    times = dict(meta.get("wall_times", {}))
    total = sum(float(v) for v in times.values())
    # the platform string has no spaces: let it break after its hyphens
    system = tex_escape(plat.get("system", "?")).replace("-", r"-{}\allowbreak{}")
    lines = [
        "% Generated by nofall.artifact.papernumbers.render_reproducibility: do not edit.",
        # a 40-digit hash cannot break in a line of text: the sentence names 12 digits, the table all of them
        "Everything in this paper was computed by the Snakemake workflow of the repository "
        rf"\nfRepositoryUrl{{}} at commit \texttt{{{tex_escape(git['commit'][:12])}}}"
        + (r" (with uncommitted changes)" if git.get("dirty") else "") + ". "
        "Table~\\ref{tab:repro} lists the software and the machine of this build.",
        "",
        r"\begin{table}[ht]\centering\small",
        r"\caption{Software, configuration and machine of this build (generated).}\label{tab:repro}",
        r"\begin{tabular}{@{}l>{\raggedright\arraybackslash}p{0.55\linewidth}@{}}\toprule",
        rf"git commit & \texttt{{{tex_escape(git['commit'])}}}, uncommitted changes: "
        rf"{'yes' if git.get('dirty') else 'no'}\\",
        rf"config hash (SHA-256, 16 hex digits) & \texttt{{{tex_escape(meta['config_hash'])}}}\\",
        rf"machine & {system}, {tex_escape(plat.get('machine', '?'))}, "
        rf"{plat.get('cpu_count', '?')} logical CPUs\\",
        rf"Python & {tex_escape(plat.get('python', '?'))}\\",
        rf"wall time of the result rules & {_fmt_seconds(total)} summed over {len(times)} jobs\\",
        r"\midrule",
    ]
    for name, version in sorted(meta.get("packages", {}).items()):
        lines.append(rf"\texttt{{{tex_escape(name)}}} & {tex_escape(version)}\\")
    for prog, version in sorted(meta.get("toolchain", {}).items()):
        lines.append(rf"\texttt{{{tex_escape(prog)}}} & {tex_escape(version)}\\")
    lines += [r"\bottomrule\end{tabular}", r"\end{table}"]
    return "\n".join(lines) + "\n"
