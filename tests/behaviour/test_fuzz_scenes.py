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


def test_hang_is_cpu_time_or_a_long_wait_not_a_slow_clock():
    """A child busy past HANG_SECONDS of CPU is a hang; one that waits is one only past WALL_FACTOR times it.

    The CPU counter is injected, so the verdicts do not depend on how fast this machine runs.
    """
    h, f = fuzz_scenes.HANG_SECONDS, fuzz_scenes.WALL_FACTOR
    cpu = {1: h + 5.0, 2: 0.5, 3: 0.0}  # busy, waiting (a deadlock, or a loaded machine), already gone
    def hung(pid, wall):
        return fuzz_scenes._hung(pid, wall, cpu_seconds=cpu.__getitem__)

    assert hung(1, h + 10.0)
    assert not hung(2, h + 10.0)  # the same clock time, little CPU: a slow clock is not a hang
    assert not hung(2, f * h)  # not up to WALL_FACTOR times HANG_SECONDS on the clock
    assert hung(2, f * h + 0.5)  # past it: a long wait is one
    assert not hung(3, h + 10.0)
    assert not hung(1, h)  # never before HANG_SECONDS on the clock, whatever the CPU (several threads)
    assert not hung(1, h - 5.0)


def test_cpu_seconds_reads_the_childs_own_cpu_time():
    """``_cpu_seconds`` agrees with the CPU time the child measures itself, however long that took on the clock."""
    code = ("import sys, time\n"
            "while time.process_time() < 0.3: pass\n"
            "print(repr(time.process_time()), flush=True)\n"
            "sys.stdin.readline()\n")
    child = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        own = float(child.stdout.readline())  # the child now waits, using no CPU
        read = fuzz_scenes._cpu_seconds(child.pid)
        tick = 1 / os.sysconf("SC_CLK_TCK")
        assert own >= 0.3 and abs(read - own) <= 2 * tick + 0.02, (read, own)
    finally:
        child.kill()
        child.wait()
    assert fuzz_scenes._cpu_seconds(child.pid) == 0.0  # gone
