"""Where gallery scenes come from: the bundled scene scripts, the user's scripts, scene files and meshes.

A scene *source* is a file:

* a scene script (``*.py``): its module docstring is the title (first line)
  and what it shows (the rest); it defines ``build(scene)``. The bundled
  ones ship inside the package (``lightmodel.tools.gallery.scenes``) and are
  found through :mod:`importlib.resources`;
* a scene file (``*.toml``, the ``lightmodel render`` format);
* any mesh file :func:`pyvista.read` opens.

Scripts are compiled from their text and run in a fresh module, so loading
one writes nothing (no ``__pycache__``) beside it, in the installed package
or elsewhere.

Defines
-------
Source
    A loaded source: its name, title, description, ``build(scene)``, the
    text shown on its source page and a hash of its bytes.
load_source
    The :class:`Source` of a file.
bundled_scenes
    The bundled scene scripts, sorted by name.
select
    Scene files chosen by name, part of a name or path.
SourceError
    A source that cannot be used (one line).

Examples
--------
>>> names = [p.name for p in bundled_scenes()]
>>> names[0]
'01_gouraud_vs_phong.py'
>>> [p.stem for p in select(bundled_scenes(), ["04"])]
['04_normal_transforms']
"""

from __future__ import annotations

import ast
import dataclasses
import hashlib
import sys
import types
from collections.abc import Callable, Sequence
from importlib.resources import files
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:

    from .scene import Scene

__all__ = ["Source", "load_source", "bundled_scenes", "select", "source_name", "docstring_of", "doc_parts",
           "check_source", "SourceError", "SCENES_PACKAGE", "SCRIPT_SUFFIX", "SCENE_FILE_SUFFIX"]

#: The package that holds the bundled scene scripts (the project's ``gallery/`` folder).
SCENES_PACKAGE = "lightmodel.tools.gallery.scenes"
SCRIPT_SUFFIX = ".py"
SCENE_FILE_SUFFIX = ".toml"
#: What a source is called in messages, by its suffix (any other: a mesh file).
_KINDS = {SCRIPT_SUFFIX: "scene script", SCENE_FILE_SUFFIX: "scene file"}


@dataclasses.dataclass(frozen=True)
class Source:
    """One scene's source, loaded."""

    path: Path
    name: str
    title: str
    description: str
    build: Callable[[Scene], None]
    text: str
    digest: str


class SourceError(ValueError):
    """A scene source that cannot be used: the reason, in one line."""


def source_name(path: Path) -> str:
    """The scene's name (its folder under ``scenes/``): a script's stem; ``stem-suffix`` for other files."""
    return path.stem if path.suffix == SCRIPT_SUFFIX else f"{path.stem}-{path.suffix.lstrip('.').lower()}"


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()[:16]


def doc_parts(doc: str | None) -> tuple[str, str]:
    """A docstring's first line (the title, without a final full stop) and the rest."""
    doc = (doc or "").strip()
    if not doc:
        return "", ""
    title, _, rest = doc.partition("\n")
    return title.strip().rstrip("."), rest.strip()


def docstring_of(path: Path) -> str:
    """The module docstring of a script, read without running it ('' when it has none or does not parse)."""
    if path.suffix != SCRIPT_SUFFIX:
        return ""
    try:
        return ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
    except SyntaxError:
        return ""


def _run_script(path: Path) -> types.ModuleType:
    """Run a scene script as a fresh module (compiled from its text: no bytecode file is written)."""
    name = f"lightmodel_gallery_scene_{path.stem}"
    module = types.ModuleType(name)
    module.__file__ = str(path)
    sys.modules[name] = module  # dataclasses and pickling look a module up by name
    code = compile(path.read_text(encoding="utf-8"), str(path), "exec", dont_inherit=True)
    exec(code, module.__dict__)
    return module


def load_source(path: Path) -> Source:
    """Load a scene source; a script runs here (its errors propagate), a scene file or mesh is read by its build."""
    path = Path(path).resolve()
    name = source_name(path)
    if path.suffix == SCRIPT_SUFFIX:
        mod = _run_script(path)
        title, desc = doc_parts(mod.__doc__)
        build = getattr(mod, "build", None)
        if not callable(build):
            raise AttributeError(f"{path.name} defines no build(scene) function")
        return Source(path, name, title or name, desc, build, path.read_text(encoding="utf-8"), digest(path))
    from .userscene import describe_file, user_scene_builder

    title, desc, text = describe_file(path)
    return Source(path, name, title, desc, user_scene_builder(path), text, digest(path))


def check_source(token: str) -> Path:
    """The resolved path of a source named on the command line; SourceError when it is not a regular file it
    can read (:func:`lightmodel.scenefile.file_problem`'s words: a folder, a named pipe, a device named as what
    it is), or when its name makes no scene folder.

    What a mesh file holds (its extension, the vertices it declares) is checked when its scene is rendered,
    by :func:`read_mesh`, so that the page says what is wrong with it.
    """
    from ...scenefile import file_problem

    p = Path(token)
    problem = file_problem(p, _KINDS.get(p.suffix.lower(), "mesh file"))
    if problem:
        raise SourceError(problem)
    name = source_name(p)
    if name in (".", "..") or any(c in name for c in "\x00\n\r"):
        raise SourceError(f"{token}: its scene name {name!r} cannot be a folder name in the gallery; rename the file")
    return p.resolve()


def bundled_scenes() -> list[Path]:
    """The bundled scene scripts (not starting with an underscore), sorted by name."""
    root = files(SCENES_PACKAGE)
    if not isinstance(root, Path):  # a zipped install: the scripts must run from files
        raise RuntimeError(f"the bundled gallery scenes are not files on disk ({root!r}); install lightmodel unzipped")
    return discover(root)


def discover(directory: Path) -> list[Path]:
    """Scene scripts in a folder: ``*.py`` not starting with an underscore, sorted by name."""
    return sorted(p for p in Path(directory).glob(f"*{SCRIPT_SUFFIX}") if not p.name.startswith("_"))


def select(scripts: Sequence[Path], only: Sequence[str] | None) -> list[Path]:
    """The scripts named (a name, part of a name, or a path; comma-separated), in order, without repeats.

    Raises :class:`SourceError` listing the scenes when a name matches none.
    """
    if not only:
        return list(scripts)
    chosen: list[Path] = []
    for token in only:
        for t in token.split(","):
            t = t.strip()
            if not t:
                continue
            p = Path(t)
            if p.suffix == SCRIPT_SUFFIX and p.exists():
                chosen.append(p.resolve())
                continue
            hits = [s for s in scripts if s.stem == t] or [s for s in scripts if t in s.stem]
            if not hits:
                names = ", ".join(s.stem for s in scripts)
                raise SourceError(f"no scene matches {t!r}; scenes are: {names}")
            chosen += hits
    return list(dict.fromkeys(chosen))
