"""A fuzzer for ``lightmodel render``: mutated scene files and mesh files, and what became of each.

Run a campaign::

    python -m tests.support.fuzz_scenes N SEED [--workers W] [--keep DIR] [--json FILE] [--cover K]
    python -m tests.support.fuzz_scenes --replay FILE.json     # the failures of an earlier run, again
    python -m tests.support.fuzz_scenes --cases FILE.json      # these cases ([{file, seed, mutation, ...}])

``--cover K`` renders, of the N files, only those that bring a kind of mutation,
a seed, a mesh file's damage or format seen fewer than K times so far: with
``2000 SEED --cover 2``, some 65 files that cover every kind twice (the CI sample,
``tests/behaviour/test_fuzz_scenes.py``).

It mutates the bundled scenes (``scenes/*.toml``) and three scenes that read
mesh files (a good one, broken ones, one with NaN points), structure and text:

* structure (on the parsed document, written back as TOML): a key deleted;
  a value replaced by another type, NaN, ±inf, a huge or tiny or negative or
  zero number, a unicode or very long string, a huge array, a deep nesting;
  an unknown key; a list one element short or long; a table duplicated many
  times; a mesh option of the example's signature set to an odd value; the
  mesh path pointed at a broken mesh file;
* text: invalid UTF-8, a NUL, a byte flipped, the file cut short, a line
  deleted or repeated, brackets nested thousands deep;
* mesh files (.vtp, .vtk, .stl, .ply, .obj): cut short, bytes flipped, counts
  in the header made huge, numbers made NaN, garbage.

Each file is rendered by ``lightmodel.cli.main`` in a child forked from a
process that has imported everything and rendered nothing (a process that has
rendered cannot fork safely: Mesa's threads stay behind), ``W`` children at a
time (default: one per core), each with 20 s of wall time. Outcomes:

``image``
    exit 0, a PNG with more than one colour (or of one colour, where the
    mesh shows once the background is made magenta: a mesh lit to the
    background's colour, e.g. white on white), nothing on stdout and stderr
    but one-line warnings and notes and the line naming the image;
``error``
    exit 2 and one line of at most ``lightmodel.scenefile.MAX_MESSAGE`` (300) characters naming the file;
``blank``, ``traceback``, ``multi-line``, ``long-line``, ``unnamed``, ``exit-N``, ``hang``, ``signal-N``
    everything else: failures of the contract.

The report counts files by outcome and by mutation, how many error messages
name the mutated key, and lists the failures (with ``--keep``, the files are
kept for replay: ``lightmodel render FILE out.png``).
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import os
import random
import signal
import sys
import tempfile
import time
import tomllib
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"
#: A child is a hang once it has used this much CPU time, or run WALL_FACTOR times as long on the
#: clock (a deadlock uses no CPU). CPU time, not the clock, so a loaded machine is not a hang.
HANG_SECONDS = 20.0
WALL_FACTOR = 6.0
_TICKS = os.sysconf("SC_CLK_TCK")


def _cpu_seconds(pid: int) -> float:
    """User + system CPU time of a running child (0 when it is already gone)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / _TICKS


def _hung(pid: int, wall: float, cpu_seconds=_cpu_seconds) -> bool:
    """Whether child ``pid``, ``wall`` seconds after it started, is a hang (``cpu_seconds`` reads its CPU time)."""
    return wall > HANG_SECONDS and (cpu_seconds(pid) > HANG_SECONDS or wall > WALL_FACTOR * HANG_SECONDS)
BAD_OUTCOMES = ("blank", "traceback", "multi-line", "long-line", "unnamed", "hang")


# --------------------------------------------------------------------------- TOML writing
def _key(k: str) -> str:
    if k and all(c.isascii() and (c.isalnum() or c in "-_") for c in k):
        return k
    return json.dumps(k, ensure_ascii=False)


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False).replace("\\/", "/")
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + "}"
    if hasattr(v, "isoformat"):
        return v.isoformat()
    raise TypeError(type(v))


def dumps(doc: dict) -> str:
    """A TOML document for ``doc`` (top-level values, then tables, then arrays of tables)."""
    lines = []
    tables, arrays = [], []
    for k, v in doc.items():
        if isinstance(v, dict):
            tables.append((k, v))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            arrays.append((k, v))
        else:
            lines.append(f"{_key(k)} = {_value(v)}")
    for k, v in tables:
        lines += ["", f"[{_key(k)}]"] + [f"{_key(a)} = {_value(b)}" for a, b in v.items()]
    for k, items in arrays:
        for item in items:
            lines += ["", f"[[{_key(k)}]]"] + [f"{_key(a)} = {_value(b)}" for a, b in item.items()]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- seeds
def _mesh_files(folder: Path) -> dict[str, Path]:
    """A small good mesh in five formats, and one with NaN points."""
    import numpy as np
    import pyvista as pv

    ball = pv.Sphere(theta_resolution=12, phi_resolution=12)
    out = {}
    for ext in MESH_FORMATS:
        p = folder / f"good{ext}"
        if ext in (".vtk", ".ply", ".stl"):
            ball.save(p, binary=ext == ".stl")
        else:
            ball.save(p)
        out[ext] = p
    nan = ball.copy()
    pts = np.asarray(nan.points).copy()
    pts[::7] = np.nan
    nan.points = pts
    nan.save(folder / "nan_points.vtp")
    out["nan"] = folder / "nan_points.vtp"
    return out


def seeds(folder: Path) -> list[tuple[str, dict]]:
    """The documents mutated: the bundled scenes and three mesh-file scenes (small windows, fast)."""
    docs = []
    for p in sorted(SCENES.glob("*.toml")):
        doc = tomllib.loads(p.read_text())
        doc["window_size"] = [160, 120]
        docs.append((p.stem, doc))
    files = _mesh_files(folder)
    for ext in (".vtp", ".stl", ".ply"):
        docs.append((f"file{ext}", {
            "shading": "gouraud", "backend": "numpy", "window_size": [120, 96],
            "mesh": {"path": files[ext].name, "smooth_shading": True},
            "material": {"ambient": 0.1, "diffuse": 0.7, "specular": 0.3, "shininess": 20},
            "lights": [{"type": "point", "position": [2, -2, 3]}],
            "camera": {"position": [0, -3, 1], "focal_point": [0, 0, 0], "view_up": [0, 0, 1]},
        }))
    return docs


# --------------------------------------------------------------------------- mutations
ODD_VALUES = [
    float("nan"), float("inf"), float("-inf"), 1e308, -1e308, 1e300, 1e-300, -1.0, 0, 0.0, -0.0, 2 ** 63 - 1,
    -(2 ** 63), 65536, 10 ** 6, 3.5, True, False, "", "日本語", "\u202etxt", "🎨", "a" * 100_000, "x\ny",
    [], [0], [1, 2], [1, 2, 3, 4], [float("nan")] * 3, [1e308] * 3, ["a", "b", "c"], list(range(200_000)),
    {}, {"a": 1}, [[1, 2, 3]], "1979-05-27T07:32:00Z",
]


#: The structural mutations (repeated: drawn more often) and the tables a "table" mutation replaces.
STRUCTURE_KINDS = ["delete", "replace", "replace", "replace", "unknown", "length", "duplicate", "option", "mesh",
                   "table"]
TABLES = ["mesh", "material", "camera", "lights"]
#: The textual mutations.
TEXT_KINDS = ["utf8", "nul", "flip", "cut", "delete-line", "repeat-line", "deep", "deep-table", "bom", "crlf"]
#: The damage done to a good mesh file ("count" twice as often), and the broken files made as they are.
MESH_DAMAGE = ["cut", "flip", "count", "nan", "count"]
MESH_FORMATS = (".vtp", ".vtk", ".stl", ".ply", ".obj")
FIXED_BAD_MESHES = {"nan_points.vtp": "nan points", "empty.stl": "empty", "garbage.ply": "garbage",
                    "not_a_mesh.vtk": "not a mesh"}
#: The label of each structural mutation (as ``mutate_structure`` returns it; "option" and "table" labels name
#: the example and the table, "A + B" is two mutations).
STRUCTURE_LABELS = ["delete", "replace", "unknown key", "list length", "lights duplicated", "mesh example options",
                    "mesh path -> broken mesh file"] + [f"table {t} -> value" for t in TABLES]


def _deep(depth: int):
    v = [1]
    for _ in range(depth):
        v = [v]
    return v


def _paths(doc, prefix=()):
    """Every (path, value) in the document; a path is a tuple of keys and list indexes."""
    out = []
    for k, v in (doc.items() if isinstance(doc, dict) else enumerate(doc)):
        p = prefix + (k,)
        out.append((p, v))
        if isinstance(v, (dict, list)) and len(p) < 4 and not (isinstance(v, list) and len(v) > 10):
            out += _paths(v, p)
    return out


def _get(doc, path):
    for k in path[:-1]:
        doc = doc[k]
    return doc


def _named(path) -> tuple[str | None, str | None]:
    """The (table, key) a message should name for a mutation at ``path``."""
    keys = [k for k in path if isinstance(k, str)]
    if not keys:
        return None, None
    if len(keys) == 1:
        return None, keys[0]
    if keys[0] == "mesh" and keys[1] == "options":
        return "mesh", "options"
    return keys[0], keys[1]


def _odd(rng: random.Random):
    r = rng.random()
    if r < 0.05:
        return _deep(rng.choice([30, 200]))
    if r < 0.10:
        return rng.uniform(-1e6, 1e6)
    return copy.deepcopy(rng.choice(ODD_VALUES))


def mutate_structure(rng: random.Random, doc: dict, bad_meshes: list[str]) -> tuple[dict, str, tuple]:
    """One structural mutation: (new document, what was done, the (table, key) it touched)."""
    doc = copy.deepcopy(doc)
    paths = _paths(doc)
    old_mesh = doc.get("mesh") if isinstance(doc.get("mesh"), dict) else {}
    kind = rng.choice(STRUCTURE_KINDS)
    if kind == "mesh" and bad_meshes:
        doc["mesh"] = {"path": rng.choice(bad_meshes), **{k: v for k, v in old_mesh.items()
                                                         if k not in ("example", "path", "options")}}
        return doc, "mesh path -> broken mesh file", ("mesh", "path")
    if kind == "option":
        from lightmodel.scenefile import EXAMPLES, example_keywords

        name = rng.choice(sorted(EXAMPLES))
        keywords = example_keywords(name)
        mesh = {k: v for k, v in old_mesh.items() if k not in ("path", "options")}
        mesh["example"] = name
        if keywords and rng.random() < 0.9:
            key = rng.choice(sorted(keywords))
            mesh["options"] = {key: _odd(rng) if rng.random() < 0.7 else rng.choice([0, 1, 3, 4096, 5000, 70000])}
        elif rng.random() < 0.5:
            mesh["options"] = {rng.choice(["radius", "resolution", "bogus"]): 1}
        doc["mesh"] = mesh
        return doc, f"mesh example {name} options", ("mesh", "options" if "options" in mesh else "example")
    if kind == "table":
        table = rng.choice(TABLES)
        doc[table] = _odd(rng)
        return doc, f"table {table} -> value", (None, table)
    if kind == "duplicate" and isinstance(doc.get("lights"), list) and doc["lights"]:
        doc["lights"] = doc["lights"] * rng.choice([2, 20, 300])
        return doc, "lights duplicated", (None, "lights")
    if kind == "unknown":
        targets = [doc] + [v for v in doc.values() if isinstance(v, dict)]
        target = rng.choice(targets)
        key = rng.choice(["colour", "posiiton", "ζ", "x" * 300, "", "type "])
        target[key] = 1
        table = next((k for k, v in doc.items() if v is target), None)
        return doc, "unknown key", (table, key)
    path, value = rng.choice(paths)
    parent = _get(doc, path)
    if kind == "delete":
        del parent[path[-1]]
        return doc, "delete", _named(path)
    if kind == "length" and isinstance(value, list) and value and not isinstance(value[0], dict):
        parent[path[-1]] = value[:-1] if rng.random() < 0.5 else value + [value[-1]]
        return doc, "list length", _named(path)
    parent[path[-1]] = _odd(rng)
    return doc, "replace", _named(path)


def mutate_text(rng: random.Random, text: str) -> tuple[bytes, str]:
    """One textual mutation of a scene file's text."""
    data = text.encode()
    lines = text.splitlines(keepends=True)
    kind = rng.choice(TEXT_KINDS)
    at = rng.randrange(len(data) + 1)
    if kind == "utf8":
        bad = rng.choice([b"\xff", b"\xc3\x28", b"\xed\xa0\x80", b"\xf8\x88\x80\x80\x80"])
        return data[:at] + bad + data[at:], kind
    if kind == "nul":
        return data[:at] + b"\x00" + data[at:], kind
    if kind == "flip" and data:
        i = rng.randrange(len(data))
        return data[:i] + bytes([data[i] ^ (1 << rng.randrange(8))]) + data[i + 1:], kind
    if kind == "cut":
        return data[:at], kind
    if kind in ("delete-line", "repeat-line") and lines:
        i = rng.randrange(len(lines))
        new = lines[:i] + lines[i + 1:] if kind == "delete-line" else lines[:i + 1] + lines[i:]
        return "".join(new).encode(), kind
    if kind == "deep":
        n = rng.choice([100, 1000, 5000, 50000])
        return (text + "\ndeep = " + "[" * n + "]" * n + "\n").encode(), kind
    if kind == "deep-table":
        n = rng.choice([100, 3000])
        return (text + "\n[camera]\nzoom = " + "{a = " * n + "1" + "}" * n + "\n").encode(), kind
    if kind == "bom":
        return b"\xef\xbb\xbf" + data, kind
    return text.replace("\n", "\r\n").encode(), kind


def bad_mesh_files(rng: random.Random, folder: Path, count: int) -> list[str]:
    """Broken mesh files made from the good ones (names relative to ``folder``)."""
    goods = sorted(p for p in folder.glob("good.*"))
    names = ["nan_points.vtp"]
    (folder / "empty.stl").write_bytes(b"")
    (folder / "garbage.ply").write_bytes(bytes(rng.randrange(256) for _ in range(500)))
    (folder / "not_a_mesh.vtk").write_text("# vtk DataFile Version 3.0\nhello\nASCII\nDATASET NONSENSE\n")
    names += ["empty.stl", "garbage.ply", "not_a_mesh.vtk"]
    for i in range(count):
        src = rng.choice(goods)
        data = src.read_bytes()
        how = rng.choice(MESH_DAMAGE)
        if how == "cut":
            data = data[: rng.randrange(max(1, len(data)))]
        elif how == "flip":
            data = bytearray(data)
            for _ in range(rng.choice([1, 10, 100])):
                j = rng.randrange(len(data))
                data[j] ^= 1 << rng.randrange(8)
            data = bytes(data)
        elif how == "count":
            import re

            data = re.sub(rb"(POINTS|element vertex|element face|POLYGONS|NumberOfPoints=\")\s*(\d+)",
                          lambda m: m.group(1) + b" " + rng.choice([b"0", b"999999999", b"2147483647", b"-5",
                                                                    b"18446744073709551615"]),
                          data, count=1)
        else:
            import re

            data = re.sub(rb"-?\d+\.\d+", lambda m: rng.choice([b"nan", b"1e400", b"-inf", m.group(0)]), data,
                          count=50)
        name = f"bad{i}_{how}{src.suffix}"  # the damage in the name: the CI sample covers each kind
        (folder / name).write_bytes(data)
        names.append(name)
    return names


def make_cases(n: int, seed: int, folder: Path) -> list[dict]:
    """``n`` mutated scene files in ``folder``: [{file, mutation, table, key}]."""
    rng = random.Random(seed)
    base = seeds(folder)
    bad = bad_mesh_files(rng, folder, 40)
    cases = []
    for i in range(n):
        name, doc = rng.choice(base)
        path = folder / f"case{i:05d}_{name}.toml"
        mutant = None
        if rng.random() < 0.7:
            mutant, what, (table, key) = mutate_structure(rng, doc, bad)
            if rng.random() < 0.15:  # now and then two mutations
                try:
                    mutant, what2, _ = mutate_structure(rng, mutant, bad)
                    what, table, key = f"{what} + {what2}", None, None
                except (TypeError, AttributeError, KeyError, IndexError, ValueError):
                    pass  # the first mutation left nothing the second can work on
            try:
                path.write_text(dumps(mutant), encoding="utf-8")
            except (TypeError, RecursionError):
                path.write_text(dumps(doc), encoding="utf-8")
                what, table, key = "none (unwritable mutation)", None, None
        else:
            data, what = mutate_text(rng, dumps(doc))
            table = key = None
            path.write_bytes(data)
        case = {"file": str(path), "seed": name, "mutation": what, "table": table, "key": key}
        mesh = mutant.get("mesh") if what != "none (unwritable mutation)" and isinstance(mutant, dict) else None
        if isinstance(mesh, dict) and mesh.get("path") in bad:
            case["mesh_file"] = mesh["path"]
        cases.append(case)
    return cases


# --------------------------------------------------------------------------- a sample covering every kind
def features(case: dict) -> set[str]:
    """What a case exercises: its seed document, its kind of mutation, the damage and format of a broken mesh file."""
    what = case["mutation"]
    if " + " in what:
        kind = "two mutations"
    elif what.startswith("mesh example ") and what.endswith(" options"):
        kind = "mesh example options"
    else:
        kind = what
    out = {f"seed {case['seed']}", f"mutation {kind}"}
    mesh = case.get("mesh_file")
    if mesh:
        damage = FIXED_BAD_MESHES.get(mesh) or mesh.split("_", 1)[1].rsplit(".", 1)[0]
        out |= {f"mesh damage {damage}", f"mesh format {Path(mesh).suffix}"}
    return out


def all_features() -> set[str]:
    """Every feature a sample must cover (a "none (unwritable mutation)" case is not sought)."""
    out = {f"seed {p.stem}" for p in SCENES.glob("*.toml")} | {f"seed file{ext}" for ext in (".vtp", ".stl", ".ply")}
    out |= {f"mutation {m}" for m in STRUCTURE_LABELS + TEXT_KINDS + ["two mutations"]}
    out |= {f"mesh damage {d}" for d in MESH_DAMAGE + list(FIXED_BAD_MESHES.values())}
    return out | {f"mesh format {ext}" for ext in MESH_FORMATS}


def covering(cases: list[dict], k: int) -> list[dict]:
    """The cases, in order, that each bring a feature seen fewer than ``k`` times so far (a greedy cover)."""
    seen: Counter = Counter()
    out = []
    for case in cases:
        f = features(case)
        if any(seen[x] < k for x in f):
            out.append(case)
            seen.update(f)
    return out


# --------------------------------------------------------------------------- running
def _child(case: dict, out_dir: Path) -> None:  # pragma: no cover - runs in the forked child
    from lightmodel import cli

    os.setpgid(0, 0)  # its own process group: a hang is killed with whatever it forked

    stem = Path(case["file"]).stem
    err = os.open(out_dir / f"{stem}.err", os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    os.dup2(err, 2)
    os.dup2(err, 1)
    sys.stderr = open(2, "w", closefd=False, encoding="utf-8", errors="backslashreplace")
    sys.stdout = open(1, "w", closefd=False, encoding="utf-8", errors="backslashreplace")
    code = 99
    try:
        code = cli.main(["render", case["file"], str(out_dir / f"{stem}.png")])
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 98
    except BaseException:  # noqa: BLE001 - a traceback on stderr, classified by the parent
        import traceback

        traceback.print_exc()
        code = 97
    finally:
        sys.stderr.flush()
        sys.stdout.flush()
        os._exit(code if isinstance(code, int) else 96)


def classify(case: dict, status, out_dir: Path, wall: float) -> dict:
    """The outcome of one file from its exit status, stderr and image."""
    from lightmodel.scenefile import MAX_MESSAGE

    stem = Path(case["file"]).stem
    err_path, png = out_dir / f"{stem}.err", out_dir / f"{stem}.png"
    err = err_path.read_bytes().decode("utf-8", "replace") if err_path.exists() else ""
    res = dict(case, wall=round(wall, 3), stderr=err[:400])
    if status == "hang":
        res["outcome"] = "hang"
        return res
    if os.WIFSIGNALED(status):
        res["outcome"] = f"signal-{signal.Signals(os.WTERMSIG(status)).name}"
        return res
    code = os.WEXITSTATUS(status)
    res["code"] = code
    lines = err.splitlines()
    if "Traceback" in err:
        res["outcome"] = "traceback"
    elif code == 0:
        if any(not ln.startswith(("lightmodel: warning: ", "lightmodel: note: ", "lightmodel: wrote "))
               or len(ln) > MAX_MESSAGE for ln in lines):
            res["outcome"] = "multi-line"
        elif not png.exists():
            res["outcome"] = "exit-0-no-image"
        else:
            import numpy as np
            from PIL import Image

            img = np.asarray(Image.open(png))[..., :3]
            res["outcome"] = "blank" if np.ptp(img.reshape(-1, 3), axis=0).max() == 0 else "image"
            if res["outcome"] == "blank" and _drawn_on_magenta(case, out_dir):
                res["outcome"] = "image"  # the mesh was drawn, in the background's colour (valid values)
                res["same_as_background"] = True
    elif code == 2:
        if len(lines) != 1:
            res["outcome"] = "multi-line"
        elif len(lines[0]) > MAX_MESSAGE:
            res["outcome"] = "long-line"
        elif not (lines[0].startswith(f"lightmodel: {case['file']}: ")
                  or lines[0].startswith("lightmodel: …") and f"{Path(case['file']).name}: " in lines[0]):
            res["outcome"] = "unnamed"
        else:
            res["outcome"] = "error"
            if case.get("key") is not None:
                key = case["key"]
                res["names_key"] = (key[:30] in lines[0]) if key else ("[" in lines[0] or "line " in lines[0])
    else:
        res["outcome"] = f"exit-{code}"
    if png.exists():
        png.unlink()
    return res


def _drawn_on_magenta(case: dict, out_dir: Path) -> bool:
    """Whether the mesh shows once the (valid) scene's background is magenta: a blank image only by colour."""
    doc = tomllib.loads(Path(case["file"]).read_bytes().decode("utf-8"))
    doc["background"] = "#ff00ff"
    probe = dict(case, file=str(out_dir / (Path(case["file"]).stem + "_magenta.toml")), key=None)
    Path(probe["file"]).write_text(dumps(doc), encoding="utf-8")
    mesh_path = doc.get("mesh", {}).get("path") if isinstance(doc.get("mesh"), dict) else None
    if isinstance(mesh_path, str) and not Path(mesh_path).is_absolute():  # relative to the scene's folder
        doc["mesh"]["path"] = str(Path(case["file"]).parent / mesh_path)
        Path(probe["file"]).write_text(dumps(doc), encoding="utf-8")
    pid = os.fork()
    if pid == 0:  # pragma: no cover
        try:
            _child(probe, out_dir)
        finally:
            os._exit(95)
    start = time.monotonic()
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
        if _hung(pid, time.monotonic() - start):
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            return False
        time.sleep(0.01)
    png = out_dir / (Path(probe["file"]).stem + ".png")
    if not (os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0 and png.exists()):
        return False
    import numpy as np
    from PIL import Image

    img = np.asarray(Image.open(png))[..., :3].reshape(-1, 3)
    png.unlink()
    return bool(np.any(np.any(img != (255, 0, 255), axis=1)))


def _compile_kernels() -> None:
    """Compile the NumPy backend's kernel in this process, before forking: the children inherit it.

    numba compiles a kernel on its first call in a process (some 7 s of CPU time), which every
    child that renders with ``backend = "numpy"`` would otherwise spend, on the clock of
    :func:`_hung`. Two points: one chunk, no threads (this process must stay safe to fork); the
    backend's signature (float32 points and normals, float32 results, both sides). A child that
    needs another signature compiles it itself.
    """
    import numpy as np

    import lightmodel as lm
    from lightmodel.kernel import to_bytes
    from lightmodel.model import shade_sides

    p = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]], np.float32)
    material = lm.Material(ambient=0.1, diffuse=0.7, specular=0.3, shininess=20)
    front, back = shade_sides(p, p, material, [lm.PointLight((2, -2, 3))], eye=(0, -3, 1), dtype=np.float32)
    to_bytes(front, back, np.zeros(front.shape, np.uint8))


def run(cases: list[dict], workers: int | None = None, out_dir: Path | None = None, progress=None) -> list[dict]:
    """Render every case in forked children, ``workers`` at a time; the classified results in order."""
    import PIL.Image  # noqa: F401
    import pyvista as pv
    import pyvista.plotting  # noqa: F401

    import lightmodel.backends.numpy  # noqa: F401 - imported before forking, so the children start warm
    import lightmodel.backends.shader  # noqa: F401
    import lightmodel.cli  # noqa: F401
    import lightmodel.convert  # noqa: F401
    import lightmodel.lighting  # noqa: F401
    import lightmodel.scenefile as sf

    pv.Color("tab:blue")

    sf.example_keywords("sphere")
    try:
        import matplotlib

        matplotlib.colormaps["viridis"]  # for [mesh] cmap
        from lightmodel.color import temperature_to_rgb

        temperature_to_rgb(3000)
    except ImportError:  # pragma: no cover
        pass
    _compile_kernels()
    workers = workers or os.cpu_count() or 1
    out_dir = Path(out_dir or tempfile.mkdtemp(prefix="fuzz-out-"))
    out_dir.mkdir(parents=True, exist_ok=True)
    results: list[dict | None] = [None] * len(cases)
    running: dict[int, tuple[int, float]] = {}
    todo = list(range(len(cases)))[::-1]
    while todo or running:
        while todo and len(running) < workers:
            i = todo.pop()
            pid = os.fork()
            if pid == 0:  # pragma: no cover
                try:
                    _child(cases[i], out_dir)
                finally:
                    os._exit(95)  # never back into the parent's loop
            running[pid] = (i, time.monotonic())
        time.sleep(0.005)
        for pid, (i, start) in list(running.items()):
            done, status = os.waitpid(pid, os.WNOHANG)
            wall = time.monotonic() - start
            if not done and _hung(pid, wall):
                try:
                    os.killpg(pid, signal.SIGKILL)
                except ProcessLookupError:
                    os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                done, status = pid, "hang"
            if done:
                del running[pid]
                results[i] = classify(cases[i], status, out_dir, wall)
                if progress:
                    progress(results[i])
    return results  # type: ignore[return-value]


def summary(results: list[dict]) -> dict:
    """Counts by outcome and mutation, and how many messages name the mutated key."""
    outcomes = Counter(r["outcome"] for r in results)
    by_mutation = Counter((r["mutation"].split(" + ")[0].split(" options")[0], r["outcome"]) for r in results)
    keyed = [r for r in results if r["outcome"] == "error" and "names_key" in r]
    return {
        "files": len(results),
        "outcomes": dict(outcomes.most_common()),
        "errors_with_a_mutated_key": len(keyed),
        "errors_naming_it": sum(r["names_key"] for r in keyed),
        "by_mutation": {f"{m} -> {o}": c for (m, o), c in sorted(by_mutation.items())},
        "images_the_background_colour": sum(bool(r.get("same_as_background")) for r in results),
        "slowest_s": max((r["wall"] for r in results), default=0.0),
        "failures": [r for r in results if r["outcome"] not in ("image", "error")],
    }


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m tests.support.fuzz_scenes", description=__doc__.split("\n\n")[0])
    p.add_argument("n", type=int, nargs="?", default=0, help="how many mutated files")
    p.add_argument("seed", type=int, nargs="?", default=0, help="the random seed (the same seed makes the same files)")
    p.add_argument("--replay", type=Path, help="re-run the failures of an earlier --json report (its kept files)")
    p.add_argument("--cases", type=Path, help="run the cases listed in this JSON file (as make_cases returns them)")
    p.add_argument("--workers", type=int, default=None, help="children at a time (default: one per core)")
    p.add_argument("--keep", type=Path, help="keep the files in this folder")
    p.add_argument("--json", type=Path, help="write the full results here")
    p.add_argument("--cover", type=int, metavar="K", help="of the N files, render only those that bring a kind of "
                   "mutation, seed, mesh damage or mesh format seen fewer than K times (the CI sample)")
    a = p.parse_args(argv)
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    folder = a.keep or Path(tempfile.mkdtemp(prefix="fuzz-scenes-"))
    folder.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    if a.replay:
        old = json.loads(a.replay.read_text())
        cases = [{k: r[k] for k in ("file", "seed", "mutation", "table", "key")} for r in old["results"]
                 if r["outcome"] not in ("image", "error")]
        a.n, a.seed = len(cases), old["summary"]["seed"]
    elif a.cases:
        cases = json.loads(a.cases.read_text())
        a.n = len(cases)
    else:
        cases = make_cases(a.n, a.seed, folder)
        if a.cover:
            cases = covering(cases, a.cover)
            a.n = len(cases)
    done = Counter()

    def progress(r):
        done[r["outcome"]] += 1
        total = sum(done.values())
        if total % 500 == 0:
            print(f"{total}/{a.n} {dict(done)} {time.monotonic() - t0:.0f} s", file=sys.stderr, flush=True)

    results = run(cases, a.workers, folder / "out", progress)
    s = summary(results)
    s.update(seed=a.seed, workers=a.workers or os.cpu_count(), seconds=round(time.monotonic() - t0, 1))
    if a.json:
        a.json.write_text(json.dumps({"summary": s, "results": results}, indent=1, default=str))
    print(json.dumps({k: v for k, v in s.items() if k != "failures"}, indent=1))
    for r in s["failures"][:50]:
        print(f"FAIL {r['outcome']}: {r['file']} ({r['mutation']}): {r['stderr'][:200]!r}")
    bad = sum(v for k, v in s["outcomes"].items() if k not in ("image", "error"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
