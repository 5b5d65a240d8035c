"""``lightmodel explore`` with a hostile environment: trame's own variables must not make it write or delete.

``TRAME_LOG_NETWORK=PATH`` makes trame delete ``PATH`` when the server starts
and append every state change to it (following links): a file write and
delete chosen by the environment, not by the user's command line.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys

from tests.support.render import require_gl
from tests.tools.explore.conftest import SCENE

VICTIM_TEXT = "notes the user keeps\n"


def test_trame_log_network_writes_and_deletes_nothing(module_explorers, wslink, tmp_path):
    talk, _, _ = wslink
    victim = tmp_path / "notes.txt"
    victim.write_text(VICTIM_TEXT)
    link = tmp_path / "log-link"
    link.symlink_to(victim)
    for path in (victim, link):
        e = module_explorers(env={"TRAME_LOG_NETWORK": str(path)})

        async def drive(c, secret=e.secret):
            await c.hello(secret)
            await c.update(kd=0.25)
            await c.wait_pushed("readout_lm")
            return await c.state()

        assert talk(e, drive)["kd"] == 0.25
        assert victim.read_text() == VICTIM_TEXT, path
        assert link.is_symlink()


def test_a_port_already_taken_is_exit_2_and_one_line(tmp_path):
    """Another program (or a hostile one, first) holds the port: one line naming it, no traceback."""
    require_gl()
    (tmp_path / "coarse.toml").write_text(SCENE)
    with socket.socket() as holder:
        holder.bind(("127.0.0.1", 0))
        holder.listen()
        port = holder.getsockname()[1]
        run = subprocess.run([sys.executable, "-m", "lightmodel.cli", "explore", "coarse.toml", "--no-browser",
                              "--port", str(port)], cwd=tmp_path, capture_output=True, text=True, timeout=300,
                             env={**os.environ, "VTK_DEFAULT_OPENGL_WINDOW": "vtkEGLRenderWindow"})
    assert run.returncode == 2, run.stderr
    assert run.stderr.count("\n") == 1 and f"127.0.0.1:{port}" in run.stderr and "--port" in run.stderr, run.stderr
