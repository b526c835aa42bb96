"""Type-check the installed namespace with mypy: devices strict and clean, engine strict, console clean.

mypy names modules after folders, and the checkout's folders (engine/, console/, ...) install as
``domepilot.engine`` etc.; so the check runs on a temporary tree of links that has the installed
layout. ``devices`` must be clean under ``--strict``. ``engine`` is checked with ``--strict``: the
parts named in ``engine_clean`` of tools/mypy-baseline.toml must have no errors, the rest is held to
the ``engine`` count there. ``console`` must be clean under mypy's defaults. More errors than a
count fail, fewer ask for the count to be lowered (the counts only go down).

Run: ``./dev typecheck`` (or ``.venv/bin/python tools/typecheck.py``).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE = ROOT / "tools" / "mypy-baseline.toml"
COMMON = ["--ignore-missing-imports", "--no-error-summary", "--show-error-codes", "--no-incremental"]


def _tree(tmp: Path) -> Path:
    pkg = tmp / "domepilot"
    pkg.mkdir()
    for f in (ROOT / "domepilot").iterdir():
        if f.is_file():
            shutil.copy2(f, pkg / f.name)
    for name in ("engine", "console", "devices", "shows"):
        (pkg / name).symlink_to(ROOT / name, target_is_directory=True)
    return tmp


def _mypy(cwd: Path, package: str, strict: bool) -> list[str]:
    argv = [sys.executable, "-m", "mypy", *COMMON, *(["--strict"] if strict else []), "-p", f"domepilot.{package}"]
    out = subprocess.run(argv, cwd=cwd, capture_output=True, text=True).stdout
    # Only the errors in the package itself: mypy also reports modules it followed into.
    own = re.compile(rf"^domepilot/{package}/.*: error:")
    return [line for line in out.splitlines() if own.match(line)]


def _in_clean_part(line: str, clean: list[str]) -> bool:
    """Whether an error line lies in one of the engine parts (``path``, ``dome.py``) that must be clean."""
    where = line.removeprefix("domepilot/engine/").split(":", 1)[0]
    return any(where == part or where.startswith(part.rstrip("/") + "/") for part in clean)


def _against(name: str, errors: list[str], allowed: int) -> int:
    print(f"mypy {name}: {len(errors)} errors (baseline {allowed})")
    if len(errors) > allowed:
        print("\n".join(errors))
        print(f"{name} has new type errors: fix them (the baseline only goes down)")
        return 1
    if len(errors) < allowed:
        print(f"  fewer than the baseline: lower it in {BASELINE.relative_to(ROOT)}")
    return 0


def main() -> int:
    baseline = tomllib.loads(BASELINE.read_text(encoding="utf-8"))
    status = 0
    with tempfile.TemporaryDirectory() as tmp:
        cwd = _tree(Path(tmp))
        for package, strict in (("devices", True), ("console", False)):
            errors = _mypy(cwd, package, strict=strict)
            print(f"mypy{' --strict' if strict else ''} domepilot.{package}: {len(errors)} errors (must be 0)")
            if errors:
                print("\n".join(errors))
                status = 1
        clean = [str(part) for part in baseline.get("engine_clean", [])]
        engine = _mypy(cwd, "engine", strict=True)
        in_clean = [line for line in engine if _in_clean_part(line, clean)]
        print(f"mypy --strict domepilot.engine ({', '.join(clean) or 'no part yet'}): {len(in_clean)} errors (must be 0)")
        if in_clean:
            print("\n".join(in_clean))
            status = 1
        rest = [line for line in engine if not _in_clean_part(line, clean)]
        status |= _against("--strict domepilot.engine (the rest)", rest, int(baseline["engine"]))
    return status


if __name__ == "__main__":
    sys.exit(main())
