"""Provenance of the pipeline's outputs: code hashes, the git commit, configuration hashes.

Snakemake does not watch ``src/``. Every rule passes the hash of the code its stage
runs as a param (:func:`ttbpdem.stages.stage_code`), so a change to that code re-runs
the stage and nothing else. The code is found, not listed: the stage's function and
the functions of its module it calls, plus the source files of every ``ttbpdem``
module they import, transitively (:func:`import_closure`). A package whose
``__init__`` loads its modules by name at run time (``importlib.import_module``, as
:func:`ttbpdem.models.get` does) brings all of its modules and subpackages into the
closure, so a new model is covered without a list to update. The parent packages of a
module come with their own ``__init__`` only: a package that gathers its modules'
names (:mod:`ttbpdem.stages`) does not bring every module it gathers into the closure
of each.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import subprocess
from collections.abc import Iterable
from pathlib import Path

from . import __version__

PACKAGE = __name__.partition(".")[0]
#: Folder of the package's sources.
SOURCE_ROOT = Path(__file__).resolve().parent
#: Folder of the package's shipped data files (profiles, Hertz and Kalker tables).
DATA_ROOT = SOURCE_ROOT / "data"


def module_file(name: str) -> Path:
    """Source file of module ``name`` of the package (``"ttbpdem.models.planar"``)."""
    parts = name.split(".")
    if parts[0] != PACKAGE:
        raise ValueError(f"module must be part of {PACKAGE}, got {name!r}")
    base = SOURCE_ROOT.joinpath(*parts[1:])
    return base / "__init__.py" if base.is_dir() else base.with_suffix(".py")


def _is_package(name: str) -> bool:
    return module_file(name).name == "__init__.py"


@functools.cache
def _tree(name: str) -> ast.Module:
    return ast.parse(module_file(name).read_text(), filename=str(module_file(name)))


def _exists(name: str) -> bool:
    return name.split(".")[0] == PACKAGE and module_file(name).is_file()


def _loaded(node: ast.Import | ast.ImportFrom, module: str, alias: ast.alias) -> list[str]:
    """The package's module that one name of an import statement of ``module`` loads."""
    if isinstance(node, ast.Import):
        return [alias.name] if _exists(alias.name) else []
    if node.level:
        parts = module.split(".")
        parts = parts[: len(parts) - node.level + (1 if _is_package(module) else 0)]
        target = ".".join(parts + ([node.module] if node.module else []))
    else:
        target = node.module or ""
    if not _exists(target):
        return []
    sub = f"{target}.{alias.name}"      # ``from pkg import name``: a submodule, or a name of pkg
    return [sub] if _exists(sub) else [target]


def _imported(node: ast.Import | ast.ImportFrom, module: str) -> list[str]:
    """The package's modules an import statement of ``module`` loads (parents excluded)."""
    return [m for alias in node.names for m in _loaded(node, module, alias)]


def _imports(nodes: Iterable[ast.AST], module: str) -> set[str]:
    """The package's modules that import statements anywhere under ``nodes`` load."""
    found: set[str] = set()
    for root in nodes:
        for node in ast.walk(root):
            if isinstance(node, ast.Import | ast.ImportFrom):
                found.update(_imported(node, module))
    return found


def _loads_by_name(name: str) -> bool:
    """Whether module ``name`` calls ``importlib.import_module``."""
    return any(isinstance(n, ast.Attribute) and n.attr == "import_module"
               for n in ast.walk(_tree(name)))


def _package_modules(name: str) -> set[str]:
    """Every module and subpackage of package ``name`` (a subpackage's own modules are
    the ones its ``__init__`` imports)."""
    folder = module_file(name).parent
    files = {p.stem for p in folder.glob("*.py") if p.stem != "__init__"}
    packages = {p.parent.name for p in folder.glob("*/__init__.py")}
    return {f"{name}.{m}" for m in files | packages}


def import_closure(modules: Iterable[str]) -> list[str]:
    """Every module of the package whose code importing ``modules`` can run, sorted.

    Transitive over ``import`` statements anywhere in a module (function-level ones
    included); a package whose ``__init__`` calls ``importlib.import_module`` brings all
    its modules and subpackages. The parent packages of each module are in it too
    (Python runs their ``__init__``), but not what a parent imports: a package's
    ``__init__`` that gathers its modules' names runs none of their code, so a module's
    closure holds the modules of its package that it imports itself and no others.
    Modules outside the package are left out.
    """
    todo = [m for m in modules if _exists(m)]
    seen: set[str] = set()
    parents: set[str] = set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        parts = name.split(".")
        parents.update(".".join(parts[:i]) for i in range(1, len(parts)))
        todo.extend(_imports([_tree(name)], name))
        if _is_package(name) and _loads_by_name(name):
            todo.extend(_package_modules(name))
    return sorted(seen | parents)


def _top_level(tree: ast.Module) -> dict[str, ast.AST]:
    """Functions, classes and assigned names defined at a module's top level."""
    defs: dict[str, ast.AST] = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            defs[node.name] = node
        elif isinstance(node, ast.Assign | ast.AnnAssign):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            defs.update({t.id: node for t in targets if isinstance(t, ast.Name)})
    return defs


def _import_bindings(tree: ast.Module, module: str) -> dict[str, list[str]]:
    """Name bound by each top-level import of ``module`` -> the modules it loads."""
    out: dict[str, list[str]] = {}
    for node in tree.body:
        if isinstance(node, ast.Import | ast.ImportFrom):
            for alias in node.names:
                bound = (alias.asname or alias.name).split(".")[0]
                out[bound] = _loaded(node, module, alias)
    return out


def function_code(module: str, name: str) -> tuple[list[str], list[str]]:
    """The code that calling ``module.name`` runs.

    Returns
    -------
    sources : list of str
        Source text of ``name`` and of every top-level definition of ``module`` it
        refers to, transitively, sorted by name.
    modules : list of str
        :func:`import_closure` of the modules those definitions import (top-level
        imports they use, and imports in their bodies).
    """
    tree = _tree(module)
    defs, bindings = _top_level(tree), _import_bindings(tree, module)
    if name not in defs:
        raise ValueError(f"{module} defines no {name!r}")
    reached: dict[str, ast.AST] = {}
    used: set[str] = set()
    todo = [name]
    while todo:
        current = todo.pop()
        if current in reached:
            continue
        reached[current] = defs[current]
        for node in ast.walk(defs[current]):
            if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load):
                if node.id in defs:
                    todo.append(node.id)
                used.update(bindings.get(node.id, ()))
    used.update(_imports(reached.values(), module))
    text = module_file(module).read_text()
    sources = [ast.get_source_segment(text, reached[k]) or "" for k in sorted(reached)]
    return sources, import_closure(used)


def reads_data(name: str) -> bool:
    """Whether module ``name`` reads the package's data folder: a string in its code
    names the folder (``"data"``, or a path in it such as ``"data/profiles"``)."""
    folder = DATA_ROOT.name
    return any(isinstance(node, ast.Constant) and isinstance(node.value, str)
               and (node.value == folder or node.value.startswith(f"{folder}/"))
               for node in ast.walk(_tree(name)))


def data_files() -> list[Path]:
    """Every file under the package's data folder, sorted."""
    return sorted(p for p in DATA_ROOT.rglob("*") if p.is_file())


@functools.cache
def code_hash(module: str, name: str) -> str:
    """Short SHA-256 of the package version and the code calling ``module.name`` runs
    (:func:`function_code`), and of every data file when a module of that code reads
    the data folder (:func:`reads_data`): 16 hexadecimal digits."""
    sources, modules = function_code(module, name)
    digest = hashlib.sha256(__version__.encode())
    for text in sources:
        digest.update(text.encode())
    for mod in modules:
        digest.update(mod.encode())
        digest.update(module_file(mod).read_bytes())
    if any(reads_data(mod) for mod in modules):
        for path in data_files():
            digest.update(path.relative_to(DATA_ROOT).as_posix().encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def git_commit(path: str | Path = SOURCE_ROOT) -> str:
    """Commit checked out in the git working tree holding ``path``, with ``-dirty``
    appended when a tracked file differs from it, as ``git describe --dirty`` marks it
    (untracked files do not count; nor can git tell), or ``"unknown"`` (not in a
    checkout, or no git)."""
    commit = _git(path, "rev-parse", "HEAD")
    if not commit:
        return "unknown"
    changes = _git(path, "status", "--porcelain", "--untracked-files=no")
    return commit if changes == "" else f"{commit}-dirty"


def _git(path: str | Path, *args: str) -> str | None:
    """The stripped output of ``git -C path ARGS``, or None when it fails."""
    try:
        result = subprocess.run(["git", "-C", str(path), *args], capture_output=True,
                                text=True, timeout=10, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return result.stdout.strip() if result.returncode == 0 else None
