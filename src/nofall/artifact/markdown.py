"""Tables for a notebook's display: rows (lists of dicts, as ``nofall.core.io.read_rows`` returns them) as
Markdown, so that a notebook needs no table library beyond what ``make`` installs."""

from __future__ import annotations

from typing import Any, Mapping, Sequence


def markdown_table(rows: Sequence[Mapping[str, Any]], columns: Sequence[str] | None = None,
                   max_rows: int | None = None) -> str:
    """Rows as a Markdown table (a notebook's display without pandas): ``columns`` (default the first
    row's keys) in order, floats to 6 significant digits, at most ``max_rows`` rows with a line saying how
    many are left out; "(no rows)" for an empty table."""
    if not rows:
        return "(no rows)"
    cols = list(rows[0] if columns is None else columns)
    shown = list(rows if max_rows is None else rows[:max_rows])

    def cell(v: Any) -> str:
        text = f"{v:.6g}" if isinstance(v, float) else str(v)
        return text.replace("|", "\\|").replace("\n", " ")

    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(cell(r.get(c, "")) for c in cols) + " |" for r in shown]
    if len(shown) < len(rows):
        lines.append(f"\n({len(rows) - len(shown)} more rows not shown)")
    return "\n".join(lines)
