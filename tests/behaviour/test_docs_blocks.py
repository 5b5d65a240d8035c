"""Every code block of README.md and docs/*.md runs as pasted, from an empty folder.

Each block is written to a file of its own and run by a fresh interpreter whose working folder is
an empty temporary one: a ``>>>`` block as a doctest (``python -m doctest``), any other Python block
as a script. A block that cannot run so (shell commands, or code that needs the reader's own data)
carries a visible marker on the line before its fence, ``<!-- not run: the reason -->``; a block
that is neither Python nor marked fails the test, so a new block is run or says why not. Nothing
may be written outside the temporary folder: the checkout's files are the same before and after.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from tests.support.render import require_gl

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^```(\w*)\s*$")
MARKER = re.compile(r"^<!-- not run: (\S.*?) -->$")
#: Folders of the checkout a block could not write to by accident without it showing elsewhere.
_UNWATCHED = {".git", ".venv", "build", ".mypy_cache", ".ruff_cache", ".pytest_cache", "__pycache__",
              ".hypothesis", ".import_linter_cache"}


def blocks(path: Path) -> list[dict]:
    """The fenced blocks of a markdown file: language, first line number, code, and the marker's reason."""
    found, lines, i = [], path.read_text(encoding="utf-8").splitlines(), 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        before = next((ln.strip() for ln in reversed(lines[:i]) if ln.strip()), "")
        marker = MARKER.match(before)
        end = next(j for j in range(i + 1, len(lines)) if lines[j].startswith("```"))
        found.append({"file": path.name, "line": i + 1, "lang": m.group(1), "code": "\n".join(lines[i + 1:end]) + "\n",
                      "not_run": marker.group(1) if marker else None})
        i = end + 1
    return found


ALL = [b for doc in DOCS for b in blocks(doc)]


def _snapshot(root: Path) -> dict[str, tuple[int, int]]:
    """Size and modification time of every file of the checkout outside its caches and build folders."""
    snap = {}
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [d for d in dirnames if d not in _UNWATCHED and not d.endswith(".egg-info")]
        for name in filenames:
            st = os.stat(os.path.join(dirpath, name))
            snap[os.path.join(dirpath, name)] = (st.st_size, st.st_mtime_ns)
    return snap


def test_the_blocks_are_found_and_every_one_runs_or_says_why_not():
    assert [d.name for d in DOCS][0] == "README.md"
    runnable = [b for b in ALL if b["not_run"] is None]
    assert len(runnable) >= 3, runnable  # the Ten lines, the one call, the drop-in
    assert any(">>>" in b["code"] for b in runnable) and any(">>>" not in b["code"] for b in runnable)
    for b in ALL:
        assert b["not_run"] is not None or b["lang"] == "python", (
            f"{b['file']}:{b['line']}: a ```{b['lang']} block that is not run needs <!-- not run: why --> before it")
    shell = [b for b in ALL if b["lang"] in ("sh", "bash", "shell", "console")]
    assert shell and all(b["not_run"] for b in shell)


def test_blocks_parse_from_the_markdown(tmp_path):
    doc = tmp_path / "x.md"
    doc.write_text("text\n\n<!-- not run: needs your data -->\n```python\nload()\n```\n\n```sh\nls\n```\n"
                   "<!-- not run: not before this one -->\ntext\n\n```python\n>>> 1 + 1\n2\n```\n")
    got = [(b["line"], b["lang"], b["code"], b["not_run"]) for b in blocks(doc)]
    assert got == [(4, "python", "load()\n", "needs your data"), (8, "sh", "ls\n", None),
                   (14, "python", ">>> 1 + 1\n2\n", None)]


@pytest.mark.parametrize("block", [b for b in ALL if b["not_run"] is None],
                         ids=lambda b: f"{b['file']}:{b['line']}")
def test_block_runs_as_pasted_from_an_empty_folder(block, tmp_path):
    if "pyvista" in block["code"] or "lightmodel" in block["code"]:
        require_gl()
    code_dir, work = tmp_path / "code", tmp_path / "work"
    code_dir.mkdir()
    work.mkdir()
    doctest = ">>>" in block["code"]
    source = code_dir / ("block.txt" if doctest else "block.py")
    source.write_text(block["code"], encoding="utf-8")
    cmd = [sys.executable, "-m", "doctest", str(source)] if doctest else [sys.executable, str(source)]
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTEST")}
    env["PYTHONPATH"] = ""  # the installed package, not the checkout on the path
    before = _snapshot(ROOT)
    proc = subprocess.run(cmd, cwd=work, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, f"{block['file']}:{block['line']}\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    after = _snapshot(ROOT)
    assert before == after, sorted(set(before.items()) ^ set(after.items()))[:10]
    if "screenshot(" in block["code"]:
        names = re.findall(r"screenshot\(\"([^\"]+)\"", block["code"])
        assert names and all((work / n).is_file() and (work / n).stat().st_size > 1000 for n in names), (
            names, sorted(p.name for p in work.iterdir()))


def test_the_ten_lines_are_docs_example_py_but_for_where_the_image_goes():
    ten = next(b for b in ALL if b["file"] == "README.md" and 'screenshot("example.png")' in b["code"])
    script = (ROOT / "docs" / "example.py").read_text(encoding="utf-8")
    body = [ln for ln in script.splitlines() if ln and not ln.startswith("from pathlib")]
    readme = [ln for ln in ten["code"].splitlines() if ln]
    assert body[:-1] == readme[:-1]
    assert readme[-1] == 'pl.screenshot("example.png")' and '"images" / "example.png"' in body[-1]
