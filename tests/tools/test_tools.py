"""lightmodel.tools: importing a tool changes nothing in the process's environment."""

from __future__ import annotations

import subprocess
import sys

CHECK = """
import os
before = dict(os.environ)
import lightmodel.tools.gallery, lightmodel.tools.bench, lightmodel.tools.bench.framerate
import lightmodel.tools.gallery.userscene, lightmodel.tools.bench.oracles
changed = sorted(k for k in set(before) | set(os.environ) if before.get(k) != os.environ.get(k))
print(changed)
"""


def test_importing_the_tools_sets_no_environment_variable():
    env = {k: v for k, v in __import__("os").environ.items()
           if k not in ("VTK_DEFAULT_OPENGL_WINDOW", "LP_NUM_THREADS", "MESA_SHADER_CACHE_DISABLE")}
    out = subprocess.run([sys.executable, "-c", CHECK], env=env, capture_output=True, text=True, timeout=120,
                         check=True)
    assert out.stdout.strip() == "[]", out.stdout
