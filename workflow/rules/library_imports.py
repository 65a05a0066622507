"""Which library modules a workflow script imports, directly or not (common.smk's ``library_sources``).

Snakemake tracks a rule's own script and parameters, not the modules the script imports, so every rule
takes the modules its script reaches as an input: editing a figure module then reruns figures, never
numerics. Finding them means parsing the library (``ast``): some 80 modules, a third of a second of
every snakemake process, and a cluster job starts two. The per-module import lists are therefore kept
in ``__pycache__/library-imports-<digest>.json`` beside this file (gitignored, disposable), where the
digest is of every library module's path and bytes: any edit to the library is a new file, never a
stale answer. Without a writable ``__pycache__`` the lists are computed in memory, as before.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import json
import os
import tempfile
from pathlib import Path

#: Bumped when what is stored changes meaning (a new kind of import followed).
FORMAT = 1


def source_text(path: Path) -> str:
    """Python source of a script, or the code cells of a notebook (.ipynb)."""
    text = path.read_text()
    if path.suffix == ".ipynb":
        cells = json.loads(text)["cells"]
        text = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
    return text


class LibraryImports:
    """The import graph of the package at ``library`` (a ``nofall`` source folder)."""

    def __init__(self, library: Path, cache_dir: Path | None = None):
        self.library = Path(library)
        self.cache_dir = cache_dir
        self._imports: dict[str, tuple[str, ...]] | None = None

    # ------------------------------------------------------------------ names and files
    def module_name(self, f: Path) -> str:
        rel = f.relative_to(self.library).with_suffix("").parts
        return ".".join(["nofall", *(rel[:-1] if rel[-1] == "__init__" else rel)])

    @functools.cache
    def module_files(self, name: str) -> tuple[Path, ...]:
        """Files executed by ``import name`` for a module of the library (its packages' __init__ first)."""
        parts = name.split(".")
        if parts[0] != "nofall":
            return ()
        files = []
        for i in range(1, len(parts) + 1):
            base = self.library.joinpath(*parts[1:i])
            for f in (base / "__init__.py", base.with_suffix(".py")):
                if f.is_file():
                    files.append(f)
                    break
        return tuple(files)

    def package_modules(self, pkg: str) -> list[str]:
        """Dotted names of every module under library package ``pkg``."""
        root = self.library.joinpath(*pkg.split(".")[1:])
        return [".".join(["nofall", *f.relative_to(self.library).with_suffix("").parts]) for f in root.rglob("*.py")]

    def imported_names(self, tree: ast.AST, module: str, is_package: bool = False) -> set[str]:
        """Modules a parsed file imports anywhere (function bodies too): ``from a import b`` gives a and
        a.b (b may be a submodule); ``importlib.import_module(f"pkg.{x}")`` gives every module of pkg."""
        names = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names.update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:  # relative: resolved against the importing module's package
                    parts = module.split(".")  # a package (its __init__) is named by its own path
                    pkg = parts[: len(parts) - node.level + 1] if is_package else parts[: len(parts) - node.level]
                    base = ".".join(pkg + ([base] if base else []))
                names.add(base)
                names.update(f"{base}.{a.name}" for a in node.names)
            elif isinstance(node, ast.Call) and getattr(node.func, "attr", None) == "import_module" and node.args:
                arg = node.args[0]
                if isinstance(arg, ast.Constant):
                    names.add(arg.value)
                elif isinstance(arg, ast.JoinedStr) and arg.values and isinstance(arg.values[0], ast.Constant):
                    # a computed name: all modules of the package its constant prefix names
                    names.update(self.package_modules(arg.values[0].value.rstrip(".")))
        return names

    # ------------------------------------------------------------------ the graph, cached on disk
    def _parse_module(self, f: Path) -> tuple[str, ...]:
        tree = ast.parse(f.read_bytes())
        return tuple(sorted(self.imported_names(tree, self.module_name(f), f.name == "__init__.py")))

    def module_imports(self, f: Path) -> tuple[str, ...]:
        """Modules library file ``f`` imports (every module's list is read or computed once per process)."""
        if self._imports is None:
            self._imports = self._load_or_build()
        rel = f.relative_to(self.library).as_posix()
        if rel not in self._imports:  # a module created after the digest was taken
            self._imports[rel] = self._parse_module(f)
        return self._imports[rel]

    def _load_or_build(self) -> dict[str, tuple[str, ...]]:
        files = sorted(self.library.rglob("*.py"))
        digest = hashlib.sha256(str(FORMAT).encode())
        for f in files:
            digest.update(f.relative_to(self.library).as_posix().encode() + b"\0" + f.read_bytes() + b"\0")
        path = self.cache_dir / f"library-imports-{digest.hexdigest()[:32]}.json" if self.cache_dir else None
        if path is not None and path.is_file():
            try:
                return {k: tuple(v) for k, v in json.loads(path.read_text()).items()}
            except (OSError, ValueError):
                pass  # a damaged file: rebuilt below
        graph = {f.relative_to(self.library).as_posix(): self._parse_module(f) for f in files}
        if path is not None:
            self._store(path, graph)
        return graph

    @staticmethod
    def _store(path: Path, graph: dict[str, tuple[str, ...]]) -> None:
        """Write atomically (jobs start side by side) and drop the files of older library states."""
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".library-imports-")
            with os.fdopen(fd, "w") as fh:
                json.dump(graph, fh, sort_keys=True)
            os.replace(tmp, path)
            for old in path.parent.glob("library-imports-*.json"):
                if old != path:
                    old.unlink(missing_ok=True)
        except OSError:
            pass  # a read-only checkout: the graph stays in memory only

    @functools.cache
    def closure(self, script: Path) -> tuple[str, ...]:
        """Paths (sorted str) of the library modules ``script`` imports, directly or through others."""
        todo = sorted(self.imported_names(ast.parse(source_text(script)), "__main__"))
        seen: set[Path] = set()
        while todo:
            for f in self.module_files(todo.pop()):
                if f not in seen:
                    seen.add(f)
                    todo += self.module_imports(f)
        return tuple(sorted(str(f) for f in seen))
