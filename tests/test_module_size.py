"""No module of the package or of the pyvista plugin is over 900 lines.

Past a few hundred lines a module usually holds several jobs; at 900 it is split by job (as
``lightmodel.scenefile`` is: errors, values, meshes, mesh files, loading, rendering).
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = (ROOT / "lightmodel", ROOT / "plugins")
LIMIT = 900


def over_limit(folders: tuple[Path, ...], limit: int = LIMIT) -> tuple[int, dict[str, int]]:
    """(Python modules counted, {module: lines} of those over ``limit`` lines) under ``folders``."""
    sizes = {str(p.relative_to(f.parent)): len(p.read_text(encoding="utf-8").splitlines())
             for f in folders for p in sorted(f.rglob("*.py"))}
    return len(sizes), {p: n for p, n in sizes.items() if n > limit}


def test_no_module_is_over_900_lines():
    counted, over = over_limit(FOLDERS)
    assert counted > 60  # the package's and the plugin's modules were read, not an empty folder
    assert not over, f"modules over {LIMIT} lines (split them by job): {over}"


def test_a_module_over_the_limit_is_named(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "at_limit.py").write_text("x = 1\n" * LIMIT)
    (pkg / "sub" / "over.py").write_text("x = 1\n" * (LIMIT + 1))
    (pkg / "notes.txt").write_text("x\n" * 5000)  # not a module
    assert over_limit((pkg,)) == (2, {str(Path("pkg", "sub", "over.py")): LIMIT + 1})
