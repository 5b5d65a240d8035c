"""Save scene against someone who can write in the save folder and swaps its temporary file for a link.

The swap must not reach the file the link points to: not its mode (``chmod``
on the temporary name would follow the link and open a private key to
everyone), not its content, and the saved name must not become a second
name of it (``link`` following the link).
"""

from __future__ import annotations

import os
import stat
import tempfile

from lightmodel.tools.explore import saving
from lightmodel.tools.explore.saving import SaveTarget


def test_a_temporary_file_swapped_for_a_link_reaches_nothing(tmp_path, monkeypatch):
    secret = tmp_path / "id_key"
    secret.write_text("PRIVATE\n")
    secret.chmod(0o600)
    real = tempfile.mkstemp
    swapped = []

    def mkstemp_then_swap(*args, **kwargs):
        fd, tmp = real(*args, **kwargs)
        os.rename(tmp, tmp + ".moved")  # the writer's file, still open as fd
        os.symlink(secret, tmp)
        swapped.append(tmp)
        return fd, tmp

    monkeypatch.setattr(saving.tempfile, "mkstemp", mkstemp_then_swap)
    target = SaveTarget(tmp_path / "scene.toml")
    try:
        target.write("a = 1\n")
    except OSError:
        pass  # refusing is fine; reaching the secret is not
    assert swapped
    assert stat.S_IMODE(secret.stat().st_mode) == 0o600
    assert secret.read_text() == "PRIVATE\n"
    if os.path.lexists(target.path):
        assert not os.path.samefile(target.path, secret) or target.path.is_symlink()
        assert os.lstat(target.path).st_ino != secret.stat().st_ino
