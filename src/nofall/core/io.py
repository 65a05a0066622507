"""Result files: CSV tables with a JSON metadata sidecar, written atomically.

A table ``x.csv`` always comes with ``x.json`` holding its provenance (package version, config hash,
seed, column descriptions, anything the caller adds). Both are written to a temporary file in the same
directory and renamed into place, so a reader (or an interrupted job) never sees a half-written file.
Floats are written with ``repr`` precision (17 significant digits) so that tables are bit-exact and
byte-identical between identical runs.
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterable, Iterator, Mapping, Sequence

import numpy as np

from nofall.core.version import __version__


@contextmanager
def atomic_write(path: str | os.PathLike, mode: str = "w") -> Iterator[Any]:
    """Open a temporary sibling of ``path`` for writing; rename it onto ``path`` only on success."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, mode, newline=None if "b" in mode else "") as fh:
            yield fh
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; results are ordinary files
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def config_hash(config: Mapping[str, Any]) -> str:
    """SHA-256 of the config serialised canonically (sorted keys), first 16 hex digits."""
    blob = json.dumps(config, sort_keys=True, default=_json_default, separators=(",", ":"))
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def _json_default(x: Any) -> Any:
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.floating):
        return _clean_float(float(x))
    if isinstance(x, np.ndarray):
        return [_json_default(v) if isinstance(v, (np.generic, np.ndarray)) else v for v in x.tolist()]
    if isinstance(x, (set, tuple)):
        return list(x)
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


def _clean_float(x: float) -> float | str:
    return x if math.isfinite(x) else repr(x)  # JSON has no NaN/inf: keep them as strings


def _clean(obj: Any) -> Any:
    if isinstance(obj, float):
        return _clean_float(obj)
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.generic):
        return _clean(obj.item())
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    return obj


def write_json(path: str | os.PathLike, data: Mapping[str, Any]) -> None:
    """Write ``data`` as indented, key-sorted JSON (NaN/inf become strings), atomically."""
    with atomic_write(path) as fh:
        json.dump(_clean(dict(data)), fh, indent=2, sort_keys=True)
        fh.write("\n")


def provenance(sections: Mapping[str, Any], seed: int, **extra: Any) -> dict[str, Any]:
    """Sidecar metadata of a result: config hash of the ``sections`` used, the seed, ``extra``.

    ``sections`` maps a config path (e.g. "validation.orbit") to that section's (default-filled)
    content; the hash covers exactly those, so an unrelated config change leaves it unchanged.
    """
    return {"config_hash": config_hash(dict(sections)), "config_sections": sorted(sections), "seed": int(seed), **extra}


def read_json(path: str | os.PathLike) -> dict:
    with open(path) as fh:
        return json.load(fh)


def _fmt(v: Any) -> str:
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (np.integer,)):
        return str(int(v))
    return str(v)


def write_table(
    path: str | os.PathLike,
    rows: Sequence[Mapping[str, Any]] | Mapping[str, Sequence[Any]],
    metadata: Mapping[str, Any] | None = None,
    columns: Sequence[str] | None = None,
) -> None:
    """Write a CSV table and its JSON sidecar (same stem, ``.json``).

    ``rows`` is a list of dicts (one per row) or a dict of equal-length columns. The sidecar holds
    ``metadata`` plus the package version and the column names.
    """
    if isinstance(rows, Mapping):
        cols = list(columns or rows.keys())
        n = {len(rows[c]) for c in cols}
        if len(n) > 1:
            raise ValueError(f"columns of unequal length: { {c: len(rows[c]) for c in cols} }")
        records: Iterable[Mapping[str, Any]] = (
            {c: rows[c][i] for c in cols} for i in range(n.pop() if n else 0)
        )
    else:
        cols = list(columns or (rows[0].keys() if rows else []))
        records = rows
    path = Path(path)
    with atomic_write(path) as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(cols)
        for r in records:
            w.writerow([_fmt(r[c]) for c in cols])
    meta = {"nofall_version": __version__, "columns": cols, "table": path.name}
    meta.update(metadata or {})
    write_json(path.with_suffix(".json"), meta)


def read_table(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """Read a CSV written by ``write_table`` into columns (numeric where every entry parses)."""
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        data = list(reader)
    out: dict[str, np.ndarray] = {}
    for j, c in enumerate(header):
        col = [r[j] for r in data]
        try:
            out[c] = np.array([float(v) for v in col])
        except ValueError:
            out[c] = np.array(col)
    return out


# -- typed rows ------------------------------------------------------------------------------------
_BOOL_TEXT = {"true": True, "false": False}  # exactly what ``_fmt`` writes


def parse_cell(kind: type, text: str) -> Any:
    """One CSV cell as ``kind`` (bool from "true"/"false" only, int, float incl. 'nan'/'inf', str)."""
    if kind is bool:
        if text not in _BOOL_TEXT:
            raise ValueError(f"boolean cell must be 'true' or 'false', got {text!r}")
        return _BOOL_TEXT[text]
    if kind is int:
        return int(text)
    if kind is float:
        return float(text)  # repr round-trips exactly
    return text


def _column_kind(cells: Sequence[str]) -> type:
    """float if every cell parses as one, bool if every cell is "true"/"false", else str."""
    try:
        for c in cells:
            float(c)
        return float
    except ValueError:
        pass
    if cells and all(c in _BOOL_TEXT for c in cells):
        return bool
    return str


def read_rows(path: str | os.PathLike, types: Mapping[str, type] | None = None) -> list[dict[str, Any]]:
    """Rows of a table written by ``write_table``, each cell typed: float, bool or str.

    A column's type comes from ``types`` when given (a column it does not name is inferred), else it
    is inferred from the whole column: float where every entry parses (integers come back as float,
    as from ``read_table``), bool where every entry is "true"/"false", str otherwise.
    """
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        data = list(reader)
    kinds = [(types or {}).get(c) or _column_kind([r[j] for r in data]) for j, c in enumerate(header)]
    return [{c: parse_cell(k, r[j]) for j, (c, k) in enumerate(zip(header, kinds))} for r in data]


def flag(v: Any) -> bool:
    """A boolean table cell as bool: a bool (as from ``read_rows``) or the text "true"/"false" that
    ``write_table`` writes (as from ``read_table``); anything else is a ``ValueError``, not a guess."""
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, str) and v in _BOOL_TEXT:
        return _BOOL_TEXT[v]
    raise ValueError(f"a boolean cell must be a bool or 'true'/'false', got {v!r}")
