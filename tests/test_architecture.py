"""The package's import rules, checked on the source (issue 12):

* no module imports a private name (``_x``) or a private module from another module
  of the project: what is shared is public;
* the ground floor (conventions, validators, files, procpool, caching) imports nothing of the
  project, and the 2D hydro package imports nothing of the project above it;
* no module of the library imports the CLI.

The check parses every module with ``ast`` (function-level imports included), so an
import hidden inside a function cannot dodge it.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = {"swath_fe": ROOT / "swath_fe", "swath_fe_plugins": ROOT / "plugins" / "swath_fe_plugins"}
GROUND_FLOOR = ("swath_fe.conventions", "swath_fe.validators", "swath_fe.files", "swath_fe.procpool",
                "swath_fe.caching")
ALLOWED_PRIVATE = {"__version__", "__future__"}


def _modules():
    for pkg, base in PACKAGES.items():
        for f in sorted(base.rglob("*.py")):
            rel = f.relative_to(base).with_suffix("")
            parts = [pkg, *rel.parts]
            is_pkg = parts[-1] == "__init__"
            if is_pkg:
                parts = parts[:-1]
            yield ".".join(parts), f, is_pkg


MODULES = list(_modules())


def _imports(name: str, path: Path, is_pkg: bool):
    """[(imported module, imported name or None, line)] of the project's own modules."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = name if is_pkg else name.rpartition(".")[0]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                out.append((a.name, None, node.lineno))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            for a in node.names:
                out.append((mod, a.name, node.lineno))
    return [(m, n, ln) for m, n, ln in out if m.split(".")[0] in PACKAGES]


def _private_module(mod: str) -> bool:
    return any(p.startswith("_") and p != "__init__" for p in mod.split("."))


@pytest.mark.parametrize("name, path, is_pkg", MODULES, ids=[m[0] for m in MODULES])
def test_no_private_name_crosses_a_module(name, path, is_pkg):
    bad = []
    known = {m for m, _, _ in MODULES}
    for mod, imported, line in _imports(name, path, is_pkg):
        if _private_module(mod):
            bad.append(f"line {line}: imports private module {mod}")
        if imported and imported.startswith("_") and imported not in ALLOWED_PRIVATE and mod != name:
            # a name imported from a package may be a submodule: private either way
            bad.append(f"line {line}: from {mod} import {imported}")
        if imported and f"{mod}.{imported}" in known and _private_module(f"{mod}.{imported}"):
            bad.append(f"line {line}: imports private module {mod}.{imported}")
    assert not bad, f"{path.relative_to(ROOT)}: " + "; ".join(bad)


@pytest.mark.parametrize("name, path, is_pkg", MODULES, ids=[m[0] for m in MODULES])
def test_layers(name, path, is_pkg):
    deps = {m for m, _, _ in _imports(name, path, is_pkg)}
    if name in GROUND_FLOOR:
        assert not deps, f"{name} is ground floor and must import nothing of the project: {sorted(deps)}"
    if name == "swath_fe.hydro" or name.startswith("swath_fe.hydro."):
        above = {d for d in deps if not (d == "swath_fe.hydro" or d.startswith("swath_fe.hydro.")
                                         or d in GROUND_FLOOR or d == "swath_fe")}
        assert not above, f"{name} (2D hydro) imports from above it: {sorted(above)}"
    if name != "swath_fe.cli":
        assert "swath_fe.cli" not in deps, f"{name} imports the CLI"


def test_every_module_says_what_it_holds():
    missing = [name for name, path, _ in MODULES
               if not ast.get_docstring(ast.parse(path.read_text())) and path.stat().st_size > 200]
    assert not missing, f"modules without an opening docstring: {missing}"


# The tests, examples and benchmarks use the library as a user does: through
# its public names (a helper a test needs is public and documented).
USERS = sorted(f for d in ("tests", "examples", "benchmarks") for f in (ROOT / d).rglob("*.py"))


@pytest.mark.parametrize("path", USERS, ids=[str(f.relative_to(ROOT)) for f in USERS])
def test_tests_examples_and_benchmarks_use_public_names(path):
    bad = []
    known = {m for m, _, _ in MODULES}
    for mod, imported, line in _imports(path.stem, path, False):
        if _private_module(mod) or (imported and imported.startswith("_") and imported not in ALLOWED_PRIVATE):
            bad.append(f"line {line}: from {mod} import {imported}")
        elif imported and f"{mod}.{imported}" in known and _private_module(f"{mod}.{imported}"):
            bad.append(f"line {line}: imports private module {mod}.{imported}")
    assert not bad, f"{path.relative_to(ROOT)}: " + "; ".join(bad)
