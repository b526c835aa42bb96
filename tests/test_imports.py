"""Imports of the project's own modules sit at the top of the module, unless they say why not.

A function-level ``import domepilot...`` / ``from domepilot... import`` (or a relative import) is
allowed only where it breaks a real import cycle or defers a heavy or optional import (moderngl,
pygame, matplotlib, dask, ..., or a project module that loads one at its top, or one that would slow
``domepilot --help``), and then it says so on its line: ``# here: cycle with console.runner``,
``# here: keeps domepilot --help light``.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ("engine", "console", "devices", "shows", "domepilot")
MARK = "# here:"

#: Engine modules whose function-level imports are still to be moved or explained. The list only
#: shrinks: a file that has none left must leave it (test_the_to_do_list_only_shrinks).
ENGINE_TO_DO: frozenset[str] = frozenset()


def _is_project(node: ast.Import | ast.ImportFrom) -> bool:
    if isinstance(node, ast.ImportFrom):
        if node.level:
            return True   # a relative import is always one of ours
        names = [node.module or ""]
    else:
        names = [alias.name for alias in node.names]
    return any(name == "domepilot" or name.startswith("domepilot.") for name in names)


def unexplained_imports(source: str) -> list[int]:
    """Line numbers of the function-level imports of project modules in ``source`` that carry no
    ``# here: reason`` comment on any of their lines."""
    lines = source.splitlines()
    found: set[int] = set()
    for function in ast.walk(ast.parse(source)):
        if not isinstance(function, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        for node in ast.walk(function):
            if isinstance(node, (ast.Import, ast.ImportFrom)) and _is_project(node):
                text = lines[node.lineno - 1:node.end_lineno or node.lineno]
                reasons = [line.split(MARK, 1)[1].strip() for line in text if MARK in line]
                if not any(reasons):
                    found.add(node.lineno)
    return sorted(found)


def _modules() -> list[Path]:
    return [path for top in SOURCES for path in sorted((ROOT / top).rglob("*.py"))]


def test_the_checker_finds_an_unexplained_import_and_accepts_a_reason():
    source = (
        "from domepilot.engine import scene\n"            # module level: fine
        "if TYPE_CHECKING:\n"
        "    from domepilot.console.runner import ShowRunner\n"   # not in a function: fine
        "def f():\n"
        "    import json\n"                                # not ours: fine
        "    from domepilot.engine.render import Renderer\n"   # line 6: no reason
        "    from domepilot.devices import (  # here: cycle with devices.stream\n"
        "        CommandStream,\n"
        "    )\n"
        "    from . import sibling  # here:\n"            # line 10: an empty reason is none
        "    def g():\n"
        "        import domepilot.shows  # here: shows only for the demo\n"
        "        from domepilot import limits  # why not\n"   # line 13
        "    return g\n"
    )
    assert unexplained_imports(source) == [6, 10, 13]


def test_the_to_do_list_names_real_files():
    missing = [name for name in sorted(ENGINE_TO_DO) if not (ROOT / name).is_file()]
    assert not missing, f"ENGINE_TO_DO names files that do not exist: {missing}"


@pytest.mark.parametrize("top", SOURCES)
def test_function_level_project_imports_say_why(top):
    offenders = []
    for path in _modules():
        name = path.relative_to(ROOT).as_posix()
        if not name.startswith(f"{top}/") or name in ENGINE_TO_DO:
            continue
        for line in unexplained_imports(path.read_text(encoding="utf-8")):
            offenders.append(f"{name}:{line}")
    assert not offenders, (
        "function-level imports of domepilot modules with no '# here: reason' (move them to the top "
        "of the module, or say on the line which cycle or heavy import they avoid):\n" + "\n".join(offenders))


def test_the_to_do_list_only_shrinks():
    done = [name for name in sorted(ENGINE_TO_DO)
            if (ROOT / name).is_file() and not unexplained_imports((ROOT / name).read_text(encoding="utf-8"))]
    assert not done, f"no unexplained function-level imports left in {done}: remove them from ENGINE_TO_DO"
