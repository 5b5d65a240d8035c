"""The scene-file fuzzer on a fixed sample: every mutated file ends in an image or one named error line.

The sample is made here, then rendered by ``python -m tests.support.fuzz_scenes --cases``
in a fresh interpreter, which imports lightmodel and then forks one child per
file (one per core at a time), each running ``lightmodel.cli.main`` in-process.
It is a fresh interpreter because a process that has rendered cannot fork
safely (Mesa's rendering threads do not follow), and this test process may have
rendered. The sample is the cases, of the first 2000 of a fixed seed, that
bring a kind of mutation, a seed document, a mesh file's damage or format seen
fewer than twice (under ``CI=true``: 65 files; elsewhere once: 34); the test
checks it covers every kind. Long campaigns are the script's:
``python -m tests.support.fuzz_scenes 10000 777``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from lightmodel.scenefile import MAX_MESSAGE
from tests.support import fuzz_scenes
from tests.support.render import in_ci, require_gl

ROOT = Path(__file__).resolve().parents[2]
CI = in_ci()
POOL = 2000
COVER = 2 if CI else 1
SEED = 20261216


def test_fixed_sample_ends_in_an_image_or_one_named_line(tmp_path):
    require_gl()
    report, listed, files = tmp_path / "results.json", tmp_path / "cases.json", tmp_path / "files"
    files.mkdir()
    cases = fuzz_scenes.covering(fuzz_scenes.make_cases(POOL, SEED, files), COVER)
    covered = set().union(*map(fuzz_scenes.features, cases))
    assert covered >= fuzz_scenes.all_features(), sorted(fuzz_scenes.all_features() - covered)
    listed.write_text(json.dumps(cases))
    proc = subprocess.run([sys.executable, "-m", "tests.support.fuzz_scenes", "--cases", str(listed), "--keep",
                           str(files), "--json", str(report)], cwd=ROOT, capture_output=True,
                          text=True, timeout=900, env=dict(os.environ))
    results = json.loads(report.read_text())["results"]
    assert [r["file"] for r in results] == [c["file"] for c in cases], proc.stderr[-2000:]
    failures = [(r["outcome"], r["mutation"], r["file"], r["stderr"][:300]) for r in results
                if r["outcome"] not in ("image", "error")]
    assert not failures, failures[:10]
    for r in results:
        lines = r["stderr"].splitlines()
        if r["outcome"] == "error":
            assert r["code"] == 2 and len(lines) == 1 and len(lines[0]) <= MAX_MESSAGE
            assert lines[0].startswith(f"lightmodel: {r['file']}: ") or (
                lines[0].startswith("lightmodel: …") and f"{Path(r['file']).name}: " in lines[0])  # a long path
        else:
            assert r["code"] == 0 and lines[-1].startswith("lightmodel: wrote ")  # stdout and stderr, in one file
            assert all(ln.startswith(("lightmodel: warning: ", "lightmodel: note: ")) for ln in lines[:-1])
    outcomes = {r["outcome"] for r in results}
    assert outcomes == {"image", "error"}  # the sample exercises both ends
    keyed = [r for r in results if "names_key" in r]
    assert keyed and sum(r["names_key"] for r in keyed) >= 0.8 * len(keyed)
    assert proc.returncode == 0, proc.stdout[-2000:]


def test_mutations_are_reproducible(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    a = fuzz_scenes.make_cases(30, 7, tmp_path / "a")
    b = fuzz_scenes.make_cases(30, 7, tmp_path / "b")
    assert [c["mutation"] for c in a] == [c["mutation"] for c in b]
    for x, y in zip(a, b, strict=False):
        assert Path(x["file"]).read_bytes() == Path(y["file"]).read_bytes()


def test_toml_writer_round_trips():
    import math
    import tomllib

    doc = {"a": 1, "b": [1.5, float("inf"), -0.0], "c": "日本\n\"x\"", "t": {"k": True, "odd key": [[1], [2]]},
           "lights": [{"type": "point", "position": [1, 2, 3]}, {"type": "ambient"}]}
    back = tomllib.loads(fuzz_scenes.dumps(doc))
    assert back["b"][1] == math.inf and back["c"] == doc["c"] and back["t"] == doc["t"]
    assert back["lights"] == doc["lights"] and back["a"] == 1
    assert math.isnan(tomllib.loads(fuzz_scenes.dumps({"x": float("nan")}))["x"])


def test_hang_is_cpu_time_or_a_long_wait_not_a_slow_clock(monkeypatch):
    """A child busy past HANG_SECONDS of CPU is a hang; one that sleeps is one only past WALL_FACTOR times it."""
    monkeypatch.setattr(fuzz_scenes, "HANG_SECONDS", 0.3)
    monkeypatch.setattr(fuzz_scenes, "WALL_FACTOR", 8.0)
    busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    sleepy = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        import time

        t0 = time.monotonic()
        while fuzz_scenes._cpu_seconds(busy.pid) < 0.6 and time.monotonic() - t0 < 20:
            time.sleep(0.05)
        wall = time.monotonic() - t0
        assert fuzz_scenes._hung(busy.pid, wall)
        assert not fuzz_scenes._hung(sleepy.pid, wall)  # same clock time, no CPU
        assert fuzz_scenes._cpu_seconds(sleepy.pid) < 0.3
        assert fuzz_scenes._hung(sleepy.pid, 8.0 * 0.3 + 0.1)
        assert not fuzz_scenes._hung(busy.pid, 0.2)  # not before HANG_SECONDS on the clock
    finally:
        busy.kill(), sleepy.kill()
        busy.wait(), sleepy.wait()
