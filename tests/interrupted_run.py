"""The killed-and-rerun -j1 quick DAG of ``conftest.interrupted_run``, in a process of its own.

    python tests/interrupted_run.py BASE

runs it in BASE/run and writes BASE/interrupted_run.json (``conftest.interrupted_to_json``). The
fixture starts this in the background when collection finishes: in a process of its own, the kill
is timed by nothing else (a test in the pytest process could hold the GIL through a long compiled
call and make it miss the job it must hit).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import conftest  # after the path insert: the helpers live there, shared with the tests


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: python tests/interrupted_run.py BASE", file=sys.stderr)
        return 2
    base = Path(argv[0])
    run = conftest.make_interrupted_run(base)
    tmp = base / "interrupted_run.json.tmp"
    tmp.write_text(json.dumps(conftest.interrupted_to_json(run)))
    tmp.rename(base / "interrupted_run.json")  # complete or absent, never half written
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
