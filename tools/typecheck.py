"""Type-check the installed namespace with mypy: devices and engine strict and clean, console clean.

mypy names modules after folders, and the checkout's folders (engine/, console/, ...) install as
``domepilot.engine`` etc.; so the check runs on a temporary tree of links that has the installed
layout. ``devices`` and ``engine`` must have no errors under ``--strict``, ``console`` none under
mypy's defaults.

Run: ``./dev lint`` (ruff, then this) or ``.venv/bin/python tools/typecheck.py``.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMMON = ["--ignore-missing-imports", "--no-error-summary", "--show-error-codes", "--no-incremental"]
# Package, and whether it is checked with --strict.
PACKAGES = (("devices", True), ("engine", True), ("console", False))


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


def main() -> int:
    status = 0
    with tempfile.TemporaryDirectory() as tmp:
        cwd = _tree(Path(tmp))
        for package, strict in PACKAGES:
            errors = _mypy(cwd, package, strict=strict)
            print(f"mypy{' --strict' if strict else ''} domepilot.{package}: {len(errors)} errors (must be 0)")
            if errors:
                print("\n".join(errors))
                status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
